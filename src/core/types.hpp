// Basic value types: real, Vec3, Index3. Everything above the core layer builds on these.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

namespace sg {

using real = double;

struct Vec3 {
  real x = 0, y = 0, z = 0;
  constexpr real& operator[](int d) { return d == 0 ? x : (d == 1 ? y : z); }
  constexpr real operator[](int d) const { return d == 0 ? x : (d == 1 ? y : z); }
};

constexpr Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(real s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
constexpr Vec3 operator*(Vec3 a, real s) {
  return {s * a.x, s * a.y, s * a.z};
}
constexpr Vec3& operator+=(Vec3& a, Vec3 b) {
  a = a + b;
  return a;
}
constexpr Vec3& operator-=(Vec3& a, Vec3 b) {
  a = a - b;
  return a;
}
constexpr real dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline real norm(Vec3 a) {
  return std::sqrt(dot(a, a));
}

// Structured index triple (cells or nodes, depending on context).
struct Index3 {
  int i = 0, j = 0, k = 0;
  constexpr int& operator[](int d) { return d == 0 ? i : (d == 1 ? j : k); }
  constexpr int operator[](int d) const { return d == 0 ? i : (d == 1 ? j : k); }
  friend constexpr bool operator==(Index3, Index3) = default;
};

// The six faces of a block: direction d = side/2, high = side%2.
enum class Side : int { IMin = 0, IMax = 1, JMin = 2, JMax = 3, KMin = 4, KMax = 5 };
constexpr int side_dir(Side s) {
  return static_cast<int>(s) / 2;
}
constexpr bool side_high(Side s) {
  return static_cast<int>(s) % 2 == 1;
}
constexpr Side make_side(int dir, bool high) {
  return static_cast<Side>(2 * dir + (high ? 1 : 0));
}
const char* side_name(Side s);  // "imin", ...

}  // namespace sg
