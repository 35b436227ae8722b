#include "theory_flags.hpp"

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"

namespace fingering::app {
namespace {

constexpr Range kDensity = Range::above(0.0, 1e5);  // kg/m^3; osmium, the densest solid, is 22,600
constexpr Range kGravity = Range::above(0.0, 1e4);  // m/s^2; centrifuges reach ~1000 g
constexpr Range kWavenumberPerMm = Range::above(0.0, 1e3);  // wavelengths >= 1 um
constexpr Range kViscosity = Range::closed(0.0, 1e9);       // Pa s; glacier ice ~1e13 is no bed

double viscosity(const std::string& text, const std::string& flag) {
  return number_in(text, flag, kViscosity, "Pa s", "a viscosity");
}

}  // namespace

void add_bed_flags(CLI::App* cmd, BedFlags& f) {
  cmd->add_option("--rho-heavy", f.rho_heavy, "particle density of the heavy (upper) layer, kg/m^3")
      ->capture_default_str();
  cmd->add_option("--rho-light", f.rho_light, "particle density of the light (lower) layer, kg/m^3")
      ->capture_default_str();
  cmd->add_option("--phi", f.phi, "bulk solid fraction, in (0, 1] (1: fluids)")
      ->capture_default_str();
  cmd->add_option("--g", f.g, "gravitational acceleration, m/s^2")->capture_default_str();
  cmd->add_flag("--json", f.json, "print one JSON object instead of a table");
}

double number_in(const std::string& text,
                 const std::string& flag,
                 const Range& range,
                 std::string_view unit,
                 std::string_view reason) {
  return require_in_range(parse_double(text, flag), range, flag, reason, unit);
}

double parse_phi(const std::string& text) {
  return number_in(
      text, "--phi", Range::above(0.0, 1.0), "", "a bulk solid fraction; 1 for fluids");
}

theory::Bed parse_bed(const BedFlags& f) {
  theory::Bed b;
  b.rho_heavy = number_in(f.rho_heavy, "--rho-heavy", kDensity, "kg/m^3", "a particle density");
  b.rho_light = number_in(f.rho_light, "--rho-light", kDensity, "kg/m^3", "a particle density");
  b.phi = parse_phi(f.phi);
  b.g = number_in(f.g, "--g", kGravity, "m/s^2", "a gravitational acceleration");
  if (!(b.rho_heavy > b.rho_light)) {
    throw InputError("--rho-heavy " + f.rho_heavy + " <= --rho-light " + f.rho_light +
                     " kg/m^3: stable, no mode grows (the upper layer must be the denser one)");
  }
  b.validate_densities();  // cannot fail after the checks above; keeps the library the authority
  return b;
}

void set_viscosities(theory::Model model, const ViscosityFlagsText& f, theory::Bed& bed) {
  const bool heavy = !f.eta_heavy.empty(), light = !f.eta_light.empty();
  if (!theory::model_has_viscosity(model)) {
    if (!f.eta.empty() || heavy || light) {
      throw InputError(std::string(!f.eta.empty() ? "--eta"
                                   : heavy        ? "--eta-heavy"
                                                  : "--eta-light") +
                       ": the inviscid model has no viscosity (leave out --eta, --eta-heavy, "
                       "--eta-light)");
    }
    bed.eta_heavy = bed.eta_light = 0.0;
  } else if (!f.eta.empty()) {
    if (heavy || light) {
      throw InputError("--eta: give either --eta or --eta-heavy and --eta-light, not both");
    }
    bed.eta_heavy = bed.eta_light = viscosity(f.eta, "--eta");
  } else if (heavy || light) {
    if (!heavy) throw InputError("--eta-heavy: needed together with --eta-light");
    if (!light) throw InputError("--eta-light: needed together with --eta-heavy");
    bed.eta_heavy = viscosity(f.eta_heavy, "--eta-heavy");
    bed.eta_light = viscosity(f.eta_light, "--eta-light");
  } else {
    throw InputError("--eta: the " + std::string(theory::model_name(model)) +
                     " model needs a viscosity (--eta, or --eta-heavy and --eta-light)");
  }
}

Wavenumbers parse_wavenumbers(const std::string& list, const std::string& range) {
  if (!list.empty() && !range.empty()) {
    throw InputError("--k-per-mm: give either --k-per-mm or --k-range-per-mm, not both");
  }
  if (list.empty() && range.empty()) {
    throw InputError(
        "--k-per-mm: give the wavenumbers (--k-per-mm K1,K2,... or --k-range-per-mm "
        "MIN:MAX:COUNT, in mm^-1)");
  }
  const std::string flag = !list.empty() ? "--k-per-mm" : "--k-range-per-mm";
  const std::string& text = !list.empty() ? list : range;
  Wavenumbers w{!list.empty() ? parse_double_list(list, flag) : parse_range(range, flag),
                flag + " " + text};
  for (double k : w.k_per_mm) {
    if (!(k > 0)) {
      throw InputError(flag + ": expected wavenumbers > 0 mm^-1, got '" + text + "'");
    }
    require_in_range(k, kWavenumberPerMm, flag, "wavenumbers in cycles per mm", "mm^-1");
  }
  return w;
}

}  // namespace fingering::app
