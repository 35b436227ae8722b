#pragma once
// Locally averaged incompressible gas, the paper's Eqs. (3)-(4) with the momentum exchange of
// Eq. (5) (docs/gas.md gives every formula and choice):
//
//   d(eps)/dt + div(eps u) = 0                                           (Eq. 3, rho constant)
//   d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div(eps mu grad u) + eps rho g
//                                        - K_sl u + f_explicit            (Eq. 4)
//
// u is the interstitial gas velocity (eps u the superficial one), p the pressure. The -eps grad p
// is Eq. (4)'s -grad p together with the particles' pressure-gradient force -V_p grad p of
// Eq. (6) summed per cell (CFDEM "model A"); the exchange of drag is -K_sl (u - u_s) split into
// an implicit coefficient K_sl (kg m^-3 s^-1) and an explicit force density f_explicit (N/m^3,
// K_sl u_s for drag on particles of velocity u_s, plus anything else), both given per cell.
//
// Discretisation: finite volumes on a staggered (MAC) grid (grid.hpp); first-order upwind
// convection and viscous diffusion explicit in time; K_sl implicit at each face (point-implicit,
// so K_sl dt / rho >> 1 is stable); incremental pressure projection whose Poisson equation is the
// discrete Eq. (3) with the new void fraction, solved by a sparse Cholesky (LDL^T) factorisation,
// so gas mass is conserved to round-off.
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>

#include "fingering/gas/grid.hpp"

namespace fingering::gas {

using CellField = Eigen::ArrayXd;                                 ///< one value per cell
using CellVectorField = Eigen::Array<double, Eigen::Dynamic, 3>;  ///< one row per cell

enum class WallType {
  kNoSlip,  ///< u = 0 at the wall (the physical default)
  kSlip,    ///< zero normal velocity, no shear (plug-flow checks, or cells too coarse to resolve
            ///< the wall boundary layer anyway)
};

struct SolverOptions {
  double density_kg_per_m3 = 1.2;
  double viscosity_pa_s = 1.8e-5;
  double outlet_pressure_pa = 1.2e5;   ///< fixed at the top face
  WallType walls = WallType::kNoSlip;  ///< side (x, unless periodic) and front/back (y) walls
};

/// What one step needs; every cell field has grid.cells() rows.
struct StepInput {
  double dt_s = 0.0;
  const CellField* void_fraction = nullptr;         ///< eps at the END of the step (0 < eps <= 1)
  const CellField* drag_coefficient = nullptr;      ///< K_sl >= 0, kg/(m^3 s); nullptr: none
  const CellVectorField* explicit_force = nullptr;  ///< N/m^3; nullptr: none
  /// Superficial inlet velocity (volume flux per area, upward) relative to the grid, m/s.
  double inlet_velocity_m_per_s = 0.0;
  /// Body acceleration in the grid's frame: g minus the container's acceleration, m/s^2.
  Eigen::Vector3d body_acceleration_m_per_s2{0.0, 0.0, -9.81};
};

struct StepReport {
  double inflow_kg_per_s = 0.0;   ///< mass flux in through the inlet
  double outflow_kg_per_s = 0.0;  ///< mass flux out through the outlet (negative: backflow)
  double mass_change_kg = 0.0;    ///< change of sum(eps rho V) over the step
  /// max over cells of |discrete Eq. (3) residual| * dt / (rho V): the solver's round-off
  double continuity_residual = 0.0;
  double courant = 0.0;           ///< max |u| dt / h over faces (explicit limit: <~ 1)
  double diffusion_number = 0.0;  ///< sum_a nu dt / h_a^2 (explicit limit: 0.5)
  double max_pressure_correction_pa = 0.0;
};

class Solver {
 public:
  /// Gas at rest at uniform outlet pressure in the void fraction `void_fraction` (grid.cells()
  /// values in (0, 1]). Non-positive density or viscosity or a wrong size is the caller's bug
  /// (FINGERING_ASSERT: std::logic_error); gas::validate checks a config's values first.
  Solver(const Grid& grid, const SolverOptions& options, const CellField& void_fraction);

  /// Advances by input.dt_s. A non-positive dt, fields of the wrong size or a void fraction
  /// outside (0, 1] are the caller's bug (an assertion).
  StepReport step(const StepInput& input);

  const Grid& grid() const { return grid_; }
  const SolverOptions& options() const { return options_; }
  const CellField& void_fraction() const { return eps_; }
  const CellField& pressure_pa() const { return p_; }
  /// Interstitial velocity normal to `axis` on its faces (grid.faces(axis) values), m/s.
  const Eigen::ArrayXd& face_velocity(int axis) const { return u_[std::size_t(axis)]; }
  /// Interstitial velocity at cell centres: mean of the two faces per axis.
  CellVectorField cell_velocity() const;
  /// Pressure gradient at cell centres, Pa/m: mean of the two face differences per axis (the
  /// outlet face uses p_out half a cell away, the inlet face the half cell's balance of the last
  /// step; a wall face, or the inlet right after restore(), takes the other side's).
  CellVectorField pressure_gradient() const;
  /// Pressure on the inlet face (z = grid.lo[2]), mean over its faces, Pa: p_0 - h/2 dp/dz of
  /// the inlet's half cell (below). Outlet pressure before the first step.
  double inlet_pressure_pa() const;
  /// sum_cells eps rho V, kg.
  double gas_mass_kg() const;
  /// Largest dt the explicit convection and diffusion allow for the current velocity, with
  /// `safety` (<= 1) applied: safety / (sum_a |u|_max,a / h_a + 2 nu sum_a 1/h_a^2).
  double stable_dt_s(double safety = 0.5) const;
  /// Puts back a state taken from void_fraction(), pressure_pa() and face_velocity(0..2) (a
  /// checkpoint): everything later steps depend on, so a restored solver continues bit for bit
  /// (the factorisation is redone each step, its ordering is deterministic). Arrays of the wrong
  /// size are the caller's bug (an assertion; a checkpoint's are checked when it is read).
  void restore(const CellField& void_fraction,
               const CellField& pressure_pa,
               const std::array<Eigen::ArrayXd, 3>& face_velocity);
  /// Sets the pressure to outlet + rho g_z (z - top) (for a faster start from rest).
  void set_hydrostatic_pressure(const Eigen::Vector3d& body_acceleration_m_per_s2);

 private:
  /// phi of the pressure-correction system M phi = rhs (factorised each step, the ordering of
  /// the fixed pattern kept from the first), with two steps of iterative refinement.
  /// inlet_dpdz_ from the step's input (after its pressure).
  void inlet_balance(const CellField& eps1,
                     const CellField& K,
                     const CellVectorField& S,
                     const StepInput& in);
  Eigen::VectorXd solve_pressure(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& rhs);

  Grid grid_;
  SolverOptions options_;
  CellField eps_;
  CellField p_;
  std::array<Eigen::ArrayXd, 3> u_;
  /// dp/dz of the half cell between the inlet and the lowest cell centres, one per column (i +
  /// n_x j), from the last step's steady balance. The staggered grid has no momentum equation
  /// there (the inlet velocity is given, not solved), so without it the drag on the lower half
  /// of the lowest cells would have no reaction in the pressure (docs/gas.md, "The inlet's half
  /// cell"): eps_0 dp/dz = eps_0 rho b_z + S_z - K u_in, u_in = U/eps_0. Empty after restore()
  /// until the next step (the coupling always steps before it asks for a gradient).
  Eigen::ArrayXd inlet_dpdz_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool analysed_ = false;  ///< ldlt_ holds the ordering of the (fixed) pressure-matrix pattern
};

}  // namespace fingering::gas
