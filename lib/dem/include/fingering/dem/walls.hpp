#pragma once
// The container: planar walls treated as particles of infinite radius (the paper's model).
// Side walls at x = x0 and x0 + width (absent when periodic in x), front/back at y = y0 and
// y0 + depth, the bottom (gas distributor) at z = z0, an optional lid at z0 + height. The whole
// container moves rigidly along z: z(t) = A sin(2 pi f t), velocity A 2 pi f cos(2 pi f t); both
// enter every wall contact (position in the overlap, velocity in the relative velocity).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace fingering::dem {

enum class WallId : int { kXLo = 0, kXHi, kYLo, kYHi, kBottom, kLid };
inline constexpr int kWallCount = 6;
const char* wall_name(int wall);

struct ContainerGeometry {
  double x0 = 0.0, y0 = 0.0, z0 = 0.0;
  double width = 0.1, depth = 0.01, height = 0.2;
  bool periodic_x = false;
  bool lid = false;
  double amplitude = 0.0;  ///< m
  double frequency = 0.0;  ///< Hz
  /// The amplitude grows linearly from 0 to `amplitude` over the first `ramp` seconds (0: the
  /// full amplitude at once, when the container starts at A 2 pi f). The position is continuous;
  /// the velocity jumps by A / ramp sin(2 pi f ramp) at t = ramp (0 for a whole number of
  /// half periods).
  double ramp = 0.0;  ///< s
};

struct Plane {
  int axis = 0;       ///< 0, 1, 2
  double sign = 1.0;  ///< +1: the wall's normal points to +axis (particles above it)
  double rest = 0.0;  ///< position along axis at rest, m
};

class Container {
 public:
  explicit Container(const ContainerGeometry& g);
  const ContainerGeometry& geometry() const { return g_; }
  /// Walls present (in WallId order, absent walls skipped).
  const std::vector<int>& walls() const { return present_; }
  const Plane& plane(int wall) const { return planes_[static_cast<std::size_t>(wall)]; }
  /// Vertical offset and velocity of the container at time t.
  double offset(double t) const;
  double velocity(double t) const;
  /// Position of the wall along its axis at time t.
  double position(int wall, double t) const;

 private:
  ContainerGeometry g_;
  std::array<Plane, kWallCount> planes_{};
  std::vector<int> present_;
};

}  // namespace fingering::dem
