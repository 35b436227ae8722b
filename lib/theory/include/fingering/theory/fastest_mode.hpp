#pragma once
// The fastest-growing mode of a dispersion relation: K_max = argmax n(K) and n_max, found by
// numerical maximisation on ln K (GSL Brent minimiser on −n, after bracketing the maximum by
// walking outwards from the Eq. (12) estimate). Used for every model, Eq10 included, so that the
// closed form Eq. (12) can be checked against it.
//
// Accuracy: K_max to ~1e-8 relative (a maximum is flat: n is resolved to round-off, its location
// only to about sqrt(ε)); n_max to ~1e-15 relative. Cost: ~30 growth-rate evaluations (Eq8:
// ~10 µs).
#include <string>
#include <string_view>

#include "fingering/theory/bed.hpp"
#include "fingering/theory/dispersion.hpp"

namespace fingering::theory {

enum class MaxStatus {
  kFound,          // interior maximum located
  kNoMaximum,      // n(K) increases without bound (inviscid without surface tension)
  kNoConvergence,  // bracketing or minimiser hit its limit (not seen in tests); see `note`
};
std::string_view max_status_name(MaxStatus status);

struct FastestMode {
  MaxStatus status = MaxStatus::kFound;
  double K = 0.0;       // angular wavenumber of the maximum, rad/m (0 unless Found)
  double n = 0.0;       // growth rate there, 1/s (0 unless Found)
  int evaluations = 0;  // growth-rate evaluations spent
  std::string note;     // why there is no maximum, or what failed; empty when Found

  bool found() const { return status == MaxStatus::kFound; }
  /// Wavelength 2π/K_max in m (only when found()).
  double wavelength() const;
};

/// Validates `bed` for `model` (throws InputError like growth_rate()).
FastestMode fastest_mode(Model model, const Bed& bed);

}  // namespace fingering::theory
