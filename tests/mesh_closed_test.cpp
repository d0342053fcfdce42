// Closed meshes have an inside: the edge check against meshes whose borders
// are known, and a voxelized closed mesh against the analytic solid it
// tessellates, voxel for voxel.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/box.h"
#include "mesh/mesh_closed.h"
#include "mesh/mesh_primitives.h"
#include "mesh/mesh_shape.h"
#include "volume/voxelizer.h"

namespace deflect {
namespace {

TEST(MeshClosed, EdgesWithAnOddNumberOfTrianglesAreCounted) {
  TriangleMesh cube = box_mesh({{-1, -1, -1}}, {{1, 1, 1}}, 3);
  EXPECT_EQ(open_edge_count(cube), 0u);
  EXPECT_TRUE(MeshShape(cube).has_inside());
  // One triangle less: its three edges now border a hole.
  TriangleMesh holed = cube;
  holed.triangles.pop_back();
  EXPECT_EQ(open_edge_count(holed), 3u);
  EXPECT_FALSE(MeshShape(holed).has_inside());
  // Vertices split along creases (each triangle its own corners) are the same
  // positions: still closed.
  TriangleMesh split;
  for (const auto& t : cube.triangles) {
    const auto base = static_cast<std::uint32_t>(split.positions.size());
    for (int c = 0; c < 3; ++c) {
      split.positions.push_back(cube.positions[t[static_cast<std::size_t>(c)]]);
      split.normals.push_back(cube.normals[t[static_cast<std::size_t>(c)]]);
    }
    split.triangles.push_back({base, base + 1, base + 2});
  }
  EXPECT_EQ(open_edge_count(split), 0u);
  // A single triangle has three border edges; a degenerate one none.
  TriangleMesh one;
  one.positions = {{{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}};
  one.normals.assign(3, Vec3{{0, 0, 1}});
  one.triangles = {{0, 1, 2}};
  EXPECT_EQ(open_edge_count(one), 3u);
  one.triangles = {{0, 1, 1}};
  EXPECT_EQ(open_edge_count(one), 0u);
  // Two closed cubes that share an edge: it has four triangles, an even count.
  TriangleMesh two = box_mesh({{0, 0, 0}}, {{1, 1, 1}}, 1);
  const TriangleMesh other = box_mesh({{1, 1, 0}}, {{2, 2, 1}}, 1);
  const auto offset = static_cast<std::uint32_t>(two.positions.size());
  two.positions.insert(two.positions.end(), other.positions.begin(), other.positions.end());
  two.normals.insert(two.normals.end(), other.normals.begin(), other.normals.end());
  for (auto t : other.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  EXPECT_EQ(open_edge_count(two), 0u);
}

// The distance to a box's surface is the distance to its nearest face inside
// and out, so a tessellated box voxelizes to the box's own values.
TEST(MeshClosed, AClosedMeshVoxelizesLikeTheSolidItTessellates) {
  const Vec3 lo{{-1, -0.5, -0.75}}, hi{{1, 0.5, 0.75}};
  const MeshShape mesh(box_mesh(lo, hi, 2));
  const Box box(lo, hi);
  VoxelizeSpec spec;
  spec.resolution = 20;
  spec.softness = 1.5;
  spec.region = voxelize_region(box, spec.resolution, 2.0 + spec.softness);
  const VolumeGrid a = voxelize(mesh, spec), b = voxelize(box, spec);
  ASSERT_EQ(a.size(), b.size());
  int inside = 0;
  for (std::int64_t k = 0; k < a.size()[2]; ++k)
    for (std::int64_t j = 0; j < a.size()[1]; ++j)
      for (std::int64_t i = 0; i < a.size()[0]; ++i) {
        EXPECT_NEAR(a.at(i, j, k), b.at(i, j, k), 1e-5) << i << " " << j << " " << k;
        inside += a.at(i, j, k) == 1.0f;
      }
  EXPECT_GT(inside, 100) << "the inside is filled, not only the surface";
}

}  // namespace
}  // namespace deflect
