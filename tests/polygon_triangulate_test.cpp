// Concave polygons cut into triangles (assimp cut some wrongly): for an L, a
// star and a comb, in different planes and from every starting corner, the
// triangles cover the polygon exactly (their areas sum to its shoelace area
// and each lies inside it, by a point-in-polygon test written here); convex
// polygons and quads are left alone; and an L read from an OBJ comes out right.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mesh/polygon_triangulate.h"
#include "mesh_loader_fixture.h"

namespace deflect {
namespace {

using testing_mesh::MeshLoader;
using Outline = std::vector<std::array<double, 2>>;

double shoelace(const Outline& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& [x0, y0] = p[k];
    const auto& [x1, y1] = p[(k + 1) % p.size()];
    a += x0 * y1 - x1 * y0;
  }
  return 0.5 * a;
}

// Even-odd crossing test.
bool inside(const Outline& p, double x, double y) {
  bool in = false;
  for (std::size_t k = 0, j = p.size() - 1; k < p.size(); j = k++)
    if ((p[k][1] > y) != (p[j][1] > y) && x < (p[j][0] - p[k][0]) * (y - p[k][1]) / (p[j][1] - p[k][1]) + p[k][0])
      in = !in;
  return in;
}

const Outline kL = {{-1, -1}, {1, -1}, {1, 0}, {0, 0}, {0, 1}, {-1, 1}};
Outline star() {
  Outline s;
  for (int k = 0; k < 10; ++k) {
    const double a = k * std::numbers::pi / 5, r = k % 2 ? 0.4 : 1.0;
    s.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return s;
}
const Outline kComb = {{0, 0}, {5, 0}, {5, 2}, {4, 2}, {4, 1}, {3, 1}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

// The outline placed in 3-D on a tilted plane: x along a, y along b.
std::vector<Vec3> placed(const Outline& p, const Vec3& a, const Vec3& b, const Vec3& origin) {
  std::vector<Vec3> out;
  for (const auto& [x, y] : p) out.push_back(origin + a * x + b * y);
  return out;
}

void expect_exact_cover(const Outline& outline) {
  const Vec3 a = normalize(Vec3{{1, 0.3, -0.2}}), b = normalize(cross(Vec3{{0.1, 0.2, 1}}, a));
  for (std::size_t start = 0; start < outline.size(); ++start) {
    for (bool reversed : {false, true}) {
      Outline p;
      for (std::size_t k = 0; k < outline.size(); ++k) {
        const std::size_t i = (start + k) % outline.size();
        p.push_back(outline[reversed ? outline.size() - 1 - i : i]);
      }
      SCOPED_TRACE(testing::Message() << "from corner " << start << (reversed ? ", reversed" : ""));
      const auto tris = triangulate_concave(placed(p, a, b, Vec3{{2, -1, 3}}));
      ASSERT_TRUE(tris.has_value());
      ASSERT_EQ(tris->size(), p.size() - 2);
      double area = 0;
      for (const auto& t : *tris) {
        const auto &p0 = p[t[0]], &p1 = p[t[1]], &p2 = p[t[2]];
        const double signed_area = 0.5 * ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]));
        // Every triangle turns the polygon's way; corners left in a line (the
        // comb's top edge) may give one of no area, never one turned over.
        EXPECT_GE(signed_area * (shoelace(p) > 0 ? 1 : -1), -1e-12);
        area += std::abs(signed_area);
        if (std::abs(signed_area) > 1e-9) {
          EXPECT_TRUE(inside(p, (p0[0] + p1[0] + p2[0]) / 3, (p0[1] + p1[1] + p2[1]) / 3));
        }
      }
      EXPECT_NEAR(area, std::abs(shoelace(p)), 1e-12);
    }
  }
}

TEST(ConcavePolygons, AreCutIntoTrianglesThatCoverThemExactly) {
  expect_exact_cover(kL);
  expect_exact_cover(star());
  expect_exact_cover(kComb);
}

TEST(ConcavePolygons, ConvexOnesAndQuadsAreLeftToAssimp) {
  Outline hexagon;
  for (int k = 0; k < 6; ++k) hexagon.push_back({std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)});
  const Vec3 x{{1, 0, 0}}, y{{0, 1, 0}};
  EXPECT_FALSE(triangulate_concave(placed(hexagon, x, y, {})).has_value());
  // A concave quad: assimp cuts quads from their reflex corner, rightly.
  EXPECT_FALSE(triangulate_concave(placed({{0, 0}, {2, 0}, {1, 0.5}, {1, 2}}, x, y, {})).has_value());
  // Polygons whose edges cross have no inside to cut: a bow tie of five, and
  // a six-corner one that ear clipping alone would have cut.
  EXPECT_FALSE(triangulate_concave(placed({{0, 0}, {2, 2}, {2, 0}, {1, -1}, {0, 2}}, x, y, {})).has_value());
  EXPECT_FALSE(triangulate_concave(placed({{1.80, 6.19}, {5.58, 0.63}, {4.39, 8.60}, {0.11, 0.85}, {4.29, 5.87},
                                           {8.60, 6.15}},
                                          x, y, {}))
                   .has_value());
}

TEST_F(MeshLoader, AConcaveObjFaceComesOutAsItsShape) {
  // The L listed counter-clockwise from a convex corner, which assimp cut
  // with a triangle across the notch.
  write("l.obj", "v -1 -1 0\nv 1 -1 0\nv 1 0 0\nv 0 0 0\nv 0 1 0\nv -1 1 0\nf 1 2 3 4 5 6\n");
  const LoadedScene s = load(R"({"type": "mesh", "file": "l.obj"})");
  const TriangleMesh& m = mesh_of(s).mesh();
  ASSERT_EQ(m.triangle_count(), 4u);
  double area = 0;
  for (const auto& t : m.triangles) {
    const Vec3 c = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    EXPECT_TRUE(inside(kL, c[0], c[1])) << c[0] << ", " << c[1];
    area += 0.5 * length(cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

}  // namespace
}  // namespace deflect
