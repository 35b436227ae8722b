#include "fingering/gas/solver.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "staggered.hpp"

namespace fingering::gas {

namespace {

using detail::FaceArrays;
using detail::FaceCells;
using detail::FaceKind;
using detail::Faces;
using detail::Index3;
using detail::Predicted;
using detail::PredictorInput;

// The solver's inputs come from the coupling (fields on the same grid, void fractions clamped
// to (0, 1]) and from a checked config (gas::validate): a mismatch is a caller's bug, an
// assertion, not bad input.
void check_size(Eigen::Index rows, std::size_t expected, const char* what) {
  FINGERING_ASSERT(static_cast<std::size_t>(rows) == expected,
                   std::string(what) + ": one value per cell");
}

void check_void_fraction(const CellField& eps, std::size_t cells) {
  check_size(eps.size(), cells, "void fraction");
  FINGERING_ASSERT((eps > 0.0).all() && (eps <= 1.0).all(), "void fractions in (0, 1]");
}

// Mass fluxes (kg/s, along +axis) of the old state: they satisfied Eq. (3) with the old eps.
FaceArrays mass_fluxes(const Faces& faces, double rho, const CellField& eps, const FaceArrays& u) {
  const Grid& g = faces.g;
  FaceArrays mflux;
  for (int d = 0; d < 3; ++d) {
    mflux[std::size_t(d)].resize(static_cast<Eigen::Index>(g.faces(d)));
    const double A = g.face_area_m2(d);
    faces.for_each(d, [&](const Index3& f, std::size_t fi) {
      mflux[std::size_t(d)][Eigen::Index(fi)] =
          rho * A * faces.mean(eps, faces.cells(d, f)) * u[std::size_t(d)][Eigen::Index(fi)];
    });
  }
  return mflux;
}

// The pressure-correction system M phi = rhs.
struct PressureSystem {
  Eigen::SparseMatrix<double> matrix;
  Eigen::VectorXd rhs;
};

// 2. Pressure correction phi: the corrected velocities u = u_hat - coef grad phi satisfy the
// discrete Eq. (3), (eps1 - eps0) V / dt + sum_faces A eps_f u = 0, in every cell. The outlet
// holds phi = 0 half a cell beyond its cell; walls and the inlet have no correction.
PressureSystem pressure_system(const Faces& faces,
                               const Predicted& pred,
                               const CellField& eps0,
                               const CellField& eps1,
                               double dt) {
  const Grid& g = faces.g;
  const std::size_t N = g.cells();
  const double V = g.cell_volume_m3();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(7 * N);
  PressureSystem sys;
  sys.rhs = -((eps1 - eps0) * (V / dt)).matrix();
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const double A = g.face_area_m2(d);
    faces.for_each(d, [&](const Index3& f, std::size_t fi) {
      const Eigen::Index fe = Eigen::Index(fi);
      const FaceCells fc = faces.cells(d, f);
      const double flux = A * pred.epsf[du][fe] * pred.uhat[du][fe];
      if (fc.c0 >= 0) sys.rhs[fc.c0] -= flux;
      if (fc.c1 >= 0) sys.rhs[fc.c1] += flux;
      const FaceKind kind = detail::face_kind(g, d, f[du]);
      if (kind == FaceKind::kInterior) {
        const double C = A * pred.epsf[du][fe] * pred.coef[du][fe] / g.spacing_m[d];
        triplets.emplace_back(fc.c0, fc.c0, C);
        triplets.emplace_back(fc.c1, fc.c1, C);
        triplets.emplace_back(fc.c0, fc.c1, -C);
        triplets.emplace_back(fc.c1, fc.c0, -C);
      } else if (kind == FaceKind::kOutlet) {
        triplets.emplace_back(
            fc.c0, fc.c0, A * pred.epsf[du][fe] * pred.coef[du][fe] / (0.5 * g.spacing_m[d]));
      }
    });
  }
  sys.matrix.resize(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(N));
  sys.matrix.setFromTriplets(triplets.begin(), triplets.end());
  return sys;
}

// 3. Velocity correction u = u_hat - coef grad phi on every face (written into u); the report's
// inflow, outflow and Courant number come from the corrected velocities.
StepReport correct_velocities(const Faces& faces,
                              const Predicted& pred,
                              const Eigen::VectorXd& phi,
                              double rho,
                              double dt,
                              FaceArrays& u) {
  const Grid& g = faces.g;
  StepReport report;
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const double A = g.face_area_m2(d);
    faces.for_each(d, [&](const Index3& f, std::size_t fi) {
      const Eigen::Index fe = Eigen::Index(fi);
      const FaceCells fc = faces.cells(d, f);
      const FaceKind kind = detail::face_kind(g, d, f[du]);
      double uf = pred.uhat[du][fe];
      if (kind == FaceKind::kInterior)
        uf -= pred.coef[du][fe] * (phi[fc.c1] - phi[fc.c0]) / g.spacing_m[d];
      else if (kind == FaceKind::kOutlet)
        uf -= pred.coef[du][fe] * (0.0 - phi[fc.c0]) / (0.5 * g.spacing_m[d]);
      u[du][fe] = uf;
      if (kind == FaceKind::kInlet) report.inflow_kg_per_s += rho * A * pred.epsf[du][fe] * uf;
      if (kind == FaceKind::kOutlet) report.outflow_kg_per_s += rho * A * pred.epsf[du][fe] * uf;
      report.courant = std::max(report.courant, std::abs(uf) * dt / g.spacing_m[d]);
    });
  }
  return report;
}

