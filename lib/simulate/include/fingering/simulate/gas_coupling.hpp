#pragma once
// The gas half of `fingering simulate` (docs/gas.md, "Coupling in the run"): owns the gas solver
// (lib/gas) and the coupler (lib/coupling) and, once per coupling interval, runs
//   1. void fraction from the particles (positions and velocities relative to the container:
//      the grid is fixed to it),
//   2. one gas step over the interval with the previous exchange's K_sl and f_explicit and the
//      body acceleration g - a_c(t) of the container's frame,
//   3. the exchange with the new gas: per particle Eq. (6), f_p = -V_p grad p + K_p (u_f - v_p),
//      and the new K_sl, f_explicit for the next gas step,
//   4. the force handed to the engine as an external force linear in v_p (Engine::
//      set_external_force), so the drag uses the current velocity on every DEM step until the
//      next exchange, with K_p, u_f and grad p frozen.
// It knows no contacts; the engine knows no gas. It is one of the driver's hooks (driver.hpp):
// before a step at a coupling step it exchanges; and it saves its state into the run's
// checkpoint (Restartable).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "fingering/coupling/exchange.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/gas/options.hpp"
#include "fingering/gas/solver.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/driver.hpp"

namespace fingering::simulate {

/// gas::validate for a config run with DEM step dt and largest particle diameter d_max
/// (InputError, one line naming the key and why).
void validate_gas(const Config& c, double dt, double largest_particle_diameter_m);

/// Wall-clock seconds spent in each part of the coupling (for the speed report).
struct GasTiming {
  double void_fraction_s = 0.0;
  double gas_step_s = 0.0;
  double exchange_s = 0.0;  ///< includes handing the forces to the engine
  std::int64_t exchanges = 0;
  double total_s() const { return void_fraction_s + gas_step_s + exchange_s; }
};

class GasCoupling : public Hook, public Restartable {
 public:
  GasCoupling(const Config& c, double dt);

  /// Hook: the first exchange before the first step, and the forces at t0 again with the gas in.
  void start(dem::Engine& e) override;
  /// Hook: exchange() when due().
  void before_step(dem::Engine& e) override;

  /// Steps between exchanges (coupling_interval_s / dt).
  std::int64_t interval_steps() const { return every_; }
  /// True when the engine stands at a coupling step not yet exchanged.
  bool due(const dem::Engine& e) const {
    return e.step_count() % every_ == 0 && e.step_count() != last_step_;
  }
  /// True when the last exchange was at the engine's current step.
  bool exchanged_now(const dem::Engine& e) const { return e.step_count() == last_step_; }
  /// Changes the inlet velocity from the next exchange on (a fluidisation sweep).
  void set_inlet_velocity(double u_m_per_s) { options_.inlet_velocity_m_per_s = u_m_per_s; }
  /// Steps 1-4 above at the engine's current time.
  void exchange(dem::Engine& e);

  /// The gas on its grid now, the grid placed where the container is at the engine's time;
  /// empty before the first exchange.
  particles::GasFields fields(const dem::Engine& e) const;
  const gas::Solver* solver() const { return solver_.get(); }
  const gas::Grid& grid() const { return grid_; }
  const GasTiming& timing() const { return timing_; }

  /// Restartable: everything later steps depend on, in this order: the last exchange's step;
  /// void fraction and pressure per cell (empty: no exchange yet); the face velocities of each
  /// axis; K_sl per cell; the explicit force (3 per cell, row-major); the engine's external
  /// force (3 per particle) and damping (1 per particle).
  void save(dem::ByteWriter& w, const dem::Engine& e) const override;
  /// Puts the state back (and the engine's external force).
  void restore(dem::ByteReader& r, dem::Engine& e) override;

 private:
  void gather(const dem::Engine& e);
  Eigen::Vector3d body_acceleration(double t) const;

  gas::GasOptions options_;
  gas::SolverOptions solver_options_;
  dem::ContainerGeometry geometry_;
  double gravity_ = 9.81;
  double dt_ = 0.0;
  std::int64_t every_ = 1;
  gas::Grid grid_;
  coupling::Coupler coupler_;
  std::unique_ptr<gas::Solver> solver_;  ///< made at the first exchange, from the bed's eps
  gas::CellField drag_coefficient_;
  gas::CellVectorField explicit_force_;
  std::int64_t last_step_ = -1;
  std::vector<Eigen::Vector3d> position_, velocity_;  ///< scratch, container frame
  coupling::ParticleWeights weights_;                 ///< scratch, reused between exchanges
  GasTiming timing_;
};

}  // namespace fingering::simulate
