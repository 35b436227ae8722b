#include "fingering/dem/contact_law.hpp"

#include <cmath>
#include <numbers>

namespace fingering::dem {

PairConstants make_pair_constants(const Material& a,
                                  const Material& b,
                                  double restitution,
                                  double friction,
                                  double rolling,
                                  bool limit_force) {
  PairConstants pc;
  const double ea = a.youngs_modulus_pa, eb = b.youngs_modulus_pa;
  const double na = a.poisson_ratio, nb = b.poisson_ratio;
  pc.e_star = 1.0 / ((1.0 - na * na) / ea + (1.0 - nb * nb) / eb);
  pc.g_star = 1.0 / (2.0 * (2.0 - na) * (1.0 + na) / ea + 2.0 * (2.0 - nb) * (1.0 + nb) / eb);
  const double log_e = std::log(restitution);
  const double beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  pc.damp = -2.0 * beta;
  pc.friction = friction;
  pc.rolling = rolling;
  if (limit_force) pc.fn_floor = 0.0;
  const double sqrt_five_sixths = std::sqrt(5.0 / 6.0);
  pc.kn_factor = 4.0 / 3.0 * pc.e_star;
  pc.kt_factor = 8.0 * pc.g_star;
  pc.gn_factor = pc.damp * sqrt_five_sixths * std::sqrt(2.0 * pc.e_star);
  pc.gt_factor = pc.damp * sqrt_five_sixths * std::sqrt(8.0 * pc.g_star);
  return pc;
}

double rayleigh_time(double radius, double density, const Material& m) {
  const double g = m.youngs_modulus_pa / (2.0 * (1.0 + m.poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / g) / (0.1631 * m.poisson_ratio + 0.8766);
}

double hertz_contact_time(double meff, double reff, double e_star, double v) {
  return 2.868265699 * std::pow(meff * meff / (reff * e_star * e_star * v), 0.2);
}

}  // namespace fingering::dem
