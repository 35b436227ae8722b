#pragma once
// Does the interface live in the basis it is analysed in? (docs/theory.md, "Mode basis")
//
// A periodic interface, cos(2 pi m x / L + phi), has a sine part that is no side-wall mode: in the
// wall basis cos(pi j x / L) its cosine part is the even mode j = 2m and its sine part spreads
// over the odd modes j = 2m +- 1, 2m +- 3, ... (amplitude 8m / (pi (4m^2 - j^2)) of it), the
// odd/even pattern that made leaked odd modes "grow". The reverse: an odd wall mode has no period
// that fits L and spreads over the sines of every box mode. Both bases hold the same functions
// per highest k (wall modes j <= 2M, box modes m <= M: 2M functions each), so the test compares
// equal-size least-squares fits: from M = 1 up, the first M at which one basis fits the profile
// down to the noise floor (the residual that both reach at a high M), the other basis leaves
// its leakage in the residual. When that residual's excess over the floor is significant and at
// least twice the excess of the other basis, the profile belongs to the other basis.
// An interface of even wall modes only is both: it is periodic and has zero slope at the walls,
// and no warning is due.
#include <cstddef>
#include <optional>
#include <string>

#include "fingering/core/interface_history.hpp"
#include "fingering/spectral/spectrum.hpp"

namespace fingering::spectral {

struct BasisCheck {
  bool decided = false;            ///< the profile had enough signal and samples to tell
  std::size_t frame = 0;           ///< the frame tested: the largest variance of z
  int modes = 0;                   ///< M: box modes 1..M and wall modes 1..2M at the comparison
  double wall_rms_m = 0;           ///< residual rms of the wall fit at M
  double box_rms_m = 0;            ///< residual rms of the box fit at M
  double floor_rms_m = 0;          ///< the residual both reach at the highest M tried
  Basis fits = Basis::kWallModes;  ///< which basis fits better (meaningful when decided)
  bool mismatch = false;           ///< decided, and `fits` is not the basis used
  /// One sentence when mismatch (no flag names: the front ends add theirs), else empty.
  std::string message;
};

/// Tests the frame of `history` with the largest variance of z (valid columns only) among those
/// before `until_s` (e.g. the time the interface nears the region's edge, where clamped heights
/// fit no basis; all frames when none is earlier) against the basis `used` (kWindowFft is
/// compared as the wall basis is: it is no box basis either). Never throws on odd input: too
/// few columns or too little signal leave decided false.
BasisCheck check_basis(const InterfaceHistory& history,
                       Basis used,
                       std::optional<double> until_s = std::nullopt);

/// The same test on one profile z at positions x (box coordinates, 0 = left wall).
BasisCheck check_basis_profile(const std::vector<double>& x_m,
                               const std::vector<double>& z_m,
                               double box_width_m,
                               Basis used);

}  // namespace fingering::spectral
