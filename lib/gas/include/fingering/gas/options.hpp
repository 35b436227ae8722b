#pragma once
// The gas of the CFD-DEM generator as a user configures it: plain values with the paper's
// defaults (Section 2B), their settings keys gas.* (core/settings.hpp; declared here once, the
// run's config holds this struct as its [gas] section) and the checks that turn bad values into
// one-line InputErrors naming the key (docs/gas.md lists the keys).
#include <Eigen/Core>

#include "fingering/core/settings.hpp"
#include "fingering/gas/solver.hpp"

namespace fingering::gas {

struct GasOptions {
  bool enabled = true;                   ///< gas.enabled
  double inlet_velocity_m_per_s = 1.13;  ///< gas.inlet_velocity_m_per_s: superficial, relative
                                         ///< to the (vibrating) container
  double cell_size_m = 5e-3;             ///< gas.cell_size_m: cubic cells
  double density_kg_per_m3 = 1.2;        ///< gas.density_kg_per_m3 (air)
  double viscosity_pa_s = 1.8e-5;        ///< gas.viscosity_pa_s (air)
  double outlet_pressure_pa = 1.2e5;     ///< gas.outlet_pressure_pa: fixed at the top
  double coupling_interval_s = 5e-4;     ///< gas.coupling_interval_s: one CFD step per interval
};

/// Largest accepted inlet velocity, m/s. The gas is incompressible (Eq. 3 with constant rho_f),
/// which needs a Mach number well below 0.3; 50 m/s is Ma 0.15 in air and ~50 times U_mf of the
/// paper's particles, so anything above is a typo (mm/s given as m/s) rather than a bed.
inline constexpr double kMaxInletVelocity_m_per_s = 50.0;

/// Largest accepted density (kg/m^3), viscosity (Pa s) and outlet pressure (Pa): ten times
/// water's density, a thousand times its viscosity, 10^4 atmospheres. Anything above is a typo
/// (or a unit slip) that would blow the coupled run up rather than describe a bed.
inline constexpr double kMaxGasDensity_kg_per_m3 = 1e4;
inline constexpr double kMaxGasViscosity_pa_s = 1.0;
inline constexpr double kMaxOutletPressure_pa = 1e9;

/// The keys gas.*. They take any number: validate() checks them with reasons (docs/gas.md).
template <class F>
void for_each_field(GasOptions& o, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  f(FieldInfo{"gas.enabled", "bool", "couple the locally averaged gas (CFD-DEM, docs/gas.md)"},
    FieldRef{&o.enabled});
  f(FieldInfo{"gas.inlet_velocity_m_per_s",
              "m/s",
              "superficial gas velocity U at the distributor, relative to the container"},
    FieldRef{&o.inlet_velocity_m_per_s});
  f(FieldInfo{"gas.cell_size_m",
              "m",
              "cubic CFD cell; must divide the container and exceed the largest particle"},
    FieldRef{&o.cell_size_m});
  f(FieldInfo{"gas.density_kg_per_m3", "kg/m^3", "gas density rho_f"},
    FieldRef{&o.density_kg_per_m3});
  f(FieldInfo{"gas.viscosity_pa_s", "Pa s", "gas dynamic viscosity mu_f"},
    FieldRef{&o.viscosity_pa_s});
  f(FieldInfo{"gas.outlet_pressure_pa", "Pa", "fixed (absolute) pressure at the top"},
    FieldRef{&o.outlet_pressure_pa});
  f(FieldInfo{"gas.coupling_interval_s",
              "s",
              "CFD step = time between exchanges; a whole multiple of dt_s"},
    FieldRef{&o.coupling_interval_s});
}

/// The solver's options for this gas (its density, viscosity and outlet pressure; no-slip walls).
inline SolverOptions solver_options(const GasOptions& o) {
  SolverOptions s;
  s.density_kg_per_m3 = o.density_kg_per_m3;
  s.viscosity_pa_s = o.viscosity_pa_s;
  s.outlet_pressure_pa = o.outlet_pressure_pa;
  return s;
}

/// Checks `options` for a container of `container_extent_m` (width, depth, height), whose
/// largest particle has diameter `largest_particle_diameter_m`, run with DEM step `dem_dt_s`.
/// Throws InputError with one line naming the key, the value and what was expected when:
/// a value is not finite or not positive (density, viscosity, outlet pressure, interval) or
/// above its bound (kMaxGas...), the
/// inlet velocity is negative or above kMaxInletVelocity_m_per_s, the cell size does not divide
/// every container extent, a cell is smaller than the largest particle (the unresolved model
/// averages over cells holding several particles: the drag law needs a local void fraction, and
/// a particle larger than its cell would leave that cell with a void fraction below zero), or the
/// coupling interval is not a whole multiple (>= 1) of the DEM step.
void validate(const GasOptions& options,
              const Eigen::Vector3d& container_extent_m,
              double largest_particle_diameter_m,
              double dem_dt_s);

}  // namespace fingering::gas
