#include "mesh/bake.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "mesh/bake_error.h"
#include "mesh/parked_triangles.h"
#include "mesh/position_key.h"

namespace deflect {
namespace {

// Edge states in the edge map; an edge that is not in the map is kept.
constexpr std::int32_t kKeep = -1;
constexpr std::int32_t kSplit = -2;
constexpr int kMaxPasses = 64;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

class Baker {
 public:
  Baker(const TriangleMesh& mesh, const DeflectorField& field, const BakeSettings& settings)
      : field_(field), error_(field, settings), original_(mesh.positions), normals_(mesh.normals) {
    colors_ = mesh.colors;
    texcoords_ = mesh.texcoords;
    textures_ = mesh.textures;
    baked_.reserve(original_.size());
    for (const Vec3& p : original_) baked_.push_back(field_.inverse(p));
    // Vertices at one position (split along a crease for their normals) share
    // a point id, and edges are decided by point ids: the triangles on both
    // sides of a crease then agree on every split too.
    std::unordered_map<PositionKey, std::uint32_t, PositionHash> point_of;
    point_.reserve(original_.size());
    for (const Vec3& p : original_)
      point_.push_back(point_of.try_emplace(PositionKey::of(p), static_cast<std::uint32_t>(point_of.size())).first->second);
    points_ = static_cast<std::uint32_t>(point_of.size());
    partition(mesh);
  }

  void run(BakeStats& stats, std::size_t max_triangles) {
    for (int pass = 0;; ++pass) {
      if (!mark()) break;
      if (pass == kMaxPasses) {  // a safety net; the examples settle in under 10 passes
        stats.budget_reached = true;
        break;
      }
      close_marks();
      std::size_t next = parked_.size();
      for (const Tri& t : tris_) next += 1 + static_cast<std::size_t>(marked_edges(t));
      if (next > max_triangles) {
        stats.budget_reached = true;  // this pass is not applied: the mesh stays crack-free
        stats.wanted_triangles = next;
        break;
      }
      split();
      park_settled();
      ++stats.passes;
    }
  }

  TriangleMesh result() const {
    TriangleMesh out;
    out.colors = colors_;
    out.texcoords = texcoords_;
    out.textures = textures_;
    out.positions = baked_;
    out.normals.resize(baked_.size());
    for (std::size_t i = 0; i < baked_.size(); ++i) {
      // The renderer shades a deflected hit with J(p)^T n at the viewed point p;
      // so do we. Outside every field J = I: keep the normal bit for bit.
      if (field_.primary(baked_[i]) == DeflectorField::kNone) {
        out.normals[i] = normals_[i];
        continue;
      }
      const Vec3 n = field_.jacobian(baked_[i]).transposed() * normals_[i];
      out.normals[i] = length(n) > 0 ? normalize(n) : normals_[i];
    }
    out.triangles.reserve(parked_.size() + tris_.size());
    parked_.for_each([&](const auto& v) { out.triangles.push_back(v); });
    for (const Tri& t : tris_) out.triangles.push_back(t.v);
    return out;
  }

 private:
  struct Tri {
    std::array<std::uint32_t, 3> v;
    bool settled;  // its edges and inside were checked and need no split
  };

  std::uint64_t point_edge(std::uint32_t a, std::uint32_t b) const { return edge_key(point_[a], point_[b]); }
  std::uint64_t edge_of(const Tri& t, int e) const { return point_edge(t.v[e], t.v[(e + 1) % 3]); }

  ParkedTriangles::Edges edges_of(const std::array<std::uint32_t, 3>& v) const {
    return {point_edge(v[0], v[1]), point_edge(v[1], v[2]), point_edge(v[2], v[0])};
  }

  // Only triangles a field reaches can need splitting for their own sake; the
  // rest are parked from the start and never looked at, unless a neighbour's
  // mark reaches one of their edges. A big mesh with a few small fields so
  // costs little more than the fields' neighbourhoods.
  void partition(const TriangleMesh& mesh) {
    for (const auto& v : mesh.triangles) {
      const Vec3 &a = original_[v[0]], &b = original_[v[1]], &c = original_[v[2]];
      if (error_.reaches(min(a, min(b, c)), max(a, max(b, c)))) tris_.push_back({v, false});
      else parked_.park(v, edges_of(v));
    }
    parked_.seal();
    edges_.reserve(4 * tris_.size());
  }

