#include "fingering/simulate/fluidisation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/coupling/drag.hpp"
#include "fingering/gas/options.hpp"
#include "fingering/simulate/driver.hpp"
#include "fingering/simulate/gas_coupling.hpp"
#include "fingering/simulate/initial.hpp"

namespace fingering::simulate {
using dem::Engine;
using dem::ParticleState;
namespace {

// Mean gas-grid void fraction of the cells wholly inside [one cell, top - one cell] with top the
// nominal layer height: away from the distributor and the free surface, where the kernel smears
// the bed's edge (and the highest grain would make a noisy top).
double grid_void_fraction(const GasCoupling& gas, double top_m, double fallback) {
  const gas::Grid& g = gas.grid();
  const gas::CellField& eps = gas.solver()->void_fraction();
  const double h = g.spacing_m[2];
  double sum = 0.0;
  int count = 0;
  for (int k = 1; k < g.n[2] && g.lo[2] + (k + 2) * h <= top_m + 1e-12; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i, ++count) sum += eps[Eigen::Index(g.cell(i, j, k))];
  return count > 0 ? sum / count : fallback;
}

/// One hold of the sweep, sampled on the coupling steps from step `from` of the hold on (added
/// after the gas, so that it reads the gas just exchanged): the pressure drop and the force on
/// the distributor, window sums, and the bed's z momentum at the window's start.
class HoldSampler : public Hook {
 public:
  HoldSampler(const GasCoupling& gas,
              const Config& c,
              std::int64_t hold_start,
              std::int64_t from,
              double area)
      : gas_(gas), c_(c), start_(hold_start), from_(from), area_(area) {}
  void before_step(Engine& e) override {
    const std::int64_t k = e.step_count() - start_;
    if (k == from_) momentum_start = bed_momentum(e.state());
    sample_ = gas_.exchanged_now(e) && k >= from_;
    if (sample_) {
      pressure_drop_pa +=
          gas_.solver()->inlet_pressure_pa() - c_.gas.outlet_pressure_pa -
          c_.gas.density_kg_per_m3 * c_.engine.gravity_m_per_s2 * c_.container.height;
      ++samples;
    }
  }
  bool records(std::int64_t) const override { return sample_; }
  bool after_step(Engine& e) override {
    if (sample_) distributor_pa -= e.diagnostics().wall_force[4][2] / area_;
    return false;
  }
  static double bed_momentum(const ParticleState& s) {
    double p = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) p += s.mass[i] * s.vz[i];
    return p;
  }

  int samples = 0;
  double pressure_drop_pa = 0.0, distributor_pa = 0.0, momentum_start = 0.0;

 private:
  const GasCoupling& gas_;
  const Config& c_;
  std::int64_t start_, from_;
  double area_;
  bool sample_ = false;
};

}  // namespace

Config fluidisation_column() {
  Config c;
  c.preset = "custom";
  c.container.width = 0.015;
  c.container.depth = 0.01;
  c.container.height = 0.08;
  c.container.periodic_x = true;
  c.container.amplitude = 0.0;
  c.wall.friction = 0.0;
  c.light.layer_height_m = 0.01;
  c.heavy.layer_height_m = 0.0;
  c.insertion.settle_time_s = 0.08;
  c.gas.enabled = true;
  c.gas.cell_size_m = 2.5e-3;
  return c;
}

Config single_species(Config c, Species s) {
  // The heavy layer is emptied below: a height given for it was dropped without a word
  // (issue 23 #12), though the curve refuses a heavy layer.
  if (c.heavy.layer_height_m != 0.0 && c.explicitly_set.count("heavy.layer_height_m"))
    throw InputError("heavy.layer_height_m = " + number_text(c.heavy.layer_height_m) +
                     ": a fluidisation curve is of one species, whose bed height is "
                     "light.layer_height_m (for either species); expected 0");
  if (s == Species::kHeavy) {
    const double layer = c.light.layer_height_m;
    const int type = c.light.type;  // the types must stay distinct
    c.light = c.heavy;
    c.light.layer_height_m = layer;
    c.light.type = type;
  }
  c.heavy.layer_height_m = 0.0;
  return c;
}

double checked_fluidisation_dt(const Config& c, const FluidisationOptions& o) {
  if (!c.gas.enabled) throw InputError("gas.enabled: a fluidisation curve needs the gas on");
  if (c.heavy.layer_height_m != 0.0)
    throw InputError("heavy.layer_height_m: a fluidisation curve is of one species (set it to 0)");
  if (!(c.light.layer_height_m > 0.0))
    throw InputError("light.layer_height_m: the bed is empty (expected > 0)");
  if (o.velocities_m_per_s.empty())
    throw InputError(o.velocities_name + ": give at least one inlet velocity");
  for (std::size_t i = 0; i < o.velocities_m_per_s.size(); ++i) {
    const double u = o.velocities_m_per_s[i];
    if (!(u > 0.0 && u <= gas::kMaxInletVelocity_m_per_s))
      throw InputError(o.velocities_name + ": velocities in (0, " +
                       number_text(gas::kMaxInletVelocity_m_per_s) + "] m/s expected, got " +
                       std::to_string(u));
    if (i > 0 && !(u > o.velocities_m_per_s[i - 1]))
      throw InputError(o.velocities_name + ": velocities must increase (a fluidisation sweep)");
  }
  // The curve weighs the bed against the gas: without gravity there is no weight to lift (and
  // U_mf's formulas divide by it: an assertion, exit 1, before).
  if (!(c.engine.gravity_m_per_s2 > 0.0))
    throw InputError("gravity_m_per_s2 = " + number_text(c.engine.gravity_m_per_s2) +
                     ": a fluidisation curve needs gravity (expected > 0 m/s^2)");
  if (!(c.gas.density_kg_per_m3 < c.light.density_kg_per_m3))
    throw InputError("gas.density_kg_per_m3 = " + number_text(c.gas.density_kg_per_m3) +
                     ": a fluidisation curve needs grains heavier than the gas (the bed's "
                     "density is " +
                     number_text(c.light.density_kg_per_m3) + " kg/m^3)");
  return checked_poured_dt(c, false);
}

