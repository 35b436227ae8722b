#pragma once
// How `fingering theory` turns its flags into typed inputs. Every numeric flag is read as text
// and parsed with fingering::parse_double, so a bad value gives the same one-line message
// everywhere ("--phi: expected a finite number, got 'x'"); range checks name the flag too. mm and
// mm^-1 are converted to SI here; the library works in SI.
#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/core/checks.hpp"
#include "fingering/theory/bed.hpp"
#include "fingering/theory/theory.hpp"

namespace fingering::app {

// Bounds of the numeric flags (docs/reliability.md lists them). They are wide: they only keep
// out values no bed, lab or planet has, which would otherwise overflow the formulas (Eq. (12)
// with --lambda-mm 1e308 gave eta = -nan) or describe a different physics.
inline constexpr Range kWavelengthMm = Range::closed(1e-3, 1e6);  // a micrometre to a kilometre
inline constexpr Range kRatio = Range::closed(1e-6, 1e6);
inline constexpr Range kSurfaceTension = Range::closed(0.0, 1e3);  // N/m; liquid metals ~1
inline constexpr Range kPressure = Range::above(0.0, 1e9);         // Pa; 1 GPa crushes the grains
inline constexpr Range kFriction = Range::above(0.0, 10.0);        // granular mu_s is 0.1..1
inline constexpr Range kYieldParameter = Range::above(0.0, 1e9);
inline constexpr Range kShearRate = Range::closed(0.0, 1e3);  // 1/s; ref. [26] fitted rates ~1/s

/// Flags every theory subcommand that needs the bed takes (defaults: the paper's values).
struct BedFlags {
  std::string rho_heavy = "6000";
  std::string rho_light = "2500";
  std::string phi = "0.6";
  std::string g = "9.81";
  bool json = false;
};

void add_bed_flags(CLI::App* cmd, BedFlags& f);
/// The bed of the flags; InputError naming the flag (the upper layer must be the denser one).
theory::Bed parse_bed(const BedFlags& f);

/// A number flag within `range` (InputError naming `flag`, the unit and why the range).
double number_in(const std::string& text,
                 const std::string& flag,
                 const Range& range,
                 std::string_view unit,
                 std::string_view reason);
double parse_phi(const std::string& text);

/// --eta, or --eta-heavy with --eta-light (none for the inviscid model), into `bed`.
struct ViscosityFlagsText {
  std::string eta, eta_heavy, eta_light;
};
void set_viscosities(theory::Model model, const ViscosityFlagsText& f, theory::Bed& bed);

/// --k-per-mm K1,K2,... or --k-range-per-mm MIN:MAX:COUNT (cycles per mm, as given), and the
/// flag with its text for messages ("--k-per-mm 0.01,0.02").
struct Wavenumbers {
  std::vector<double> k_per_mm;
  std::string given;
};
Wavenumbers parse_wavenumbers(const std::string& list, const std::string& range);

}  // namespace fingering::app
