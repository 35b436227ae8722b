#pragma once
// One coupling step between particles and gas (docs/gas.md, "Coupling"):
//   1. void_fraction(): the particles' solid volume on the gas grid, eps = 1 - phi (Deposition).
//   2. exchange(): from the gas state, per particle the gas velocity, void fraction and pressure
//      gradient at the particle (the same kernel weights, as averages), the Koch-Hill coefficient
//      K_p and the fluid force of Eq. (6) in CFDEM's model A,
//        f_p = -V_p grad p + K_p (u_f - v_p)
//      (the viscous part V_p div tau of Eq. (6) is left out, as CFDEM's model A does by default:
//      for air it is ~1e-4 of the pressure-gradient force); and per cell the exchange fields of
//      Eq. (5) that the gas treats semi-implicitly:
//        K_sl = sum_p w_c(x_p) K_p / V_c,   f_explicit = sum_p w_c(x_p) K_p v_p / V_c,
//      so the gas feels -K_sl u_f + f_explicit (and -eps grad p, which is Eq. (4)'s -grad p minus
//      the cell sum of the particles' -V_p grad p). Between coupling steps the DEM applies
//      K_p (u_f - v_p) with its current v_p and the frozen K_p, u_f (CFDEM's implicit DEM drag).
// Positions and velocities are in the grid's frame: for a vibrating container subtract its
// displacement and velocity first.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "fingering/coupling/deposition.hpp"
#include "fingering/coupling/drag.hpp"
#include "fingering/gas/solver.hpp"

namespace fingering::coupling {

/// Views of the particles (all spans the same length), grid frame, SI.
struct ParticleView {
  std::span<const Eigen::Vector3d> position_m;
  std::span<const Eigen::Vector3d> velocity_m_per_s;
  std::span<const double> radius_m;
};

/// The kernel weights of every particle (cells and weights of particle i at
/// [offset[i], offset[i + 1])), computed once per coupling step and shared by void_fraction()
/// and exchange(), whose particles stand at the same positions.
struct ParticleWeights {
  std::vector<std::size_t> offset;
  std::vector<CellWeight> weights;
};

struct VoidFraction {
  gas::CellField solid_volume_m3;  ///< sum_p w_c V_p per cell (conserves sum V_p to round-off)
  gas::CellField void_fraction;    ///< max(1 - solid / V_c, min_void_fraction)
};

struct ParticleForces {
  std::vector<double> drag_coefficient_kg_per_s;      ///< K_p
  std::vector<Eigen::Vector3d> gas_velocity_m_per_s;  ///< u_f at the particle (interstitial)
  std::vector<double> void_fraction;                  ///< eps at the particle
  std::vector<Eigen::Vector3d> pressure_force_n;      ///< -V_p grad p at the particle
  std::vector<Eigen::Vector3d> force_n;               ///< pressure force + K_p (u_f - v_p)
  gas::CellField drag_coefficient_kg_per_m3_s;        ///< K_sl per cell
  gas::CellVectorField explicit_force_n_per_m3;       ///< sum w K_p v_p / V_c per cell
};

struct CouplerOptions {
  DepositionOptions deposition;
  DragModel model = DragModel::kA;
  /// Lower bound of the gas void fraction: the kernel spreads particles, but a dense cluster or
  /// a cell cut by the bed surface can still pile up; the drag law and the gas need eps > 0.
  double min_void_fraction = 0.3;
  double fluid_density_kg_per_m3 = 1.2;
  double fluid_viscosity_pa_s = 1.8e-5;
};

class Coupler {
 public:
  /// Throws InputError for bad deposition options; min_void_fraction outside (0, 1) or a gas
  /// density or viscosity <= 0 is the caller's bug (an assertion).
  Coupler(const gas::Grid& grid, const CouplerOptions& options);

  const Deposition& deposition() const { return deposition_; }

  /// Step 1. Spans of different lengths are the caller's bug (an assertion); InputError when a
  /// radius is not positive or a position not finite.
  VoidFraction void_fraction(const ParticleView& particles) const;
  /// The weights of every particle (checks the particles as void_fraction does).
  ParticleWeights weights(const ParticleView& particles) const;
  /// As weights(particles), into `out`, reusing its memory (27 weights per particle with the
  /// default kernel: 84 MB for 194k particles, whose first touch alone cost ~0.1 s per step).
  void weights(const ParticleView& particles, ParticleWeights& out) const;
  /// Step 1 with weights from weights(particles).
  VoidFraction void_fraction(const ParticleView& particles, const ParticleWeights& w) const;

  /// Step 2, with the gas's cell-centred interstitial velocity, pressure gradient and void
  /// fraction (gas::Solver::cell_velocity(), pressure_gradient(), void_fraction()).
  ParticleForces exchange(const ParticleView& particles,
                          const gas::CellVectorField& gas_velocity_m_per_s,
                          const gas::CellVectorField& pressure_gradient_pa_per_m,
                          const gas::CellField& void_fraction) const;
  /// Step 2 with weights from weights(particles) (the same positions).
  ParticleForces exchange(const ParticleView& particles,
                          const gas::CellVectorField& gas_velocity_m_per_s,
                          const gas::CellVectorField& pressure_gradient_pa_per_m,
                          const gas::CellField& void_fraction,
                          const ParticleWeights& w) const;

 private:
  void check(const ParticleView& particles) const;
  CouplerOptions options_;
  Deposition deposition_;
};

}  // namespace fingering::coupling
