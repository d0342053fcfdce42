#pragma once
// Small fixed-size vectors and matrices. One template serves 2-D (image warp)
// and 3-D (rendering) so the deflector code exists exactly once.
#include <array>
#include <cmath>
#include <cstddef>

namespace deflect {

template <std::size_t N>
struct Vec {
  std::array<double, N> v{};

  constexpr double& operator[](std::size_t i) { return v[i]; }
  constexpr double operator[](std::size_t i) const { return v[i]; }

  constexpr Vec& operator+=(const Vec& o) {
    for (std::size_t i = 0; i < N; ++i) v[i] += o.v[i];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (std::size_t i = 0; i < N; ++i) v[i] -= o.v[i];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (auto& x : v) x *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr Vec operator/(Vec a, double s) { return a *= (1.0 / s); }
  friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
  friend constexpr bool operator==(const Vec&, const Vec&) = default;
};

using Vec2 = Vec<2>;
using Vec3 = Vec<3>;

template <std::size_t N>
constexpr double dot(const Vec<N>& a, const Vec<N>& b) {
  double s = 0;
  for (std::size_t i = 0; i < N; ++i) s += a[i] * b[i];
  return s;
}
template <std::size_t N>
constexpr double length_squared(const Vec<N>& a) { return dot(a, a); }
template <std::size_t N>
inline double length(const Vec<N>& a) { return std::sqrt(dot(a, a)); }
template <std::size_t N>
inline Vec<N> normalize(const Vec<N>& a) {
  const double l = length(a);
  return l > 0 ? a / l : a;
}
template <std::size_t N>
constexpr Vec<N> min(const Vec<N>& a, const Vec<N>& b) {
  Vec<N> r;
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] < b[i] ? a[i] : b[i];
  return r;
}
template <std::size_t N>
constexpr Vec<N> max(const Vec<N>& a, const Vec<N>& b) {
  Vec<N> r;
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] > b[i] ? a[i] : b[i];
  return r;
}
template <std::size_t N>
constexpr Vec<N> splat(double x) {
  Vec<N> r;
  for (auto& c : r.v) c = x;
  return r;
}

constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
// Component-wise product (colours).
template <std::size_t N>
constexpr Vec<N> hadamard(const Vec<N>& a, const Vec<N>& b) {
  Vec<N> r;
  for (std::size_t i = 0; i < N; ++i) r[i] = a[i] * b[i];
  return r;
}

// Row-major N x N matrix.
template <std::size_t N>
struct Mat {
  std::array<std::array<double, N>, N> m{};

  static constexpr Mat identity() {
    Mat r;
    for (std::size_t i = 0; i < N; ++i) r.m[i][i] = 1.0;
    return r;
  }
  constexpr double& operator()(std::size_t r, std::size_t c) { return m[r][c]; }
  constexpr double operator()(std::size_t r, std::size_t c) const { return m[r][c]; }

  friend constexpr Vec<N> operator*(const Mat& a, const Vec<N>& x) {
    Vec<N> r;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) r[i] += a.m[i][j] * x[j];
    return r;
  }
  friend constexpr Mat operator*(const Mat& a, const Mat& b) {
    Mat r;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j)
        for (std::size_t k = 0; k < N; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
    return r;
  }
  constexpr Mat transposed() const {
    Mat r;
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < N; ++j) r.m[i][j] = m[j][i];
    return r;
  }
};

using Mat3 = Mat<3>;

}  // namespace deflect
