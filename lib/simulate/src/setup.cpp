#include "fingering/simulate/setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"

namespace fingering::simulate {

dem::LayerSpec layer_spec(const Config& c, const SpeciesConfig& s, std::uint8_t species) {
  return dem::LayerSpec{species,
                        0.5 * s.diameter_m,
                        s.size_spread,
                        s.density_kg_per_m3,
                        s.layer_height_m,
                        c.insertion.packing_fraction};
}

dem::EngineParams engine_params(const Config& c, double dt) {
  return dem::engine_params(
      c.engine,
      c.container,
      c.contact,
      c.wall,
      {{c.light.type, c.light.density_kg_per_m3}, {c.heavy.type, c.heavy.density_kg_per_m3}},
      dt);
}

dem::EngineParams settling_params(const Config& c, double dt) {
  dem::EngineParams still = engine_params(c, dt);
  still.container = dem::at_rest(c.container);
  return still;
}

std::int64_t steps_per(double interval_s, double dt, const std::string& name) {
  return std::max<std::int64_t>(1, step_count(interval_s, dt, name));
}

void check_step_counts(const Config& c, double dt) {
  step_count(c.run.duration_s, dt, "duration_s");
  step_count(c.insertion.settle_time_s, dt, "insertion.settle_time_s");
  steps_per(c.run.log_interval_s, dt, "log_interval_s");
  steps_per(c.run.snapshot_interval_s, dt, "snapshot_interval_s");
  steps_per(c.run.checkpoint_interval_s, dt, "checkpoint_interval_s");
  if (c.gas.enabled) steps_per(c.gas.coupling_interval_s, dt, "gas.coupling_interval_s");
}

namespace {

double rayleigh_min(const Config& c, const dem::ParticleState* s) {
  const dem::EngineParams p = engine_params(c, 1.0);
  double t = std::numeric_limits<double>::infinity();
  if (s != nullptr && s->size() > 0) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      const double rho = s->mass[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(s->radius[i], 3));
      t = std::min(t, dem::rayleigh_time(s->radius[i], rho, p.species[s->species[i]].material));
    }
    return t;
  }
  for (const SpeciesConfig* sp : {&c.light, &c.heavy}) {
    if (sp->layer_height_m <= 0) continue;
    t = std::min(t,
                 dem::rayleigh_time(0.5 * sp->diameter_m * (1 - sp->size_spread),
                                    sp->density_kg_per_m3,
                                    p.species[0].material));
  }
  return t;
}

}  // namespace

double stable_dt_limit(const Config& c, const dem::ParticleState& s) {
  return 0.3 * rayleigh_min(c, &s);
}

double largest_diameter(const Config& c, const dem::ParticleState* s) {
  double d = 0.0;
  if (s != nullptr && s->size() > 0) {
    for (double r : s->radius) d = std::max(d, 2.0 * r);
    return d;
  }
  for (const SpeciesConfig* sp : {&c.light, &c.heavy})
    if (sp->layer_height_m > 0) d = std::max(d, sp->diameter_m * (1 + sp->size_spread));
  return d;
}

double choose_dt(const Config& c,
                 const dem::ParticleState* s,
                 bool force,
                 const std::string& force_name) {
  const double tr = rayleigh_min(c, s);
  if (c.run.dt_s == 0.0) return c.run.dt_safety * tr;
  if (c.run.dt_s > 0.3 * tr && !force) {
    char buf[256];
    std::snprintf(buf,
                  sizeof buf,
                  "dt_s = %g s is above the stability limit 0.3 x Rayleigh time = %g s of the "
                  "smallest particle (pass %s to run anyway, or dt_s = 0 for automatic)",
                  c.run.dt_s,
                  0.3 * tr,
                  force_name.c_str());
    throw InputError(buf);
  }
  return c.run.dt_s;
}

// The bed to pour must fit in memory: estimated in double from the layers (a container of
// 1e300 m would otherwise overflow the count, a 10 km layer pour for days before failing).
// 1 KiB per particle covers the engine's state, lists and buffers (measured: ~650 B).
void require_bed_fits(const Config& c) {
  const dem::ContainerGeometry g = dem::at_rest(c.container);
  const double n = dem::layer_count_estimate(layer_spec(c, c.light, 0), g) +
                   dem::layer_count_estimate(layer_spec(c, c.heavy, 1), g);
  require_memory_budget(1024.0 * n,
                        default_memory_limit_bytes(),
                        "the poured bed of " + number_text(n) + " particles",
                        "use a smaller container or thinner layers");
}

}  // namespace fingering::simulate
