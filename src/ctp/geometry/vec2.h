#pragma once
/// Small 2-D value types of the world frame: x east, y north, metres; headings in radians,
/// counter-clockwise from +x.

#include <cmath>
#include <numbers>

namespace ctp::geometry {

/// A 2-D point or vector, metres.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double k) const { return {x * k, y * k}; }
  constexpr Vec2 operator/(double k) const { return {x / k, y / k}; }
  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const = default;

  constexpr double dot(Vec2 o) const { return x * o.x + y * o.y; }
  /// z component of the 3-D cross product: positive when `o` is counter-clockwise from this.
  constexpr double cross(Vec2 o) const { return x * o.y - y * o.x; }
  constexpr double squared_norm() const { return x * x + y * y; }
  double norm() const { return std::hypot(x, y); }
  /// This vector turned 90 degrees counter-clockwise (to the left).
  constexpr Vec2 left() const { return {-y, x}; }
  Vec2 rotated(double angle_rad) const {
    const double c = std::cos(angle_rad);
    const double s = std::sin(angle_rad);
    return {c * x - s * y, s * x + c * y};
  }
  Vec2 normalized() const {
    const double n = norm();
    return n > 0.0 ? Vec2{x / n, y / n} : Vec2{};
  }
};

constexpr Vec2 operator*(double k, Vec2 v) { return v * k; }

/// Unit vector of a heading (radians, counter-clockwise from +x).
inline Vec2 unit(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

inline double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }

/// Angle wrapped into (-pi, pi].
inline double wrap_angle(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad + std::numbers::pi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

/// A position with a heading (radians, counter-clockwise from +x).
struct Pose2 {
  Vec2 position;
  double heading_rad = 0.0;

  Vec2 direction() const { return unit(heading_rad); }
};

/// A rigid transform of the plane, optionally with a reflection: p' = R(rotation) * M * p + offset,
/// where M mirrors x (x -> -x) when `mirror_x` is set. Used to place a canonical intersection in
/// the world and to mirror right-hand traffic into left-hand traffic.
struct Transform2 {
  double rotation_rad = 0.0;
  bool mirror_x = false;
  Vec2 offset{};

  Vec2 apply_vector(Vec2 v) const { return (mirror_x ? Vec2{-v.x, v.y} : v).rotated(rotation_rad); }
  Vec2 apply(Vec2 p) const { return apply_vector(p) + offset; }
  double apply_heading(double heading_rad) const {
    return wrap_angle((mirror_x ? std::numbers::pi - heading_rad : heading_rad) + rotation_rad);
  }
  /// Signed curvature changes sign under a reflection.
  double apply_curvature(double curvature_1pm) const { return mirror_x ? -curvature_1pm : curvature_1pm; }
  Pose2 apply(const Pose2& p) const { return {apply(p.position), apply_heading(p.heading_rad)}; }
};

}  // namespace ctp::geometry
