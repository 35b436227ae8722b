#include "theory_print.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "fingering/core/units.hpp"

namespace fingering::app {
namespace {

using Json = nlohmann::ordered_json;

void bed_json(Json& j, const theory::Bed& b) {
  j["rho_heavy_kg_m3"] = b.rho_heavy;
  j["rho_light_kg_m3"] = b.rho_light;
  j["phi"] = b.phi;
  j["g_m_s2"] = b.g;
}

void print_bed(const theory::Bed& b) {
  std::printf(
      "  bed: rho_H = %g kg/m^3, rho_L = %g kg/m^3, phi = %g, g = %g m/s^2 (densities x phi)\n",
      b.rho_heavy,
      b.rho_light,
      b.phi,
      b.g);
}

void print_json(const Json& j) { std::printf("%s\n", j.dump(2).c_str()); }

}  // namespace

void print_viscosity(const theory::ViscosityEstimate& e,
                     double lambda_mm,
                     const theory::Bed& bed,
                     bool json) {
  if (json) {
    Json j;
    j["lambda_mm"] = lambda_mm;
    j["k_c_per_mm"] = 1.0 / lambda_mm;
    j["eta_ratio"] = e.eta_ratio;
    bed_json(j, bed);
    j["eta_pa_s"] = e.eq12.mean();
    j["eta_heavy_pa_s"] = e.eq12.eta_heavy;
    j["eta_light_pa_s"] = e.eq12.eta_light;
    j["eta_eq8_pa_s"] = e.eq8.mean();
    j["eta_eq8_heavy_pa_s"] = e.eq8.eta_heavy;
    j["eta_eq8_light_pa_s"] = e.eq8.eta_light;
    j["n_eq8_at_kc_per_s"] = e.n_eq8;
    j["n_eq10_at_kc_per_s"] = e.n_eq10;
    j["n_eq8_at_kc_eta_eq8_per_s"] = e.n_eq8_eta8;
    j["note"] =
        "eta_pa_s: Eq. (12) inverse; eta_eq8_pa_s: eta for which Eq. (8)'s fastest mode is "
        "k_c; *_pa_s without heavy/light is the mean (eta_H + eta_L)/2; n_*: growth rates "
        "at k_c with the Eq. (12) viscosity (last: with the Eq. (8) one)";
    print_json(j);
    return;
  }
  std::printf("fingering theory viscosity: lambda_c = %g mm (k_c = %g mm^-1), eta_H/eta_L = %g\n",
              lambda_mm,
              1.0 / lambda_mm,
              e.eta_ratio);
  print_bed(bed);
  std::printf("  %-44s %10.4g Pa s  (eta_H %.4g, eta_L %.4g)\n",
              "eta from Eq. (12) inverse",
              e.eq12.mean(),
              e.eq12.eta_heavy,
              e.eq12.eta_light);
  std::printf("  %-44s %10.4g Pa s  (eta_H %.4g, eta_L %.4g)\n",
              "eta with Eq. (8) fastest mode at k_c",
              e.eq8.mean(),
              e.eq8.eta_heavy,
              e.eq8.eta_light);
  std::printf("  %-44s %10.4g 1/s\n", "n(k_c), Eq. (8),  eta from Eq. (12)", e.n_eq8);
  std::printf("  %-44s %10.4g 1/s\n", "n(k_c), Eq. (10), eta from Eq. (12)", e.n_eq10);
  std::printf("  %-44s %10.4g 1/s\n", "n(k_c), Eq. (8),  eta from Eq. (8) maximum", e.n_eq8_eta8);
}

void print_dispersion(const theory::DispersionCurve& c,
                      const std::vector<double>& k_per_mm,
                      const theory::Bed& bed,
                      bool json) {
  const std::string name(theory::model_name(c.model));
  const theory::FastestMode& fm = c.fastest;
  const double k_max_per_mm = units::per_m_to_per_mm(units::cycles(fm.K));
  const bool viscous = theory::model_has_viscosity(c.model);
  if (json) {
    Json j;
    j["model"] = name;
    bed_json(j, bed);
    j["eta_heavy_pa_s"] = viscous ? Json(bed.eta_heavy) : Json(nullptr);
    j["eta_light_pa_s"] = viscous ? Json(bed.eta_light) : Json(nullptr);
    j["surface_tension_n_m"] = bed.surface_tension;
    Json points = Json::array();
    for (std::size_t i = 0; i < c.K.size(); ++i) {
      points.push_back({{"k_per_mm", k_per_mm[i]},
                        {"n_per_s", c.rates[i].n},
                        {"status", std::string(theory::status_name(c.rates[i].status))}});
    }
    j["points"] = points;
    j["k_max_per_mm"] = fm.found() ? Json(k_max_per_mm) : Json(nullptr);
    j["lambda_max_mm"] = fm.found() ? Json(1.0 / k_max_per_mm) : Json(nullptr);
    j["n_max_per_s"] = fm.found() ? Json(fm.n) : Json(nullptr);
    j["max_status"] = std::string(theory::max_status_name(fm.status));
    j["note"] = fm.note.empty() ? Json(nullptr) : Json(fm.note);
    print_json(j);
    return;
  }
  std::printf("fingering theory dispersion: model %s", name.c_str());
  if (viscous) std::printf(", eta_H = %g Pa s, eta_L = %g Pa s", bed.eta_heavy, bed.eta_light);
  if (bed.surface_tension > 0) std::printf(", T = %g N/m", bed.surface_tension);
  std::printf("\n");
  print_bed(bed);
  std::printf("  %14s  %14s  %s\n", "k (1/mm)", "n (1/s)", "status");
  for (std::size_t i = 0; i < c.K.size(); ++i) {
    std::printf("  %14.6g  %14.6g  %s\n",
                k_per_mm[i],
                c.rates[i].n,
                std::string(theory::status_name(c.rates[i].status)).c_str());
  }
  if (fm.found()) {
    std::printf("  fastest mode: k_max = %.6g 1/mm (lambda = %.6g mm), n_max = %.6g 1/s\n",
                k_max_per_mm,
                1.0 / k_max_per_mm,
                fm.n);
  } else {
    std::printf("  fastest mode: none (%s)\n", fm.note.c_str());
  }
}

void print_yield(const theory::YieldEstimate& e,
                 double lambda_mm,
                 const theory::Bed& bed,
                 bool json) {
  if (json) {
    Json j;
    j["pressure_pa"] = e.pressure_pa;
    j["lambda_mm"] = lambda_mm;
    j["mu_s"] = e.mu_s;
    bed_json(j, bed);
    j["tau_y_pa"] = e.tau_y;
    j["Y"] = e.Y;
    if (e.Y_c) {
      j["Y_c"] = *e.Y_c;
      j["critical_pressure_pa"] = e.critical_pressure_pa;
      j["fingering_expected"] = e.fingering_expected();
    }
    print_json(j);
    return;
  }
  std::printf("fingering theory yield: P = %g Pa, lambda_c = %g mm, mu_s = %g\n",
              e.pressure_pa,
              lambda_mm,
              e.mu_s);
  print_bed(bed);
  std::printf("  %-36s %12.6g Pa\n", "yield stress tau_y = mu_s P (17)", e.tau_y);
  std::printf("  %-36s %12.6g\n", "yield parameter Y (18)", e.Y);
  if (e.Y_c) {
    std::printf("  %-36s %12.6g Pa  (Y = %g there; fingering expected: %s)\n",
                "critical pressure",
                e.critical_pressure_pa,
                *e.Y_c,
                e.fingering_expected() ? "yes, Y > Y_c" : "no, Y <= Y_c");
  }
}

void print_correlation(
    double shear_rate, double phi, const theory::ViscosityCorrelation& c, double eta, bool json) {
  if (json) {
    Json j;
    j["shear_rate_per_s"] = shear_rate;
    j["phi"] = phi;
    j["eta_air_pa_s"] = c.eta_air;
    j["k0"] = c.k0;
    j["k1"] = c.k1;
    j["k2"] = c.k2;
    j["eta_pa_s"] = eta;
    print_json(j);
    return;
  }
  std::printf(
      "fingering theory correlation (ref. [26]): eta = eta_air exp(k0 + k1 rate + k2 phi)\n");
  std::printf("  eta_air = %g Pa s, k0 = %g, k1 = %g s, k2 = %g\n", c.eta_air, c.k0, c.k1, c.k2);
  std::printf("  shear rate %g 1/s, phi %g: eta = %.6g Pa s\n", shear_rate, phi, eta);
}

}  // namespace fingering::app
