// Generated normals and the crease angle: faces at exactly 60 degrees (a
// hexagonal prism's sides) are all smoothed, whatever float rounding of their
// positions does to the dot product of their normals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesh/mesh_normals.h"

namespace deflect {
namespace {

TEST(MeshNormals, FacesAtExactlyTheCreaseAngleAreAllSmoothed) {
  for (const double turn : {0.0, 0.1, 0.37, 1.0, 2.5}) {
    SCOPED_TRACE(turn);
    // An open hexagonal prism, positions rounded to float as a file's are.
    TriangleMesh prism;
    for (int k = 0; k < 6; ++k) {
      const double a = k * std::numbers::pi / 3 + turn;
      for (const double y : {-1.0, 1.0})
        prism.positions.push_back(Vec3{{static_cast<float>(std::cos(a)), static_cast<float>(y),
                                        static_cast<float>(std::sin(a))}});
    }
    for (std::uint32_t k = 0; k < 6; ++k) {
      const std::uint32_t a = 2 * k, b = 2 * k + 1, c = 2 * ((k + 1) % 6), d = 2 * ((k + 1) % 6) + 1;
      prism.triangles.push_back({a, c, b});
      prism.triangles.push_back({b, c, d});
    }
    generate_normals(prism);
    // Smooth everywhere: one vertex per corner position, its normal radial.
    EXPECT_EQ(prism.positions.size(), 12u);
    for (std::size_t v = 0; v < prism.positions.size(); ++v) {
      const Vec3& p = prism.positions[v];
      const Vec3 radial = normalize(Vec3{{p[0], 0, p[2]}});
      EXPECT_NEAR(std::abs(dot(prism.normals[v], radial)), 1.0, 1e-6) << v;
    }
  }
}

}  // namespace
}  // namespace deflect