  // After a pass, triangles that were checked and not cut are parked too.
  void park_settled() {
    std::vector<Tri> active;
    for (const Tri& t : tris_) {
      if (t.settled) parked_.park(t.v, edges_of(t.v));
      else active.push_back(t);
    }
    tris_ = std::move(active);
  }

  std::int32_t state(std::uint64_t edge) const {
    const auto it = edges_.find(edge);
    return it == edges_.end() ? kKeep : it->second;
  }
  bool marked(std::uint64_t edge) const { return state(edge) != kKeep; }

  int marked_edges(const Tri& t) const {
    int k = 0;
    for (int e = 0; e < 3; ++e) k += marked(edge_of(t, e));
    return k;
  }

  void mark_edge(std::uint64_t edge) {
    std::int32_t& s = edges_.try_emplace(edge, kKeep).first->second;
    if (s != kKeep) return;
    s = kSplit;
    // A parked triangle on this edge must be cut too: it comes back, already
    // checked (nothing of its own to split).
    parked_.unpark_on(edge, [&](const auto& v) { tris_.push_back({v, true}); });
  }

  // Decides every undecided edge, marks all edges of triangles that need
  // splitting inside. Returns whether anything is marked.
  bool mark() {
    bool any = false;
    for (std::size_t k = 0; k < tris_.size(); ++k) {
      if (tris_[k].settled) continue;
      const Tri t = tris_[k];  // a copy: mark_edge may grow tris_
      int n = 0;
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = t.v[e], b = t.v[(e + 1) % 3];
        const std::uint64_t edge = point_edge(a, b);
        const bool undecided = edges_.try_emplace(edge, kKeep).second;
        if (undecided && error_.edge_needs_split(original_[a], original_[b], baked_[a], baked_[b])) mark_edge(edge);
        n += marked(edge);
      }
      if (n == 0 && error_.triangle_needs_split(original_[t.v[0]], original_[t.v[1]], original_[t.v[2]],
                                               baked_[t.v[0]], baked_[t.v[1]], baked_[t.v[2]])) {
        for (int e = 0; e < 3; ++e) mark_edge(edge_of(t, e));
        n = 3;
      }
      tris_[k].settled = n == 0;
      any = any || n > 0;
    }
    return any;
  }

  // Which edge (0: a b, 1: b c, 2: c a) is longest; ties go to the larger
  // point-edge key, so the choice never depends on the corners' order.
  int longest_edge(const Tri& t) const {
    int best = 0;
    double best_len = -1;
    for (int e = 0; e < 3; ++e) {
      const double len = length_squared(original_[t.v[(e + 1) % 3]] - original_[t.v[e]]);
      if (len > best_len || (len == best_len && edge_of(t, e) > edge_of(t, best))) best = e, best_len = len;
    }
    return best;
  }

  bool needs_longest(const Tri& t) const { return !marked(edge_of(t, longest_edge(t))) && marked_edges(t) > 0; }

  // Rivara's closure: every triangle with a marked edge has its longest edge
  // marked too. Marking an edge obliges the triangles across it, which are
  // looked at next (a worklist over an edge -> triangles index); each step
  // moves to a longer edge, so it ends. A final sweep catches triangles the
  // index does not hold (unparked during the closure) and restarts if needed.
  void close_marks() {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_edge;
    by_edge.reserve(tris_.size() * 3);
    for (std::size_t k = 0; k < tris_.size(); ++k)
      for (int e = 0; e < 3; ++e) by_edge.push_back({edge_of(tris_[k], e), static_cast<std::uint32_t>(k)});
    std::sort(by_edge.begin(), by_edge.end());
    std::vector<std::uint32_t> work;
    for (bool sweep = true; sweep;) {
      for (std::size_t k = 0; k < tris_.size(); ++k)
        if (needs_longest(tris_[k])) work.push_back(static_cast<std::uint32_t>(k));
      sweep = !work.empty();
      while (!work.empty()) {
        const Tri t = tris_[work.back()];
        work.pop_back();
        if (!needs_longest(t)) continue;
        const std::uint64_t longest = edge_of(t, longest_edge(t));
        mark_edge(longest);
        auto it = std::lower_bound(by_edge.begin(), by_edge.end(), std::pair<std::uint64_t, std::uint32_t>{longest, 0});
        for (; it != by_edge.end() && it->first == longest; ++it) work.push_back(it->second);
      }
    }
  }

