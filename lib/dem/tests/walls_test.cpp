// The container's motion: the sinusoid and its optional amplitude ramp, against independent
// evaluations (the position's numerical derivative for the velocity).
#include "fingering/dem/walls.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fingering::dem {
namespace {

ContainerGeometry vibrated(double ramp) {
  ContainerGeometry g;
  g.amplitude = 1e-3;
  g.frequency = 10.0;
  g.ramp = ramp;
  return g;
}

TEST(ContainerMotion, WithoutRampStartsAtFullSpeed) {
  const Container c(vibrated(0.0));
  EXPECT_EQ(c.offset(0.0), 0.0);
  EXPECT_DOUBLE_EQ(c.velocity(0.0), 1e-3 * 2.0 * std::numbers::pi * 10.0);  // 0.063 m/s
  EXPECT_DOUBLE_EQ(c.offset(0.025), 1e-3);
}

TEST(ContainerMotion, RampStartsAtRestAndReachesTheFullAmplitude) {
  const double ramp = 0.5;
  const Container c(vibrated(ramp));
  const Container full(vibrated(0.0));
  EXPECT_EQ(c.offset(0.0), 0.0);
  EXPECT_EQ(c.velocity(0.0), 0.0);
  // Half way through the ramp: half the amplitude at a crest (t = 0.225 s: sin = 1).
  EXPECT_NEAR(c.offset(0.225), 0.45 * 1e-3, 1e-15);
  // After the ramp, the same motion as without one.
  for (double t : {0.5, 0.61, 1.234}) {
    EXPECT_EQ(c.offset(t), full.offset(t)) << t;
    EXPECT_EQ(c.velocity(t), full.velocity(t)) << t;
  }
  // The velocity is the derivative of the position, inside the ramp too.
  for (double t : {0.013, 0.1, 0.2371, 0.4}) {
    const double h = 1e-7;
    const double numeric = (c.offset(t + h) - c.offset(t - h)) / (2 * h);
    EXPECT_NEAR(c.velocity(t), numeric, 1e-8) << t;
  }
}

}  // namespace
}  // namespace fingering::dem
