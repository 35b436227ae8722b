#include "fingering/simulate/setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <tuple>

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
  if (c.insertion.friction >= 0.0) still.friction = still.wall_friction = c.insertion.friction;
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

// The Rayleigh time bounds dt for contacts at rest; the container's own motion must be resolved
// too: vibration.frequency_hz = 1e9 passed the dt check and moved the walls metres per step
// (issue 23 #12). At least 20 steps per period, and a wall step of at most 1 % of the smallest
// radius (the paper's bed: 10^4 steps per period and 0.12 %).
void check_wall_motion(const Config& c,
                       const dem::ParticleState* s,
                       double dt,
                       bool force,
                       const std::string& force_name) {
  const double a = c.container.amplitude, f = c.container.frequency;
  if (force || a == 0.0 || f == 0.0) return;
  double r_min = std::numeric_limits<double>::infinity();
  if (s != nullptr && s->size() > 0) {
    for (double r : s->radius) r_min = std::min(r_min, r);
  } else {
    for (const SpeciesConfig* sp : {&c.light, &c.heavy})
      if (sp->layer_height_m > 0)
        r_min = std::min(r_min, 0.5 * sp->diameter_m * (1 - sp->size_spread));
  }
  const double per_step = a * 2.0 * std::numbers::pi * f * dt;
  char buf[320];
  if (f * dt > 0.05) {
    std::snprintf(buf,
                  sizeof buf,
                  "vibration.frequency_hz = %g Hz leaves %.3g steps of dt = %g s per period: "
                  "expected at least 20 (a lower frequency or dt_s; %s to run anyway)",
                  f,
                  1.0 / (f * dt),
                  dt,
                  force_name.c_str());
    throw InputError(buf);
  }
  if (per_step > 0.01 * r_min) {
    std::snprintf(buf,
                  sizeof buf,
                  "vibration.amplitude_m = %g m at %g Hz moves the walls up to %.3g m per step of "
                  "%g s: expected at most 1 %% of the smallest radius, %.3g m (%s to run anyway)",
                  a,
                  f,
                  per_step,
                  dt,
                  0.01 * r_min,
                  force_name.c_str());
    throw InputError(buf);
  }
}

double choose_dt(const Config& c,
                 const dem::ParticleState* s,
                 bool force,
                 const std::string& force_name) {
  const double tr = rayleigh_min(c, s);
  const double dt = c.run.dt_s == 0.0 ? c.run.dt_safety * tr : c.run.dt_s;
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
  check_wall_motion(c, s, dt, force, force_name);
  return dt;
}

// The bed to pour must fit in memory: estimated in double from the layers (a container of
// 1e300 m would otherwise overflow the count, a 10 km layer pour for days before failing).
// 1 KiB per particle covers the engine's state, lists and buffers (measured: ~650 B).
void require_bed_fits(const Config& c) {
  const dem::ContainerGeometry g = dem::at_rest(c.container);
  const double n_light = dem::layer_count_estimate(layer_spec(c, c.light, 0), g);
  const double n_heavy = dem::layer_count_estimate(layer_spec(c, c.heavy, 1), g);
  // A layer asked for (height > 0) must hold a particle: insertion.packing_fraction = 1e-300
  // made a run of 0 particles with exit 0 (issue 23 #12).
  for (const auto& [name, layer, count] :
       {std::tuple{"light", &c.light, n_light}, std::tuple{"heavy", &c.heavy, n_heavy}}) {
    if (layer->layer_height_m > 0 && !(count >= 1.0))
      throw InputError(std::string(name) +
                       ".layer_height_m = " + number_text(layer->layer_height_m) + " m holds " +
                       number_text(count) + " particles at insertion.packing_fraction = " +
                       number_text(c.insertion.packing_fraction) +
                       ": expected at least one (or a height of 0 for no layer)");
  }
  const double n = n_light + n_heavy;
  require_memory_budget(1024.0 * n,
                        default_memory_limit_bytes(),
                        "the poured bed of " + number_text(n) + " particles",
                        "use a smaller container or thinner layers");
}

// The engine's cell list (dem::NeighborList::bin, mirrored here so that it is checked before
// anything is made): cells of 2 R_max + skin over the particles' extent, clamped to the container
// with margins of two cells (z up to 4 heights, the vibration's amplitude beside); a periodic x
// needs at least 3 cells. Two particles of an --initial file 10 km apart asked it for 1e16 cells
// (std::bad_alloc, exit 1) after the run folder was made (issue 23 #3).
void require_lists_fit(const Config& c, const dem::ParticleState* s, const std::string& where) {
  const dem::ContainerGeometry& g = c.container;
  const double cell = largest_diameter(c, s) + c.engine.skin_m;
  const std::string at = where.empty() ? std::string() : where + ": ";
  const double margin = 2.0 * cell;
  const double clo[3] = {g.x0 - margin, g.y0 - margin, g.z0 - std::fabs(g.amplitude) - margin};
  const double chi[3] = {g.x0 + g.width + margin,
                         g.y0 + g.depth + margin,
                         g.z0 + 4.0 * g.height + std::fabs(g.amplitude) + margin};
  double lo[3] = {clo[0], clo[1], clo[2]}, hi[3] = {chi[0], chi[1], chi[2]};
  const bool have_particles = s != nullptr && s->size() > 0;
  if (have_particles) {
    const std::vector<double>* axes[3] = {&s->x, &s->y, &s->z};
    for (int a = 0; a < 3; ++a) {
      const auto [mn, mx] = std::minmax_element(axes[a]->begin(), axes[a]->end());
      lo[a] = std::max(*mn, clo[a]);
      hi[a] = std::max(std::min(*mx, chi[a]), lo[a]);
    }
  }
  double n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1.0, std::floor((hi[a] - lo[a]) / cell) + 1.0);
  if (g.periodic_x) {
    n[0] = std::floor(g.width / cell);
    if (!(n[0] >= 3.0))
      throw InputError(at + "container.width_m = " + number_text(g.width) +
                       " m: a periodic container must be at least 3 neighbour cells wide, 3 x "
                       "(largest diameter " +
                       number_text(cell - c.engine.skin_m) + " m + skin_m " +
                       number_text(c.engine.skin_m) + " m) = " + number_text(3.0 * cell) + " m");
  }
  const double cells = n[0] * n[1] * n[2];
  const double particles = have_particles ? static_cast<double>(s->size()) : 0.0;
  // 8 bytes a cell (its start and the sort's cursor); 1 KiB a particle as require_bed_fits.
  require_memory_budget(
      8.0 * cells + 1024.0 * particles,
      default_memory_limit_bytes(),
      at + "the neighbour cell list of " + number_text(n[0]) + " x " + number_text(n[1]) + " x " +
          number_text(n[2]) + " cells of " + number_text(cell) + " m",
      have_particles ? "the particles lie far apart or the box is huge: check the "
                       "positions, or set container.* to the bed's box"
                     : "use a smaller container");
}

}  // namespace fingering::simulate
