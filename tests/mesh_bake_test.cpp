// Baking: the baked mesh rendered with straight rays matches the deflected
// mesh (coverage IoU >= 0.99 at 256x256, close shading); it is crack-free
// (every edge shared by exactly two triangles, across creases too); it stays
// within the tolerance of the true deformed surface; and the budget holds.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <random>

#include "mesh/bake.h"
#include "mesh/bake_scene.h"
#include "mesh/mesh_primitives.h"
#include "mesh/mesh_shape.h"
#include "mesh/closest_point.h"
#include "mesh/position_key.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace deflect {
namespace {

Scene sphere_scene(TriangleMesh mesh, std::vector<Deflector> deflectors, int size) {
  Scene s;
  s.camera.position = {{0.3, 0.4, 4}};
  s.camera.look_at = {{0, 0, 0}};
  s.camera.fov = 45;
  s.film = {size, size, 1};
  s.lights.push_back({Light::Type::Directional, {}, {{-0.4, -0.6, -1}}, {{1, 1, 1}}});
  SceneObject o{std::make_unique<MeshShape>(std::move(mesh)), {}};
  s.objects.push_back(std::move(o));
  s.field = DeflectorField(std::move(deflectors));
  return s;
}

// Bumps out of the silhouette and the front, and a dent.
std::vector<Deflector> bumps() {
  return {Deflector{{{1.15, 0.1, 0}}, {{-0.42, 0, 0}}, 0.7}, Deflector{{{0, 0.3, 1.1}}, {{0, 0, -0.3}}, 0.6},
          Deflector{{{-0.4, -0.5, 0.55}}, {{-0.15, -0.2, -0.2}}, 0.5}};
}

// Edges by position: how many triangles use each. 2 everywhere = closed, no T-junctions.
std::map<std::pair<std::size_t, std::size_t>, int> edge_uses(const TriangleMesh& m) {
  std::unordered_map<PositionKey, std::size_t, PositionHash> ids;
  std::vector<std::size_t> id(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    id[i] = ids.try_emplace(PositionKey::of(m.positions[i]), ids.size()).first->second;
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      const std::size_t a = id[t[e]], b = id[t[(e + 1) % 3]];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  return uses;
}

void expect_closed(const TriangleMesh& m) {
  int open = 0;
  for (const auto& [edge, n] : edge_uses(m)) open += n != 2;
  EXPECT_EQ(open, 0) << "edges not shared by exactly two triangles";
}

TEST(MeshBake, BakedMeshRendersLikeTheDeflectedOne) {
  const Scene deflected = sphere_scene(icosphere({}, 1.0, 4), bumps(), 256);
  SceneBakeStats stats;
  std::vector<NamedMesh> baked = bake_scene(deflected, 2'000'000, &stats);
  ASSERT_EQ(baked.size(), 1u);
  EXPECT_GT(stats.output_triangles, stats.input_triangles);
  EXPECT_FALSE(stats.budget_reached);
  const Scene straight = sphere_scene(std::move(baked[0].mesh), {}, 256);

  const Image a = render(deflected, {}), b = render(straight, {});
  int both = 0, either = 0;
  double shading = 0;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    const bool ca = a.rgba[4 * p + 3] > 0.5f, cb = b.rgba[4 * p + 3] > 0.5f;
    both += ca && cb;
    either += ca || cb;
    if (ca && cb)
      for (int c = 0; c < 3; ++c) shading += std::abs(a.rgba[4 * p + c] - b.rgba[4 * p + c]);
  }
  const double iou = static_cast<double>(both) / either;
  EXPECT_GE(iou, 0.99);
  EXPECT_GT(both, 15000);  // the sphere fills a good part of the frame
  EXPECT_LT(shading / (3.0 * both), 0.01) << "mean absolute difference per channel";
}

// Seven bars 0.06 wide (about 5 pixels at 256 x 256), 0.3 apart.
TriangleMesh thin_bars() {
  TriangleMesh bars;
  for (int k = 0; k < 7; ++k) {
    const double x = -0.9 + 0.3 * k;
    const TriangleMesh bar = box_mesh({{x - 0.03, -1.0, -0.03}}, {{x + 0.03, 1.0, 0.03}}, 6);
    const auto first = static_cast<std::uint32_t>(bars.positions.size());
    bars.positions.insert(bars.positions.end(), bar.positions.begin(), bar.positions.end());
    bars.normals.insert(bars.normals.end(), bar.normals.begin(), bar.normals.end());
    for (const auto& t : bar.triangles) bars.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
  }
  return bars;
}

// The same for a thin model, whose coverage is mostly silhouette: bars bent
// sideways and pulled forward. Each side's silhouette may move by up to the
// default tolerance (the render's chords, the bake's triangles); with a
// quarter of a pixel the IoU here was 0.989; at an eighth, 0.994.
TEST(MeshBake, ThinBarsBakeToTheCoverageTheyRenderWith) {
  const std::vector<Deflector> bend = {Deflector{{{0.3, 0.2, 0}}, {{0.25, 0, 0.1}}, 0.6},
                                       Deflector{{{-0.5, -0.4, 0.2}}, {{0.05, 0.2, 0.15}}, 0.5}};
  const Scene deflected = sphere_scene(thin_bars(), bend, 256);
  std::vector<NamedMesh> baked = bake_scene(deflected, 2'000'000, nullptr);
  ASSERT_EQ(baked.size(), 1u);
  const Image a = render(deflected, {});
  const Image b = render(sphere_scene(std::move(baked[0].mesh), {}, 256), {});
  const Image unbent = render(sphere_scene(thin_bars(), {}, 256), {});
  int both = 0, either = 0, bent = 0;
  for (std::size_t p = 0; p < a.pixel_count(); ++p) {
    const bool ca = a.rgba[4 * p + 3] > 0.5f, cb = b.rgba[4 * p + 3] > 0.5f;
    both += ca && cb;
    either += ca || cb;
    bent += ca != (unbent.rgba[4 * p + 3] > 0.5f);
  }
  const double iou = static_cast<double>(both) / either;
  EXPECT_GE(iou, 0.99);
  EXPECT_GT(both, 4000) << "the bars fill too little of the frame";
  EXPECT_GT(bent, 1000) << "the fields barely move the bars: the comparison would prove little";
}

TEST(MeshBake, NoCracksAcrossSharedEdgesOrCreases) {
  // A closed sphere (shared vertices) and a box whose faces keep their own
  // vertices along the crease edges, a field sitting on one of those edges.
  const TriangleMesh sphere = icosphere({}, 1.0, 2);
  BakeSettings settings{{1e-3, 0}, {}, 1'000'000};
  const DeflectorField field(bumps());
  BakeStats s;
  const TriangleMesh a = bake_mesh(sphere, field, settings, &s);
  EXPECT_GT(s.output_triangles, 4 * s.input_triangles);
  expect_closed(a);

  const TriangleMesh box = box_mesh({{-1, -1, -1}}, {{1, 1, 1}}, 2);
  const DeflectorField edge({Deflector{{{1.1, 1.1, 0}}, {{-0.3, -0.3, 0.1}}, 0.8}});
  const TriangleMesh b = bake_mesh(box, edge, settings, &s);
  EXPECT_GT(s.output_triangles, 4 * s.input_triangles);
  expect_closed(b);
}

TEST(MeshBake, StaysWithinTheToleranceOfTheTrueDeformedSurface) {
  const TriangleMesh sphere = icosphere({}, 1.0, 2);
  const DeflectorField field(bumps());
  for (const double tol : {1e-2, 1e-3}) {
    SCOPED_TRACE(tol);
    const TriangleMesh baked = bake_mesh(sphere, field, {{tol, 0}, {}, 4'000'000});
    const MeshShape shape(baked);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for (int k = 0; k < 3000; ++k) {
      const auto& t = sphere.triangles[rng() % sphere.triangles.size()];
      double w1 = u(rng), w2 = u(rng);
      if (w1 + w2 > 1) w1 = 1 - w1, w2 = 1 - w2;
      const Vec3 p = sphere.positions[t[0]] * (1 - w1 - w2) + sphere.positions[t[1]] * w1 + sphere.positions[t[2]] * w2;
      worst = std::max(worst, std::abs(shape.signed_distance(field.inverse(p))));
    }
    EXPECT_LE(worst, tol);
  }
}

// The teapot example and its bake, made once for the tests that check the
// bake against the true deformed surface (the bake takes a good part of a second).
struct BakedTeapot {
  LoadedScene loaded;
  std::vector<NamedMesh> baked;
};
const BakedTeapot& baked_teapot() {
  static const BakedTeapot teapot = [] {
    BakedTeapot t{load_scene(std::filesystem::path(DEFLECT_SOURCE_DIR) / "examples/teapot.json"), {}};
    t.baked = bake_scene(t.loaded.scene, 4'000'000);
    return t;
  }();
  return teapot;
}

// Every baked triangle faces the way the true deformed surface does at the
// point it stands for: its corners map back (T_all) onto one source triangle,
// found here by brute force from the centre of those points, and the deformed
// surface's normal at T_all^-1 of that centre is J^T n, with n the source
// triangle's normal and J of T_all by central differences. The teapot
// example's chains stretch the spout's tip so unevenly that a flat triangle
// within the tolerance everywhere could still lie face down (93 did).
TEST(MeshBake, BakedTrianglesFaceLikeTheDeformedSurface) {
  if (!std::filesystem::exists("/usr/share/assimp/models/Collada/teapots.DAE")) GTEST_SKIP() << "no assimp-testmodels";
  const BakedTeapot& teapot = baked_teapot();
  const Scene& scene = teapot.loaded.scene;
  ASSERT_EQ(teapot.baked.size(), 1u);
  const TriangleMesh& out = teapot.baked[0].mesh;
  const TriangleMesh& source = dynamic_cast<const MeshShape&>(*scene.objects.at(0).shape).mesh();
  const auto flat_normal = [](const TriangleMesh& m, const std::array<std::uint32_t, 3>& t) {
    return cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
  };
  int reversed = 0, checked = 0;
  for (const auto& t : out.triangles) {
    Vec3 centre{};
    for (int k = 0; k < 3; ++k) centre = centre + scene.field.transform(out.positions[t[k]]) / 3.0;
    const Vec3 stands_for = scene.field.inverse(centre);
    if (length(stands_for - centre) < 1e-9) continue;  // outside every field: the source triangle as it is
    double best = std::numeric_limits<double>::infinity();
    Vec3 n{};
    for (const auto& s : source.triangles) {
      const Vec3 p = closest_point_on_triangle(centre, source.positions[s[0]], source.positions[s[1]],
                                               source.positions[s[2]]).point;
      if (length(p - centre) < best) best = length(p - centre), n = flat_normal(source, s);
    }
    ASSERT_LT(best, 1e-6) << "the corners do not map back onto one source triangle";
    // J^T n, J column by column from central differences of T_all.
    Vec3 facing{};
    const double h = 1e-6;
    for (int col = 0; col < 3; ++col) {
      Vec3 e{};
      e[col] = h;
      facing[col] = dot((scene.field.transform(stands_for + e) - scene.field.transform(stands_for - e)) / (2 * h), n);
    }
    ++checked;
    if (!(dot(flat_normal(out, t), facing) > 0)) ++reversed;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(reversed, 0) << "of " << checked << " baked triangles a field reaches";
}

// Anywhere inside a baked triangle, not only where the baker samples: a point
// x mixing the baked corners stands for the same mix p of their images T(v')
// on the source triangle, so |T^-1(p) - x| bounds x's distance from the true
// deformed surface from above. It must stay within the tolerance at x. The
// baker samples mid-edges, quarter points and centroids; between them the
// teapot's spout reached 1.13 times the tolerance (15 of 61,856 random points).
TEST(MeshBake, RandomInteriorPointsStayWithinTheTolerance) {
  if (!std::filesystem::exists("/usr/share/assimp/models/Collada/teapots.DAE")) GTEST_SKIP() << "no assimp-testmodels";
  const BakedTeapot& teapot = baked_teapot();
  const Scene& scene = teapot.loaded.scene;
  ASSERT_EQ(teapot.baked.size(), 1u);
  const TriangleMesh& out = teapot.baked[0].mesh;
  const Tolerance tolerance = scene.flattening_tolerance();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0, beyond = 0;
  double worst = 0;
  for (const auto& t : out.triangles) {
    const Vec3 a = out.positions[t[0]], b = out.positions[t[1]], c = out.positions[t[2]];
    const Vec3 ta = scene.field.transform(a), tb = scene.field.transform(b), tc = scene.field.transform(c);
    if (length(ta - a) + length(tb - b) + length(tc - c) == 0) continue;  // untouched by the fields
    for (int k = 0; k < 4; ++k) {
      double w1 = u(rng), w2 = u(rng);
      if (w1 + w2 > 1) w1 = 1 - w1, w2 = 1 - w2;
      const double w0 = 1 - w1 - w2;
      const Vec3 x = a * w0 + b * w1 + c * w2;
      const Vec3 p = ta * w0 + tb * w1 + tc * w2;
      const double ratio = length(scene.field.inverse(p) - x) / tolerance.at(length(x - scene.camera.position));
      worst = std::max(worst, ratio);
      beyond += ratio > 1;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_EQ(beyond, 0) << "of " << checked << " points; the worst at " << worst << " times the tolerance";
}

TEST(MeshBake, NoDeflectorsLeavesTheMeshAsItIs) {
  const TriangleMesh sphere = icosphere({{1, 2, 3}}, 0.5, 2);
  const TriangleMesh baked = bake_mesh(sphere, DeflectorField{}, {{1e-6, 0}, {}, 1000});
  EXPECT_EQ(baked.positions, sphere.positions);
  EXPECT_EQ(baked.triangles, sphere.triangles);
  EXPECT_EQ(baked.normals, sphere.normals);
}

TEST(MeshBake, SmallFieldInsideOneBigTriangleIsFound) {
  // Two triangles 20 units wide; a field of radius 0.3 touches neither corner nor edge.
  TriangleMesh quad;
  quad.positions = {{{-10, -10, 0}}, {{10, -10, 0}}, {{10, 10, 0}}, {{-10, 10, 0}}};
  quad.normals.assign(4, Vec3{{0, 0, 1}});
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  const DeflectorField field({Deflector{{{2, 3, 0.15}}, {{0, 0, -0.15}}, 0.3}});
  BakeStats s;
  const TriangleMesh baked = bake_mesh(quad, field, {{1e-3, 0}, {}, 100'000}, &s);
  double top = 0;
  for (const Vec3& p : baked.positions) top = std::max(top, p[2]);
  EXPECT_GT(top, 0.1);  // the bump is there: T^-1 lifts the plane towards C
  // Open, but without T-junctions: edges used once lie on the quad's border.
  std::vector<Vec3> points;
  std::unordered_map<PositionKey, std::size_t, PositionHash> ids;
  for (const Vec3& p : baked.positions)
    if (ids.try_emplace(PositionKey::of(p), points.size()).second) points.push_back(p);
  for (const auto& [edge, n] : edge_uses(baked)) {
    const Vec3 &a = points[edge.first], &b = points[edge.second];
    const bool border = (std::abs(a[0]) == 10 && a[0] == b[0]) || (std::abs(a[1]) == 10 && a[1] == b[1]);
    EXPECT_EQ(n, border ? 1 : 2);
  }
  EXPECT_LT(s.output_triangles, 20'000);  // refined near the field only
}

// A flat grid y = 0 over [-2, 2]^2 of 8 x 8 squares (128 triangles), facing
// up, each square cut from (x + 1, z) to (x, z + 1), as the audit's grid8.obj.
TriangleMesh flat_grid() {
  TriangleMesh grid;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i) grid.positions.push_back({{-2 + i / 2.0, 0, -2 + j / 2.0}});
  grid.normals.assign(grid.positions.size(), Vec3{{0, 1, 0}});
  for (std::uint32_t j = 0; j < 8; ++j)
    for (std::uint32_t i = 0; i < 8; ++i) {
      const std::uint32_t a = j * 9 + i, b = a + 1, c = a + 9, d = c + 1;  // (x, z), (x + 1, z), (x, z + 1), (x + 1, z + 1)
      grid.triangles.push_back({a, c, b});
      grid.triangles.push_back({b, c, d});
    }
  return grid;
}

// For fields whose gravity is vertical, T^-1 maps each vertical line to
// itself, so T^-1 of the plane y = 0 is the height field y = h(x, z) found
// here on its own: each field's inverse by bisection on the line (T is
// increasing along it below the foldover bound), the last field first.
double true_height(const std::vector<Deflector>& fields, double x, double z) {
  double y = 0;
  for (std::size_t k = fields.size(); k-- > 0;) {
    const Deflector& d = fields[k];
    const auto forward = [&](double h) {
      const double r2 = (x - d.center[0]) * (x - d.center[0]) + (h - d.center[1]) * (h - d.center[1]) +
                        (z - d.center[2]) * (z - d.center[2]);
      const double w = 1 - r2 / (d.radius * d.radius);
      return h + (w > 0 ? d.gravity[1] * w * w : 0.0);
    };
    double lo = y - std::abs(d.gravity[1]) - 1e-9, hi = y + std::abs(d.gravity[1]) + 1e-9;
    for (int it = 0; it < 60; ++it) (forward((lo + hi) / 2) < y ? lo : hi) = (lo + hi) / 2;
    y = (lo + hi) / 2;
  }
  return y;
}

// The largest vertical distance between the baked surface and T^-1 of the
// plane, over a lattice of points of every baked triangle 0.02 apart or
// closer (a third of the small field's radius below: a few random points per
// triangle missed its bump).
double worst_height_error(const TriangleMesh& baked, const std::vector<Deflector>& fields) {
  double worst = 0;
  for (const auto& t : baked.triangles) {
    const Vec3 &a = baked.positions[t[0]], &b = baked.positions[t[1]], &c = baked.positions[t[2]];
    const int n = static_cast<int>(std::ceil(std::max({length(b - a), length(c - b), length(a - c)}) / 0.02));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 p = a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
        worst = std::max(worst, std::abs(p[1] - true_height(fields, p[0], p[2])));
      }
  }
  return worst;
}

// A small field that never touches the undeformed plane but sits on the
// surface a later, big field lifts it to (the audit's s3g scene: 1.86 times
// the tolerance off, nothing refined): it is found, through one later field
// or a chain of two that lift the plane a little each.
TEST(MeshBake, AFieldMetOnlyThroughLaterFieldsIsFound) {
  const double tol = 0.01;
  const Deflector small{{{0.3, 0.0935, 0.2}}, {{0, 0.035, 0}}, 0.06};
  const std::vector<Deflector> one{small, Deflector{{{0, 0, 0}}, {{0, -0.1, 0}}, 2}};
  // Two fields lifting by about 0.047 each: neither alone brings the plane within 0.06 of the small field.
  std::vector<Deflector> two{small, Deflector{{{0, 0, 0}}, {{0, -0.05, 0}}, 2},
                             Deflector{{{0.2, 0, 0.1}}, {{0, -0.05, 0}}, 2.2}};
  two[0].center[1] = true_height({two[1], two[2]}, 0.3, 0.2);
  ASSERT_GT(two[0].center[1], small.radius);
  for (const auto& fields : {one, two}) {
    SCOPED_TRACE(fields.size());
    ASSERT_GT(std::abs(true_height(fields, 0.3, 0.2) - true_height({fields.begin() + 1, fields.end()}, 0.3, 0.2)),
              2 * tol)
        << "the small field makes a bump beyond the tolerance";
    BakeStats s;
    const TriangleMesh baked = bake_mesh(flat_grid(), DeflectorField(fields), {{tol, 0}, {}, 1'000'000}, &s);
    EXPECT_FALSE(s.budget_reached);
    EXPECT_LE(worst_height_error(baked, fields), tol);
    EXPECT_LT(s.output_triangles, 10'000u);  // refined near the small field, not all over the big one
  }
}

TEST(MeshBake, BudgetIsHonouredAndTheResultStaysCrackFree) {
  const TriangleMesh sphere = icosphere({}, 1.0, 2);
  const DeflectorField field(bumps());
  BakeStats s;
  const TriangleMesh baked = bake_mesh(sphere, field, {{1e-5, 0}, {}, 3000}, &s);
  EXPECT_TRUE(s.budget_reached);
  EXPECT_LE(baked.triangle_count(), 3000u);
  EXPECT_GT(baked.triangle_count(), sphere.triangle_count());
  expect_closed(baked);
}

// The budget is for all the meshes together: a two-triangle floor under a
// field, beside a large mesh no field reaches, is refined as far as it needs
// (its share by size would be a few triangles), and the total stays within it.
TEST(MeshBake, ASmallMeshThatNeedsMoreGetsWhatTheOthersLeave) {
  TriangleMesh floor;
  floor.positions = {{{-1, 0, -1}}, {{1, 0, -1}}, {{1, 0, 1}}, {{-1, 0, 1}}};
  floor.normals.assign(4, Vec3{{0, 1, 0}});
  floor.triangles = {{0, 2, 1}, {0, 3, 2}};
  const std::vector<Deflector> bump{Deflector{{{0.1, 0.25, 0}}, {{0, -0.3, 0}}, 0.6}};
  BakeStats alone;
  const TriangleMesh want = bake_mesh(floor, DeflectorField(bump), {{1e-3, 0}, {}, 4'000'000}, &alone);
  ASSERT_FALSE(alone.budget_reached);
  ASSERT_GT(want.triangle_count(), 1000u) << "the floor needs many triangles";

  Scene scene = sphere_scene(icosphere({{6, 0, 0}}, 1.0, 5), bump, 64);  // 20,480 triangles, far from the field
  SceneObject o{std::make_unique<MeshShape>(floor), {}};
  o.index = 1;
  scene.objects.push_back(std::move(o));
  scene.tolerance = 1e-3;
  const std::size_t budget = 20'480 + want.triangle_count() + 100;
  SceneBakeStats stats;
  const std::vector<NamedMesh> baked = bake_scene(scene, budget, &stats);
  ASSERT_EQ(baked.size(), 2u);
  EXPECT_FALSE(stats.budget_reached);
  EXPECT_EQ(baked[0].mesh.triangle_count(), 20'480u);
  EXPECT_EQ(baked[1].mesh.triangle_count(), want.triangle_count());
  EXPECT_EQ(baked[1].mesh.positions, want.positions);
  EXPECT_LE(stats.output_triangles, budget);
  // A budget too small for both still holds, and says so.
  const std::vector<NamedMesh> tight = bake_scene(scene, 20'480 + 500, &stats);
  EXPECT_TRUE(stats.budget_reached);
  EXPECT_LE(tight[0].mesh.triangle_count() + tight[1].mesh.triangle_count(), 20'480u + 500u);
  EXPECT_GT(tight[1].mesh.triangle_count(), 20u) << "more than its share by size";
}

// A budget of SIZE_MAX (--max-triangles 18446744073709551615) is no budget: the
// result is the one a budget far above the need gives, not the unrefined mesh.
TEST(MeshBake, LargestBudgetRefinesAsAnAmpleOne) {
  Scene ample = sphere_scene(icosphere({}, 1.0, 2), bumps(), 64);
  Scene largest = sphere_scene(icosphere({}, 1.0, 2), bumps(), 64);
  SceneBakeStats a, b;
  const std::vector<NamedMesh> want = bake_scene(ample, 4'000'000, &a);
  const std::vector<NamedMesh> got = bake_scene(largest, SIZE_MAX, &b);
  ASSERT_FALSE(a.budget_reached);
  EXPECT_FALSE(b.budget_reached);
  EXPECT_GT(a.output_triangles, a.input_triangles);
  EXPECT_EQ(b.output_triangles, a.output_triangles);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].mesh.positions, want[0].mesh.positions);
}

}  // namespace
}  // namespace deflect