FluidisationCurve fluidisation_curve(const Config& c, const FluidisationOptions& o, bool quiet) {
  const double dt = checked_fluidisation_dt(c, o);
  Engine e = prepare_poured(c, dt, quiet);
  const ParticleState& s = e.state();
  const double area = c.container.width * c.container.depth;
  FluidisationCurve r;
  r.particles = s.size();
  r.diameter_m = c.light.diameter_m;
  r.density_kg_per_m3 = c.light.density_kg_per_m3;
  double buoyant_weight = 0.0, solid_volume = 0.0, top = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[i], 3);
    solid_volume += v;
    buoyant_weight += (s.mass[i] - c.gas.density_kg_per_m3 * v) * c.engine.gravity_m_per_s2;
    top = std::max(top, s.z[i] + s.radius[i]);
  }
  r.weight_per_area_pa = buoyant_weight / area;
  r.bed_void_fraction_top = 1.0 - solid_volume / (area * top);
  const auto u_mf = [&](double eps) {
    return coupling::minimum_fluidisation_velocity(r.diameter_m,
                                                   r.density_kg_per_m3,
                                                   eps,
                                                   c.gas.density_kg_per_m3,
                                                   c.gas.viscosity_pa_s,
                                                   c.engine.gravity_m_per_s2);
  };
  r.u_mf_koch_hill_04_m_per_s = u_mf(0.4);
  r.u_mf_wen_yu_m_per_s = coupling::wen_yu_minimum_fluidisation_velocity(r.diameter_m,
                                                                         r.density_kg_per_m3,
                                                                         c.gas.density_kg_per_m3,
                                                                         c.gas.viscosity_pa_s,
                                                                         c.engine.gravity_m_per_s2);

  GasCoupling gas(c, dt);
  // A fluidised bed bubbles, so its pressure drop swings by tens of percent; the mean over a
  // window equals the weight up to the change of the bed's momentum over the window (Newton for
  // the bed, walls frictionless), which is reported beside it.
  bool first = true;
  for (double u : o.velocities_m_per_s) {
    gas.set_inlet_velocity(u);
    FluidisationPoint pt;
    pt.u_m_per_s = u;
    pt.fixed_bed = u <= r.u_mf_koch_hill_04_m_per_s;
    const std::int64_t hold =
        std::llround((pt.fixed_bed ? o.fixed_hold_s : o.fluidised_hold_s) / dt);
    const std::int64_t from = pt.fixed_bed ? hold / 2 : std::llround(o.fluidised_skip_s / dt);
    HoldSampler sampler(gas, c, e.step_count(), from, area);
    Driver driver;
    driver.add(gas);
    driver.add(sampler);
    driver.run(e, e.step_count() + hold);
    if (sampler.samples == 0)
      throw InputError(o.velocities_name + ": a hold at " + std::to_string(u) +
                       " m/s has no coupling step to average (longer holds or a shorter "
                       "gas.coupling_interval_s)");
    pt.pressure_drop_pa = sampler.pressure_drop_pa / sampler.samples;
    pt.distributor_pa = sampler.distributor_pa / sampler.samples;
    pt.momentum_rate_pa = (HoldSampler::bed_momentum(s) - sampler.momentum_start) /
                          (static_cast<double>(hold - from) * dt) / area;
    if (first)
      r.bed_void_fraction_grid =
          grid_void_fraction(gas, c.light.layer_height_m, r.bed_void_fraction_top);
    first = false;
    r.points.push_back(pt);
  }
  r.u_mf_koch_hill_m_per_s = u_mf(r.bed_void_fraction_grid);
  // The fixed-bed branch dp = a U + b U^2 by least squares (exact through two points).
  double s22 = 0, s23 = 0, s33 = 0, sy2 = 0, sy3 = 0;
  int fixed = 0;
  for (const FluidisationPoint& p : r.points) {
    if (!p.fixed_bed) continue;
    const double u = p.u_m_per_s;
    s22 += u * u, s23 += u * u * u, s33 += u * u * u * u;
    sy2 += p.pressure_drop_pa * u, sy3 += p.pressure_drop_pa * u * u;
    ++fixed;
  }
  r.u_mf_sweep_m_per_s = std::numeric_limits<double>::quiet_NaN();
  const double det = s22 * s33 - s23 * s23;
  if (fixed >= 2 && det > 0) {
    const double a = (sy2 * s33 - sy3 * s23) / det, b = (s22 * sy3 - s23 * sy2) / det;
    const double W = r.weight_per_area_pa;
    if (std::abs(b) > 1e-12 * std::abs(a))
      r.u_mf_sweep_m_per_s = (-a + std::sqrt(a * a + 4 * b * W)) / (2 * b);
    else if (a > 0)
      r.u_mf_sweep_m_per_s = W / a;
  }
  return r;
}

}  // namespace fingering::simulate
