#include "mesh/polygon_triangulate.h"

#include <assimp/mesh.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

namespace deflect {
namespace {

constexpr std::size_t kMaxCorners = 4096;

using Point2 = std::array<double, 2>;

double cross2(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Whether segments ab and cd cross at a point inside both (touching ends do not count).
bool cross_properly(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Whether p lies inside or on triangle (a, b, c), counter-clockwise.
bool in_triangle(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

}  // namespace

std::optional<std::vector<std::array<std::uint32_t, 3>>> triangulate_concave(const std::vector<Vec3>& corners) {
  const std::size_t n = corners.size();
  // Ear clipping takes n^2 steps and more: a polygon of thousands of corners
  // (a file's one huge face) is left to assimp rather than stall the load.
  if (n < 5 || n > kMaxCorners) return std::nullopt;
  // Newell's normal: robust for non-planar and nearly degenerate polygons.
  Vec3 normal{};
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = corners[k];
    const Vec3& b = corners[(k + 1) % n];
    normal += Vec3{{(a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1])}};
  }
  if (!(length(normal) > 0)) return std::nullopt;
  normal = normalize(normal);
  // Two axes in the plane, so that the polygon runs counter-clockwise about the normal.
  const Vec3 helper = std::abs(normal[0]) < 0.9 ? Vec3{{1, 0, 0}} : Vec3{{0, 1, 0}};
  const Vec3 u = normalize(cross(helper, normal)), v = cross(normal, u);
  std::vector<Point2> p(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = {dot(corners[k], u), dot(corners[k], v)};

  bool reflex = false;
  for (std::size_t k = 0; k < n; ++k)
    if (cross2(p[(k + n - 1) % n], p[k], p[(k + 1) % n]) < 0) reflex = true;
  if (!reflex) return std::nullopt;  // convex: assimp cuts it right
  // A polygon whose edges cross has no inside to cut: left to assimp.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j)
      if ((j + 1) % n != i && cross_properly(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return std::nullopt;

  // Ears of a sliver's area (corners in a line, up to rounding) only when no
  // other is left: they would make triangles of no area.
  double extent = 0;
  for (const Point2& q : p) extent = std::max({extent, std::abs(q[0] - p[0][0]), std::abs(q[1] - p[0][1])});
  const double sliver = 1e-9 * extent * extent;
  std::vector<std::uint32_t> left(n);
  std::iota(left.begin(), left.end(), 0u);
  std::vector<std::array<std::uint32_t, 3>> out;
  out.reserve(n - 2);
  while (left.size() > 3) {
    const std::size_t m = left.size();
    bool clipped = false;
    for (std::size_t pass = 0; pass < 2 * m && !clipped; ++pass) {
      const std::size_t k = pass % m;
      const std::uint32_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      // Reflex or flat: no ear (in the second round, slivers are).
      if (!(cross2(p[a], p[b], p[c]) > (pass < m ? sliver : 0.0))) continue;
      bool empty = true;
      for (std::uint32_t q : left)
        if (q != a && q != b && q != c && in_triangle(p[q], p[a], p[b], p[c])) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) return std::nullopt;  // not simple: leave it to assimp
  }
  if (!(cross2(p[left[0]], p[left[1]], p[left[2]]) > 0)) return std::nullopt;
  out.push_back({left[0], left[1], left[2]});
  return out;
}

void cut_concave_polygons(aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    aiMesh& mesh = *scene.mMeshes[m];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_POLYGON)) continue;
    // Only the faces cut are kept aside: most files have none.
    std::vector<std::pair<unsigned, std::vector<std::array<std::uint32_t, 3>>>> cuts;
    std::size_t faces = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      std::optional<std::vector<std::array<std::uint32_t, 3>>> cut;
      if (face.mNumIndices >= 5) {
        std::vector<Vec3> corners;
        bool valid = true;
        for (unsigned c = 0; c < face.mNumIndices; ++c) {
          if (face.mIndices[c] >= mesh.mNumVertices) valid = false;  // left to assimp's validation
          if (!valid) break;
          const aiVector3D& q = mesh.mVertices[face.mIndices[c]];
          corners.push_back(Vec3{{q.x, q.y, q.z}});
        }
        if (valid) cut = triangulate_concave(corners);
      }
      if (cut) {
        for (auto& t : *cut)
          for (std::uint32_t& c : t) c = face.mIndices[c];
        faces += cut->size();
        cuts.emplace_back(f, std::move(*cut));
      } else {
        ++faces;
      }
    }
    if (cuts.empty()) continue;
    // Built aside and swapped in whole: a failed allocation leaves the mesh as it was.
    std::unique_ptr<aiFace[]> out(new aiFace[faces]);
    std::size_t k = 0, next_cut = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      if (next_cut < cuts.size() && cuts[next_cut].first == f) {
        for (const auto& t : cuts[next_cut].second) {
          out[k].mIndices = new unsigned[3]{t[0], t[1], t[2]};
          out[k].mNumIndices = 3;
          ++k;
        }
        ++next_cut;
        continue;
      }
      out[k].mIndices = new unsigned[mesh.mFaces[f].mNumIndices];
      out[k].mNumIndices = mesh.mFaces[f].mNumIndices;
      std::copy(mesh.mFaces[f].mIndices, mesh.mFaces[f].mIndices + mesh.mFaces[f].mNumIndices, out[k].mIndices);
      ++k;
    }
    delete[] mesh.mFaces;
    mesh.mFaces = out.release();
    mesh.mNumFaces = static_cast<unsigned>(faces);
    mesh.mPrimitiveTypes |= aiPrimitiveType_TRIANGLE;
  }
}

}  // namespace deflect
