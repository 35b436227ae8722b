#pragma once
// Test options for the synthetic generator shared by its test files.
#include "fingering/imaging/synth.hpp"

namespace fingering::imaging::test_fixtures {

// A small frame set that still has real grains: 4 px/mm, 100 mm box, 60 mm high.
inline SynthOptions small_options() {
  SynthOptions o;
  o.px_per_m = 4000.0;
  o.wall_px = 4;
  o.width_px = 408;
  o.height_px = 240;
  o.frames = 100;
  o.fps = 20.0;
  // m, n (1/s), A0 (m), plateau (m), phase: onsets 2.5, 2.9 and 2.3 s; about 25 mm of
  // displacement at the last frame (t = 4.95 s). 4.5 is a mode that fits no window.
  o.modes = {{2.0, 1.2, 0.025e-3, 0.5e-3, 0.3},
             {3.0, 1.6, 0.004e-3, 0.4e-3, 2.0},
             {4.5, 1.0, 0.03e-3, 0.3e-3, 4.0}};
  o.seed = 42;
  return o;
}

}  // namespace fingering::imaging::test_fixtures
