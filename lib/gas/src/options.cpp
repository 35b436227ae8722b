#include "fingering/gas/options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/gas/grid.hpp"

namespace fingering::gas {

namespace {

void require_positive(double value, const char* key, const char* unit) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream msg;
    msg << key << " = " << value << ": expected a finite value > 0 " << unit;
    throw InputError(msg.str());
  }
}

// Values that pass as positive numbers but blow up the coupled run or the fluidisation curve
// (issue 23 #3, #12: a gas density of 1e300, a viscosity of 1e300 ended in assertions, exit 1):
// bounded generously, with the reason in the message.
void require_at_most(double value, double hi, const char* key, const char* unit, const char* why) {
  if (value <= hi) return;
  std::ostringstream msg;
  msg << key << " = " << value << ": expected at most " << hi << " " << unit << " (" << why << ")";
  throw InputError(msg.str());
}

}  // namespace

void validate(const GasOptions& options,
              const Eigen::Vector3d& container_extent_m,
              double largest_particle_diameter_m,
              double dem_dt_s) {
  require_positive(options.density_kg_per_m3, "gas.density_kg_per_m3", "kg/m^3");
  require_positive(options.viscosity_pa_s, "gas.viscosity_pa_s", "Pa s");
  require_positive(options.outlet_pressure_pa, "gas.outlet_pressure_pa", "Pa (absolute)");
  require_at_most(options.density_kg_per_m3,
                  kMaxGasDensity_kg_per_m3,
                  "gas.density_kg_per_m3",
                  "kg/m^3",
                  "air is 1.2, water 1000");
  require_at_most(options.viscosity_pa_s,
                  kMaxGasViscosity_pa_s,
                  "gas.viscosity_pa_s",
                  "Pa s",
                  "air is 1.8e-5, water 1e-3");
  require_at_most(options.outlet_pressure_pa,
                  kMaxOutletPressure_pa,
                  "gas.outlet_pressure_pa",
                  "Pa",
                  "the atmosphere is 1e5");
  const double u = options.inlet_velocity_m_per_s;
  if (!std::isfinite(u) || u < 0.0 || u > kMaxInletVelocity_m_per_s) {
    std::ostringstream msg;
    msg << "gas.inlet_velocity_m_per_s = " << u
        << ": expected an upward superficial velocity in [0, " << kMaxInletVelocity_m_per_s
        << "] m/s (the gas is incompressible, Mach << 1)";
    throw InputError(msg.str());
  }
  // The grid's size in double, before make_grid casts its counts to int: a 1 m container in
  // 1 nm cells overflowed the cast and asked the solver for 1e27 cells (std::bad_alloc after the
  // run folder was made). ~2 KiB a cell covers the solver's fields, faces, the coupling's
  // arrays and the pressure matrix's factor (a generous bound; the paper's grid has 3,200).
  if (std::isfinite(options.cell_size_m) && options.cell_size_m > 0.0) {
    const double cells = std::max(1.0, std::round(container_extent_m[0] / options.cell_size_m)) *
                         std::max(1.0, std::round(container_extent_m[1] / options.cell_size_m)) *
                         std::max(1.0, std::round(container_extent_m[2] / options.cell_size_m));
    std::ostringstream what;
    what << "gas.cell_size_m = " << options.cell_size_m << " m: the gas grid of " << cells
         << " cells";
    require_memory_budget(
        2048.0 * cells, default_memory_limit_bytes(), what.str(), "use larger gas cells");
  }
  // Throws for a cell size that is not positive or does not divide the container.
  (void)make_grid(container_extent_m, options.cell_size_m, false);
  if (std::isfinite(largest_particle_diameter_m) &&
      options.cell_size_m < largest_particle_diameter_m) {
    std::ostringstream msg;
    msg << "gas.cell_size_m = " << options.cell_size_m
        << " m is smaller than the largest particle (" << largest_particle_diameter_m
        << " m); expected cells larger than particles: the unresolved CFD-DEM model averages the "
           "gas over "
           "cells holding several particles (the drag law needs a local void fraction)";
    throw InputError(msg.str());
  }
  require_positive(options.coupling_interval_s, "gas.coupling_interval_s", "s");
  require_positive(dem_dt_s, "dt_s", "s");
  const double ratio = options.coupling_interval_s / dem_dt_s;
  const double steps = std::round(ratio);
  if (steps < 1.0 || std::abs(ratio - steps) > 1e-9 * steps) {
    std::ostringstream msg;
    msg << "gas.coupling_interval_s = " << options.coupling_interval_s
        << " s is not a whole multiple of dt_s = " << dem_dt_s << " s (" << ratio
        << " steps); expected an interval of a whole number >= 1 of DEM steps";
    throw InputError(msg.str());
  }
}

}  // namespace fingering::gas