  // The vertex halfway along a b: one per pair of vertices (they carry the
  // normals), one point id per pair of points (the same position, bit for bit).
  std::uint32_t midpoint(std::uint32_t a, std::uint32_t b) {
    const auto [it, inserted] = midpoints_.try_emplace(edge_key(a, b), static_cast<std::uint32_t>(original_.size()));
    if (!inserted) return it->second;
    std::int32_t& point = edges_.at(point_edge(a, b));  // marked, so present
    if (point < 0) point = static_cast<std::int32_t>(points_++);
    const Vec3 p = (original_[a] + original_[b]) * 0.5;
    const Vec3 n = normalize(normals_[a] + normals_[b]);
    original_.push_back(p);
    normals_.push_back(length(n) > 0 ? n : normals_[a]);
    if (!colors_.empty()) colors_.push_back(TriangleMesh::midpoint_color(colors_[a], colors_[b]));
    if (!texcoords_.empty()) texcoords_.push_back(TriangleMesh::midpoint_color(texcoords_[a], texcoords_[b]));
    baked_.push_back(field_.inverse(p));
    point_.push_back(static_cast<std::uint32_t>(point));
    return it->second;
  }

  // Cuts every triangle along its marked edges, the longest first, keeping the winding.
  void split() {
    std::vector<Tri> out;
    out.reserve(tris_.size() * 2);
    for (const Tri& t : tris_) {
      if (marked_edges(t) == 0) {
        out.push_back(t);
        continue;
      }
      // Rotate so the longest edge (marked, by the closure) is a b; c is opposite.
      const int r = longest_edge(t);
      const std::uint32_t a = t.v[r], b = t.v[(r + 1) % 3], c = t.v[(r + 2) % 3];
      const bool cut_bc = marked(point_edge(b, c)), cut_ca = marked(point_edge(c, a));
      const std::uint32_t m = midpoint(a, b);
      if (cut_bc) {
        const std::uint32_t mbc = midpoint(b, c);
        out.push_back({{m, b, mbc}, false});
        out.push_back({{m, mbc, c}, false});
      } else {
        out.push_back({{m, b, c}, false});
      }
      if (cut_ca) {
        const std::uint32_t mca = midpoint(c, a);
        out.push_back({{a, m, mca}, false});
        out.push_back({{mca, m, c}, false});
      } else {
        out.push_back({{a, m, c}, false});
      }
    }
    tris_ = std::move(out);
  }

  const DeflectorField& field_;
  DeformationError error_;
  std::vector<Vec3> original_, normals_, baked_;  // per vertex: on the undeformed mesh, and T^-1 of it
  std::vector<std::uint32_t> point_;              // per vertex: its position's id
  std::vector<Vec3> colors_;                      // per vertex: its colour (TriangleMesh::colors), or none
  std::vector<Vec3> texcoords_;                   // per vertex: its place on a texture (TriangleMesh::texcoords)
  std::vector<std::shared_ptr<const Texture>> textures_;
  std::uint32_t points_ = 0;
  std::vector<Tri> tris_;                             // the triangles refinement works on
  ParkedTriangles parked_;                            // the triangles set aside
  // Per edge between point ids: kKeep, kSplit, or (once split) the midpoint's point id.
  std::unordered_map<std::uint64_t, std::int32_t> edges_;
  std::unordered_map<std::uint64_t, std::uint32_t> midpoints_;  // per edge between vertices
};

}  // namespace

TriangleMesh bake_mesh(const TriangleMesh& mesh, const DeflectorField& field, const BakeSettings& settings,
                       BakeStats* stats) {
  BakeStats local;
  local.input_triangles = mesh.triangle_count();
  Baker baker(mesh, field, settings);
  baker.run(local, settings.max_triangles);
  TriangleMesh out = baker.result();
  local.output_triangles = out.triangle_count();
  if (stats) *stats = local;
  return out;
}

}  // namespace deflect
