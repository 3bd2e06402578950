#pragma once
/// \file fast_math.h
/// \brief Fast approximations with a stated error bound, for inner loops that carry a margin (and pi).

#include <algorithm>
#include <cmath>

namespace voxnav {

constexpr double kPi = 3.14159265358979323846;

/// atan2(y, x) within kFastAtan2Error radians (a minimax polynomial for atan on [0, 1], extended by
/// symmetry; about a fifth of std::atan2's time). fastAtan2(0, 0) is 0. Whoever bins directions
/// with it must widen its bins' bounds by the error (the projection carver does).
inline double fastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0) return 0.0;
  const double t = mn / mx, s = t * t;
  double r = t * (0.99997726 + s * (-0.33262347 + s * (0.19354346 + s * (-0.11643287 + s * (0.05265332 + s * -0.01172120)))));
  if (ay > ax) r = kPi / 2 - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

/// The bound on |fastAtan2(y, x) - std::atan2(y, x)| (rad) that callers may rely on: twice the
/// polynomial's measured maximum (about 1e-5; tests/core check the bound).
constexpr double kFastAtan2Error = 2e-5;

}  // namespace voxnav
