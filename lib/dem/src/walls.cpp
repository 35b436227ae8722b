#include "fingering/dem/walls.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fingering::dem {

const char* wall_name(int wall) {
  static const char* names[kWallCount] = {"x_lo", "x_hi", "y_lo", "y_hi", "bottom", "lid"};
  return wall >= 0 && wall < kWallCount ? names[wall] : "?";
}

Container::Container(const ContainerGeometry& g) : g_(g) {
  planes_[0] = {0, 1.0, g.x0};
  planes_[1] = {0, -1.0, g.x0 + g.width};
  planes_[2] = {1, 1.0, g.y0};
  planes_[3] = {1, -1.0, g.y0 + g.depth};
  planes_[4] = {2, 1.0, g.z0};
  planes_[5] = {2, -1.0, g.z0 + g.height};
  for (int w = 0; w < kWallCount; ++w) {
    if (g.periodic_x && w <= 1) continue;
    if (!g.lid && w == 5) continue;
    present_.push_back(w);
  }
}

double Container::offset(double t) const {
  if (g_.amplitude == 0.0 || g_.frequency == 0.0) return 0.0;
  const double s = std::sin(2.0 * std::numbers::pi * g_.frequency * t);
  if (g_.ramp > 0.0 && t < g_.ramp) return g_.amplitude * (std::max(t, 0.0) / g_.ramp) * s;
  return g_.amplitude * s;
}

double Container::velocity(double t) const {
  if (g_.amplitude == 0.0 || g_.frequency == 0.0) return 0.0;
  const double w = 2.0 * std::numbers::pi * g_.frequency;
  if (g_.ramp > 0.0 && t < g_.ramp) {
    // d/dt [A (t / T) sin(w t)] = A / T sin(w t) + A (t / T) w cos(w t).
    const double u = std::max(t, 0.0) / g_.ramp;
    return g_.amplitude * (std::sin(w * t) / g_.ramp + u * w * std::cos(w * t));
  }
  return g_.amplitude * w * std::cos(w * t);
}

double Container::position(int wall, double t) const {
  const Plane& p = plane(wall);
  return p.axis == 2 ? p.rest + offset(t) : p.rest;
}

}  // namespace fingering::dem
