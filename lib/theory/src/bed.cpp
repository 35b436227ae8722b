#include "fingering/theory/bed.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "fingering/core/error.hpp"

namespace fingering::theory {
namespace {

std::string format(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

void require(bool ok, const std::string& what, double value, const std::string& expected) {
  if (!ok) throw InputError(what + " = " + format(value) + ": expected " + expected);
}

}  // namespace

void Bed::validate_densities() const {
  require(
      std::isfinite(rho_heavy) && rho_heavy > 0, "rho_heavy", rho_heavy, "a density > 0 kg/m^3");
  require(
      std::isfinite(rho_light) && rho_light > 0, "rho_light", rho_light, "a density > 0 kg/m^3");
  require(std::isfinite(phi) && phi > 0 && phi <= 1, "phi", phi, "a solid fraction in (0, 1]");
  require(std::isfinite(g) && g > 0, "g", g, "a gravitational acceleration > 0 m/s^2");
  if (!(rho_heavy > rho_light)) {
    throw InputError("rho_heavy = " + format(rho_heavy) + " <= rho_light = " + format(rho_light) +
                     " kg/m^3: stable, no mode grows (the upper layer must be the denser one)");
  }
}

void Bed::validate() const {
  validate_densities();
  require(std::isfinite(eta_heavy) && eta_heavy >= 0,
          "eta_heavy",
          eta_heavy,
          "a viscosity >= 0 Pa s (set it)");
  require(std::isfinite(eta_light) && eta_light >= 0,
          "eta_light",
          eta_light,
          "a viscosity >= 0 Pa s (set it)");
  require(std::isfinite(surface_tension) && surface_tension >= 0,
          "surface_tension",
          surface_tension,
          "a surface tension >= 0 N/m");
}

Bed with_viscosity(Bed base, double eta) { return with_viscosities(base, eta, eta); }

Bed with_viscosities(Bed base, double eta_heavy, double eta_light) {
  base.eta_heavy = eta_heavy;
  base.eta_light = eta_light;
  return base;
}

}  // namespace fingering::theory
