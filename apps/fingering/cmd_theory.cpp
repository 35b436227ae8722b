// fingering theory: the paper's theory on the command line (lib/theory, docs/theory.md).
//
// Sample runs:
//   fingering theory viscosity --lambda-mm 66.7
//   fingering theory dispersion --model eq8 --eta 1.98 --k-range-per-mm 0.005:0.1:20 --json
//   fingering theory dispersion --model chandrasekhar --eta-heavy 1 --eta-light 3 --k-per-mm 0.015
//   fingering theory yield --pressure-pa 800 --lambda-mm 66.7 --critical 15.7
//   fingering theory correlation --shear-rate 1.67
//
// Every numeric flag is read as text and parsed with fingering::parse_double, so a bad value gives
// the same one-line message everywhere ("--phi: expected a finite number, got 'x'"); range checks
// name the flag too. mm and mm⁻¹ are converted to SI right after parsing; the library works in SI.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"
#include "fingering/theory/summaries.hpp"
#include "fingering/theory/theory.hpp"
#include "theory_print.hpp"

namespace fingering::app {
namespace {

// Flags every theory subcommand that needs the bed takes (defaults: the paper's values).
struct BedFlags {
  std::string rho_heavy = "6000";
  std::string rho_light = "2500";
  std::string phi = "0.6";
  std::string g = "9.81";
  bool json = false;
};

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

[[noreturn]] void bad(const std::string& flag,
                      const std::string& expected,
                      const std::string& text) {
  throw InputError(flag + ": expected " + expected + ", got '" + text + "'");
}

// Bounds of the numeric flags (docs/reliability.md lists them). They are wide: they only keep
// out values no bed, lab or planet has, which would otherwise overflow the formulas (Eq. (12)
// with --lambda-mm 1e308 gave eta = -nan) or describe a different physics.
constexpr Range kDensity = Range::above(0.0, 1e5);  // kg/m^3; osmium, the densest solid, is 22,600
constexpr Range kGravity = Range::above(0.0, 1e4);  // m/s^2; centrifuges reach ~1000 g
constexpr Range kWavelengthMm = Range::closed(1e-3, 1e6);   // a micrometre to a kilometre
constexpr Range kWavenumberPerMm = Range::above(0.0, 1e3);  // wavelengths >= 1 um
constexpr Range kViscosity = Range::closed(0.0, 1e9);       // Pa s; glacier ice ~1e13 is no bed
constexpr Range kRatio = Range::closed(1e-6, 1e6);
constexpr Range kSurfaceTension = Range::closed(0.0, 1e3);  // N/m; liquid metals ~1
constexpr Range kPressure = Range::above(0.0, 1e9);         // Pa; 1 GPa crushes the grains
constexpr Range kFriction = Range::above(0.0, 10.0);        // granular mu_s is 0.1..1
constexpr Range kYieldParameter = Range::above(0.0, 1e9);
constexpr Range kShearRate = Range::closed(0.0, 1e3);  // 1/s; ref. [26] fitted rates ~1/s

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

// ---- viscosity ------------------------------------------------------------------------------

struct ViscosityFlags : BedFlags {
  std::string lambda_mm;
  std::string eta_ratio = "1";
};

int run_viscosity(const ViscosityFlags& f) {
  const theory::Bed bed = parse_bed(f);
  const double lambda_mm = number_in(f.lambda_mm,
                                     "--lambda-mm",
                                     kWavelengthMm,
                                     "mm",
                                     "the characteristic wavelength of the fingers");
  const double ratio =
      number_in(f.eta_ratio, "--eta-ratio", kRatio, "", "the viscosity ratio eta_heavy/eta_light");
  const theory::ViscosityEstimate e = theory::estimate_viscosity(
      bed, units::mm_to_m(lambda_mm), ratio, "--lambda-mm " + f.lambda_mm);
  print_viscosity(e, lambda_mm, bed, f.json);
  return 0;
}

// ---- dispersion -----------------------------------------------------------------------------

struct DispersionFlags : BedFlags {
  std::string model = "eq8";
  std::string eta, eta_heavy, eta_light;
  std::string surface_tension;
  std::string k_list, k_range;
};

int run_dispersion(const DispersionFlags& f) {
  const theory::Model model = theory::parse_model(f.model, "--model");
  theory::Bed bed = parse_bed(f);
  const std::string name(theory::model_name(model));
  // Viscosity: --eta, or --eta-heavy with --eta-light; none for the inviscid model.
  const bool any_eta = !f.eta.empty() || !f.eta_heavy.empty() || !f.eta_light.empty();
  if (!theory::model_has_viscosity(model)) {
    if (any_eta) {
      throw InputError(std::string(!f.eta.empty()         ? "--eta"
                                   : !f.eta_heavy.empty() ? "--eta-heavy"
                                                          : "--eta-light") +
                       ": the inviscid model has no viscosity (leave out --eta, --eta-heavy, "
                       "--eta-light)");
    }
    bed.eta_heavy = bed.eta_light = 0.0;
  } else if (!f.eta.empty()) {
    if (!f.eta_heavy.empty() || !f.eta_light.empty()) {
      throw InputError("--eta: give either --eta or --eta-heavy and --eta-light, not both");
    }
    bed.eta_heavy = bed.eta_light = number_in(f.eta, "--eta", kViscosity, "Pa s", "a viscosity");
  } else if (!f.eta_heavy.empty() || !f.eta_light.empty()) {
    if (f.eta_heavy.empty()) throw InputError("--eta-heavy: needed together with --eta-light");
    if (f.eta_light.empty()) throw InputError("--eta-light: needed together with --eta-heavy");
    bed.eta_heavy = number_in(f.eta_heavy, "--eta-heavy", kViscosity, "Pa s", "a viscosity");
    bed.eta_light = number_in(f.eta_light, "--eta-light", kViscosity, "Pa s", "a viscosity");
  } else {
    throw InputError("--eta: the " + name +
                     " model needs a viscosity (--eta, or --eta-heavy and --eta-light)");
  }
  if (!f.surface_tension.empty()) {
    if (!theory::model_has_surface_tension(model)) {
      throw InputError("--surface-tension: the " + name +
                       " model has no surface tension (use chandrasekhar or inviscid)");
    }
    bed.surface_tension = number_in(
        f.surface_tension, "--surface-tension", kSurfaceTension, "N/m", "an interfacial tension");
  }
  // Wavenumbers, cycles per mm at the edge.
  std::vector<double> k_per_mm;
  std::string k_flag;
  if (!f.k_list.empty() && !f.k_range.empty()) {
    throw InputError("--k-per-mm: give either --k-per-mm or --k-range-per-mm, not both");
  } else if (!f.k_list.empty()) {
    k_flag = "--k-per-mm";
    k_per_mm = parse_double_list(f.k_list, k_flag);
  } else if (!f.k_range.empty()) {
    k_flag = "--k-range-per-mm";
    k_per_mm = parse_range(f.k_range, k_flag);
  } else {
    throw InputError(
        "--k-per-mm: give the wavenumbers (--k-per-mm K1,K2,... or --k-range-per-mm "
        "MIN:MAX:COUNT, in mm^-1)");
  }
  for (double k : k_per_mm) {
    if (!(k > 0)) {
      bad(k_flag, "wavenumbers > 0 mm^-1", k_flag == "--k-per-mm" ? f.k_list : f.k_range);
    }
    require_in_range(k, kWavenumberPerMm, k_flag, "wavenumbers in cycles per mm", "mm^-1");
  }
  std::vector<double> K;
  for (double k : k_per_mm) K.push_back(units::angular(units::per_mm_to_per_m(k)));
  const theory::DispersionCurve curve = theory::dispersion_curve(
      model, bed, K, k_flag + " " + (k_flag == "--k-per-mm" ? f.k_list : f.k_range));
  print_dispersion(curve, k_per_mm, bed, f.json);
  return 0;
}

// ---- yield ----------------------------------------------------------------------------------

struct YieldFlags : BedFlags {
  std::string pressure_pa, lambda_mm;
  std::string mu_s = "0.38";
  std::string critical;
};

int run_yield(const YieldFlags& f) {
  const theory::Bed bed = parse_bed(f);
  const double P = number_in(
      f.pressure_pa, "--pressure-pa", kPressure, "Pa", "the granular pressure at the interface");
  const double lambda_mm = number_in(f.lambda_mm,
                                     "--lambda-mm",
                                     kWavelengthMm,
                                     "mm",
                                     "the characteristic wavelength of the fingers");
  const double mu_s = number_in(f.mu_s, "--mu-s", kFriction, "", "a static friction coefficient");
  std::optional<double> Y_c;
  if (!f.critical.empty()) {
    Y_c = number_in(f.critical, "--critical", kYieldParameter, "", "a critical yield parameter");
  }
  const theory::YieldEstimate e =
      theory::estimate_yield(bed,
                             P,
                             units::mm_to_m(lambda_mm),
                             mu_s,
                             Y_c,
                             "--pressure-pa " + f.pressure_pa + " --lambda-mm " + f.lambda_mm);
  print_yield(e, lambda_mm, bed, f.json);
  return 0;
}

// ---- correlation ----------------------------------------------------------------------------

struct CorrelationFlags {
  std::string shear_rate;
  std::string phi = "0.6";
  bool json = false;
};

int run_correlation(const CorrelationFlags& f) {
  const double rate = number_in(f.shear_rate, "--shear-rate", kShearRate, "1/s", "a shear rate");
  const double phi = parse_phi(f.phi);
  const theory::ViscosityCorrelation c;
  const double eta = theory::eta_correlation(rate, phi, c);
  if (!std::isfinite(eta)) {
    throw InputError("eta is not finite for --shear-rate " + f.shear_rate +
                     " (the inputs are outside the range the formulas hold for)");
  }
  print_correlation(rate, phi, c, eta, f.json);
  return 0;
}

}  // namespace

void register_theory(CLI::App& app, Runner& run) {
  CLI::App* theory = app.add_subcommand(
      "theory", "dispersion relations, viscosity from lambda_c, yield parameter (docs/theory.md)");
  theory->require_subcommand(1);

  {
    auto f = std::make_shared<ViscosityFlags>();
    CLI::App* cmd = theory->add_subcommand(
        "viscosity", "granular viscosity from the characteristic wavelength (Eq. 12, and Eq. 8)");
    cmd->add_option("--lambda-mm", f->lambda_mm, "characteristic wavelength lambda_c = 1/k_c, mm")
        ->required();
    cmd->add_option("--eta-ratio", f->eta_ratio, "eta_heavy/eta_light (1: equal viscosities)")
        ->capture_default_str();
    add_bed_flags(cmd, *f);
    cmd->callback([f, &run] { run = [f] { return run_viscosity(*f); }; });
  }
  {
    auto f = std::make_shared<DispersionFlags>();
    CLI::App* cmd = theory->add_subcommand("dispersion", "growth rate n(k) and the fastest mode");
    cmd->add_option("--model", f->model, "eq8 | eq10 | inviscid | chandrasekhar")
        ->capture_default_str();
    cmd->add_option("--eta", f->eta, "viscosity of both layers, Pa s");
    cmd->add_option("--eta-heavy", f->eta_heavy, "viscosity of the heavy (upper) layer, Pa s");
    cmd->add_option("--eta-light", f->eta_light, "viscosity of the light (lower) layer, Pa s");
    cmd->add_option("--surface-tension",
                    f->surface_tension,
                    "interfacial tension, N/m (chandrasekhar and inviscid only)");
    cmd->add_option("--k-per-mm", f->k_list, "wavenumbers k (cycles per mm), K1,K2,...");
    cmd->add_option("--k-range-per-mm", f->k_range, "wavenumbers MIN:MAX:COUNT, cycles per mm");
    add_bed_flags(cmd, *f);
    cmd->callback([f, &run] { run = [f] { return run_dispersion(*f); }; });
  }
  {
    auto f = std::make_shared<YieldFlags>();
    CLI::App* cmd =
        theory->add_subcommand("yield", "yield stress (Eq. 17) and yield parameter Y (Eq. 18)");
    cmd->add_option("--pressure-pa", f->pressure_pa, "granular pressure at the interface, Pa")
        ->required();
    cmd->add_option("--lambda-mm", f->lambda_mm, "characteristic wavelength, mm")->required();
    cmd->add_option("--mu-s", f->mu_s, "static friction coefficient mu_s")->capture_default_str();
    cmd->add_option(
        "--critical",
        f->critical,
        "critical yield parameter Y_c: also print the pressure where Y = Y_c (paper: 15.7)");
    add_bed_flags(cmd, *f);
    cmd->callback([f, &run] { run = [f] { return run_yield(*f); }; });
  }
  {
    auto f = std::make_shared<CorrelationFlags>();
    CLI::App* cmd = theory->add_subcommand(
        "correlation", "viscosity correlation of ref. [26]: eta_air exp(k0 + k1 rate + k2 phi)");
    cmd->add_option("--shear-rate", f->shear_rate, "shear rate, 1/s (paper: n(k_c) = 1.67)")
        ->required();
    cmd->add_option("--phi", f->phi, "solid fraction, in (0, 1]")->capture_default_str();
    cmd->add_flag("--json", f->json, "print one JSON object instead of a table");
    cmd->callback([f, &run] { run = [f] { return run_correlation(*f); }; });
  }
}

}  // namespace fingering::app