// Residual of the discrete Eq. (3) with the corrected fluxes, and the diffusion number (both into
// the report).
void continuity_check(const Faces& faces,
                      const Predicted& pred,
                      const FaceArrays& u,
                      const CellField& eps0,
                      const CellField& eps1,
                      const SolverOptions& options,
                      double dt,
                      StepReport& report) {
  const Grid& g = faces.g;
  const double V = g.cell_volume_m3();
  const double rho = options.density_kg_per_m3;
  const double mu = options.viscosity_pa_s;
  CellField div = (eps1 - eps0) * (V / dt);
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const double A = g.face_area_m2(d);
    faces.for_each(d, [&](const Index3& f, std::size_t fi) {
      const FaceCells fc = faces.cells(d, f);
      const double flux = A * pred.epsf[du][Eigen::Index(fi)] * u[du][Eigen::Index(fi)];
      if (fc.c0 >= 0) div[fc.c0] += flux;
      if (fc.c1 >= 0) div[fc.c1] -= flux;
    });
    report.diffusion_number += mu / rho * dt / (g.spacing_m[d] * g.spacing_m[d]);
  }
  report.continuity_residual = div.abs().maxCoeff() * dt / V;
}

}  // namespace

Solver::Solver(const Grid& grid, const SolverOptions& options, const CellField& void_fraction)
    : grid_(grid), options_(options), eps_(void_fraction) {
  FINGERING_ASSERT(options.density_kg_per_m3 > 0.0 && std::isfinite(options.density_kg_per_m3),
                   "a finite gas density > 0");
  FINGERING_ASSERT(options.viscosity_pa_s > 0.0 && std::isfinite(options.viscosity_pa_s),
                   "a finite gas viscosity > 0");
  for (int a = 0; a < 3; ++a)
    FINGERING_ASSERT(grid.n[std::size_t(a)] >= 1 && grid.spacing_m[a] > 0.0,
                     "at least one cell of positive size along every axis");
  check_void_fraction(void_fraction, grid.cells());
  p_ = CellField::Constant(static_cast<Eigen::Index>(grid.cells()), options.outlet_pressure_pa);
  for (int a = 0; a < 3; ++a)
    u_[std::size_t(a)] = Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(grid.faces(a)));
}

Eigen::VectorXd Solver::solve_pressure(const Eigen::SparseMatrix<double>& M,
                                       const Eigen::VectorXd& rhs) {
  // The sparsity pattern never changes (setFromTriplets keeps entries that sum to zero), so the
  // fill-reducing ordering is computed once.
  if (!analysed_) {
    ldlt_.analyzePattern(M);
    analysed_ = true;
  }
  ldlt_.factorize(M);
  FINGERING_ASSERT(ldlt_.info() == Eigen::Success, "pressure matrix factorisation failed");
  Eigen::VectorXd phi = ldlt_.solve(rhs);
  // Strong drag makes the coefficients span many decades (eps^2 / (eps rho/dt + K)); two steps of
  // iterative refinement bring the continuity residual back to round-off.
  for (int refine = 0; refine < 2; ++refine) phi += ldlt_.solve(rhs - M * phi);
  FINGERING_ASSERT(ldlt_.info() == Eigen::Success && phi.allFinite(), "pressure solve failed");
  return phi;
}

