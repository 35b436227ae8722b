// fingering theory: the paper's theory on the command line (lib/theory, docs/theory.md).
//
// Sample runs:
//   fingering theory viscosity --lambda-mm 66.7
//   fingering theory dispersion --model eq8 --eta 1.98 --k-range-per-mm 0.005:0.1:20 --json
//   fingering theory dispersion --model chandrasekhar --eta-heavy 1 --eta-light 3 --k-per-mm 0.015
//   fingering theory yield --pressure-pa 800 --lambda-mm 66.7 --critical 15.7
//   fingering theory correlation --shear-rate 1.67
//
// Flags are read as text and checked in theory_flags.cpp (one message style for every number).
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
#include "theory_flags.hpp"
#include "theory_print.hpp"

namespace fingering::app {
namespace {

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
  set_viscosities(model, {f.eta, f.eta_heavy, f.eta_light}, bed);
  if (!f.surface_tension.empty()) {
    if (!theory::model_has_surface_tension(model)) {
      throw InputError("--surface-tension: the " + std::string(theory::model_name(model)) +
                       " model has no surface tension (use chandrasekhar or inviscid)");
    }
    bed.surface_tension = number_in(
        f.surface_tension, "--surface-tension", kSurfaceTension, "N/m", "an interfacial tension");
  }
  const Wavenumbers k = parse_wavenumbers(f.k_list, f.k_range);
  std::vector<double> K;
  for (double k_mm : k.k_per_mm) K.push_back(units::angular(units::per_mm_to_per_m(k_mm)));
  const theory::DispersionCurve curve = theory::dispersion_curve(model, bed, K, k.given);
  print_dispersion(curve, k.k_per_mm, bed, f.json);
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
        ->type_name("NUMBER")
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
        ->type_name("{eq8,eq10,inviscid,chandrasekhar}")
        ->capture_default_str();
    cmd->add_option("--eta", f->eta, "viscosity of both layers, Pa s")->type_name("NUMBER");
    cmd->add_option("--eta-heavy", f->eta_heavy, "viscosity of the heavy (upper) layer, Pa s")
        ->type_name("NUMBER");
    cmd->add_option("--eta-light", f->eta_light, "viscosity of the light (lower) layer, Pa s")
        ->type_name("NUMBER");
    cmd->add_option("--surface-tension",
                    f->surface_tension,
                    "interfacial tension, N/m (chandrasekhar and inviscid only)")
        ->type_name("NUMBER");
    cmd->add_option("--k-per-mm", f->k_list, "wavenumbers k (cycles per mm), K1,K2,...")
        ->type_name("K1,K2,...");
    cmd->add_option("--k-range-per-mm", f->k_range, "wavenumbers MIN:MAX:COUNT, cycles per mm")
        ->type_name("MIN:MAX:COUNT");
    add_bed_flags(cmd, *f);
    cmd->callback([f, &run] { run = [f] { return run_dispersion(*f); }; });
  }
  {
    auto f = std::make_shared<YieldFlags>();
    CLI::App* cmd =
        theory->add_subcommand("yield", "yield stress (Eq. 17) and yield parameter Y (Eq. 18)");
    cmd->add_option("--pressure-pa", f->pressure_pa, "granular pressure at the interface, Pa")
        ->type_name("NUMBER")
        ->required();
    cmd->add_option("--lambda-mm", f->lambda_mm, "characteristic wavelength, mm")
        ->type_name("NUMBER")
        ->required();
    cmd->add_option("--mu-s", f->mu_s, "static friction coefficient mu_s")->capture_default_str();
    cmd->add_option(
           "--critical",
           f->critical,
           "critical yield parameter Y_c: also print the pressure where Y = Y_c (paper: 15.7)")
        ->type_name("NUMBER");
    add_bed_flags(cmd, *f);
    cmd->callback([f, &run] { run = [f] { return run_yield(*f); }; });
  }
  {
    auto f = std::make_shared<CorrelationFlags>();
    CLI::App* cmd = theory->add_subcommand(
        "correlation", "viscosity correlation of ref. [26]: eta_air exp(k0 + k1 rate + k2 phi)");
    cmd->add_option("--shear-rate", f->shear_rate, "shear rate, 1/s (paper: n(k_c) = 1.67)")
        ->type_name("NUMBER")
        ->required();
    cmd->add_option("--phi", f->phi, "solid fraction, in (0, 1]")->capture_default_str();
    cmd->add_flag("--json", f->json, "print one JSON object instead of a table");
    cmd->callback([f, &run] { run = [f] { return run_correlation(*f); }; });
  }
}

}  // namespace fingering::app