// One step of the staggered-grid projection: predictor, pressure correction, velocity
// correction, then the checks of the report.
void Solver::inlet_balance(const CellField& eps1,
                           const CellField& K,
                           const CellVectorField& S,
                           const StepInput& in) {
  const Grid& g = grid_;
  const double rho = options_.density_kg_per_m3;
  inlet_dpdz_.resize(Eigen::Index(g.n[0]) * g.n[1]);
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const Eigen::Index c = Eigen::Index(g.cell(i, j, 0));
      const double u_in = in.inlet_velocity_m_per_s / eps1[c];  // the predictor's inlet value
      inlet_dpdz_[i + Eigen::Index(g.n[0]) * j] =
          rho * in.body_acceleration_m_per_s2.z() + (S(c, 2) - K[c] * u_in) / eps1[c];
    }
}

StepReport Solver::step(const StepInput& in) {
  const std::size_t N = grid_.cells();
  FINGERING_ASSERT(in.dt_s > 0.0 && std::isfinite(in.dt_s), "a finite dt > 0");
  FINGERING_ASSERT(in.void_fraction != nullptr, "the step needs a void fraction field");
  const CellField& eps1 = *in.void_fraction;
  check_void_fraction(eps1, N);
  const CellField zeros = CellField::Zero(static_cast<Eigen::Index>(N));
  const CellField& K = in.drag_coefficient != nullptr ? *in.drag_coefficient : zeros;
  check_size(K.size(), N, "drag coefficient K_sl");
  const CellVectorField zeros3 = CellVectorField::Zero(static_cast<Eigen::Index>(N), 3);
  const CellVectorField& S = in.explicit_force != nullptr ? *in.explicit_force : zeros3;
  check_size(S.rows(), N, "explicit force");
  FINGERING_ASSERT(
      std::isfinite(in.inlet_velocity_m_per_s) && in.body_acceleration_m_per_s2.allFinite(),
      "a finite inlet velocity and body acceleration");

  const double dt = in.dt_s;
  const double rho = options_.density_kg_per_m3;
  const Faces faces{grid_};
  const FaceArrays mflux = mass_fluxes(faces, rho, eps_, u_);
  const Predicted pred =
      detail::predict(PredictorInput{faces, u_, mflux, p_, eps1, K, S, in, options_});
  const PressureSystem sys = pressure_system(faces, pred, eps_, eps1, dt);
  const Eigen::VectorXd phi = solve_pressure(sys.matrix, sys.rhs);
  StepReport report = correct_velocities(faces, pred, phi, rho, dt, u_);
  p_ += phi.array();
  inlet_balance(eps1, K, S, in);
  report.max_pressure_correction_pa = phi.cwiseAbs().maxCoeff();
  continuity_check(faces, pred, u_, eps_, eps1, options_, dt, report);
  report.mass_change_kg = rho * grid_.cell_volume_m3() * (eps1 - eps_).sum();
  eps_ = eps1;
  return report;
}

CellVectorField Solver::cell_velocity() const {
  const Grid& g = grid_;
  CellVectorField out(static_cast<Eigen::Index>(g.cells()), 3);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const Eigen::Index c = Eigen::Index(g.cell(i, j, k));
        for (int d = 0; d < 3; ++d) {
          Index3 lo{i, j, k}, hi{i, j, k};
          hi[std::size_t(d)] += 1;
          if (g.periodic(d)) hi[std::size_t(d)] %= g.n[std::size_t(d)];
          const auto& ud = u_[std::size_t(d)];
          out(c, d) = 0.5 * (ud[Eigen::Index(g.face(d, lo[0], lo[1], lo[2]))] +
                             ud[Eigen::Index(g.face(d, hi[0], hi[1], hi[2]))]);
        }
      }
  return out;
}

CellVectorField Solver::pressure_gradient() const {
  const Grid& g = grid_;
  CellVectorField out = CellVectorField::Zero(static_cast<Eigen::Index>(g.cells()), 3);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const Index3 c{i, j, k};
        const Eigen::Index ci = Eigen::Index(g.cell(i, j, k));
        for (int d = 0; d < 3; ++d) {
          const std::size_t du = std::size_t(d);
          const int nd = g.n[du];
          const double h = g.spacing_m[d];
          double sum = 0.0;
          int count = 0;
          // Low face: between c - e_d and c, or the inlet's half cell.
          if (c[du] > 0 || g.periodic(d)) {
            Index3 lo = c;
            lo[du] = (c[du] - 1 + nd) % nd;
            sum += (p_[ci] - p_[Eigen::Index(g.cell(lo[0], lo[1], lo[2]))]) / h;
            ++count;
          } else if (d == 2 && inlet_dpdz_.size() > 0) {
            sum += inlet_dpdz_[i + Eigen::Index(g.n[0]) * j];
            ++count;
          }
          // High face: between c and c + e_d, or the outlet.
          if (c[du] < nd - 1 || g.periodic(d)) {
            Index3 hi = c;
            hi[du] = (c[du] + 1) % nd;
            sum += (p_[Eigen::Index(g.cell(hi[0], hi[1], hi[2]))] - p_[ci]) / h;
            ++count;
          } else if (d == 2) {
            sum += (options_.outlet_pressure_pa - p_[ci]) / (0.5 * h);
            ++count;
          }
          out(ci, d) = count > 0 ? sum / count : 0.0;
        }
      }
  return out;
}

double Solver::inlet_pressure_pa() const {
  const Grid& g = grid_;
  const double half = 0.5 * g.spacing_m[2];
  double sum = 0.0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const Eigen::Index col = i + Eigen::Index(g.n[0]) * j;
      const double dpdz = inlet_dpdz_.size() > 0 ? inlet_dpdz_[col] : 0.0;
      sum += p_[Eigen::Index(g.cell(i, j, 0))] - half * dpdz;
    }
  return sum / (g.n[0] * g.n[1]);
}

double Solver::gas_mass_kg() const {
  return options_.density_kg_per_m3 * grid_.cell_volume_m3() * eps_.sum();
}

double Solver::stable_dt_s(double safety) const {
  const double nu = options_.viscosity_pa_s / options_.density_kg_per_m3;
  double rate = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double h = grid_.spacing_m[d];
    rate += u_[std::size_t(d)].abs().maxCoeff() / h + 2.0 * nu / (h * h);
  }
  return safety / rate;
}

void Solver::set_hydrostatic_pressure(const Eigen::Vector3d& body_acceleration_m_per_s2) {
  const double top = grid_.lo[2] + grid_.extent_m()[2];
  for (int k = 0; k < grid_.n[2]; ++k)
    for (int j = 0; j < grid_.n[1]; ++j)
      for (int i = 0; i < grid_.n[0]; ++i)
        p_[Eigen::Index(grid_.cell(i, j, k))] =
            options_.outlet_pressure_pa + options_.density_kg_per_m3 *
                                              body_acceleration_m_per_s2[2] *
                                              (grid_.cell_centre(i, j, k)[2] - top);
  inlet_dpdz_ =
      Eigen::ArrayXd::Constant(Eigen::Index(grid_.n[0]) * grid_.n[1],
                               options_.density_kg_per_m3 * body_acceleration_m_per_s2[2]);
}

void Solver::restore(const CellField& void_fraction,
                     const CellField& pressure_pa,
                     const std::array<Eigen::ArrayXd, 3>& face_velocity) {
  bool ok = void_fraction.size() == eps_.size() && pressure_pa.size() == p_.size();
  for (std::size_t a = 0; a < 3; ++a) ok = ok && face_velocity[a].size() == u_[a].size();
  FINGERING_ASSERT(ok, "gas state arrays of this grid");
  eps_ = void_fraction;
  p_ = pressure_pa;
  u_ = face_velocity;
  inlet_dpdz_.resize(0);
}

}  // namespace fingering::gas
