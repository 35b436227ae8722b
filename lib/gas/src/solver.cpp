#include "fingering/gas/solver.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering::gas {

namespace {

using Index3 = std::array<int, 3>;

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

Solver::FaceKind Solver::face_kind(int axis, int i) const {
  if (grid_.periodic(axis)) return FaceKind::kInterior;
  const int n = grid_.n[std::size_t(axis)];
  if (axis == 2) {
    if (i == 0) return FaceKind::kInlet;
    if (i == n) return FaceKind::kOutlet;
    return FaceKind::kInterior;
  }
  return (i == 0 || i == n) ? FaceKind::kWall : FaceKind::kInterior;
}

StepReport Solver::step(const StepInput& in) {
  const Grid& g = grid_;
  const std::size_t N = g.cells();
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
  const double mu = options_.viscosity_pa_s;
  const double V = g.cell_volume_m3();
  const double p_out = options_.outlet_pressure_pa;

  // Cell of (i, j, k), wrapping i on a periodic x.
  auto cell_of = [&](Index3 c) {
    if (g.periodic_x) c[0] = (c[0] % g.n[0] + g.n[0]) % g.n[0];
    return g.cell(c[0], c[1], c[2]);
  };
  // The two cells of face `f` of axis d: c0 below (index - 1 along d), c1 above; -1 if outside.
  struct FaceCells {
    long c0 = -1, c1 = -1;
  };
  auto face_cells = [&](int d, const Index3& f) {
    FaceCells fc;
    const int nd = g.n[std::size_t(d)];
    Index3 lo = f;
    lo[std::size_t(d)] -= 1;
    if (lo[std::size_t(d)] >= 0 || g.periodic(d)) fc.c0 = static_cast<long>(cell_of(lo));
    if (f[std::size_t(d)] < nd) fc.c1 = static_cast<long>(cell_of(f));
    return fc;
  };
  auto face_mean = [&](const auto& field, const FaceCells& fc) {
    if (fc.c0 >= 0 && fc.c1 >= 0) return 0.5 * (field[fc.c0] + field[fc.c1]);
    return fc.c0 >= 0 ? double(field[fc.c0]) : double(field[fc.c1]);
  };
  auto for_faces = [&](int d, auto&& body) {
    const auto fcnt = g.face_counts(d);
    for (int k = 0; k < fcnt[2]; ++k)
      for (int j = 0; j < fcnt[1]; ++j)
        for (int i = 0; i < fcnt[0]; ++i) body(Index3{i, j, k}, g.face(d, i, j, k));
  };

  // Mass fluxes (kg/s, along +axis) of the old state: they satisfied Eq. (3) with the old eps.
  std::array<Eigen::ArrayXd, 3> mflux;
  for (int d = 0; d < 3; ++d) {
    mflux[std::size_t(d)].resize(static_cast<Eigen::Index>(g.faces(d)));
    const double A = g.face_area_m2(d);
    for_faces(d, [&](const Index3& f, std::size_t fi) {
      mflux[std::size_t(d)][Eigen::Index(fi)] =
          rho * A * face_mean(eps_, face_cells(d, f)) * u_[std::size_t(d)][Eigen::Index(fi)];
    });
  }

  // 1. Predictor: u_hat = [eps rho/dt u - conv + visc + eps rho g + f - eps grad p_old] / (eps
  // rho/dt + K).
  std::array<Eigen::ArrayXd, 3> uhat, coef, epsf;
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const auto fcnt = g.face_counts(d);
    uhat[du].resize(static_cast<Eigen::Index>(g.faces(d)));
    coef[du] = Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(g.faces(d)));
    epsf[du].resize(static_cast<Eigen::Index>(g.faces(d)));
    const Eigen::ArrayXd& ud = u_[du];
    for_faces(d, [&](const Index3& f, std::size_t fi) {
      const Eigen::Index fe = Eigen::Index(fi);
      const FaceCells fc = face_cells(d, f);
      const double ef = face_mean(eps1, fc);
      epsf[du][fe] = ef;
      const FaceKind kind = face_kind(d, f[du]);
      if (kind == FaceKind::kWall) {
        uhat[du][fe] = 0.0;
        return;
      }
      if (kind == FaceKind::kInlet) {
        uhat[du][fe] = in.inlet_velocity_m_per_s / ef;  // superficial -> interstitial
        return;
      }
      const double uf = ud[fe];
      double conv = 0.0, visc = 0.0;  // N (per control volume)
      for (int e = 0; e < 3; ++e) {
        const std::size_t eu = std::size_t(e);
        const double Ae = g.face_area_m2(e);
        const double he = g.spacing_m[e];
        for (int s = -1; s <= 1; s += 2) {
          Index3 nb = f;
          nb[eu] += s;
          double unb = uf, eps_cv = ef, F_out = 0.0;
          if (e == d) {
            if (g.periodic(d)) nb[eu] = (nb[eu] + fcnt[eu]) % fcnt[eu];
            if (nb[eu] < 0 || nb[eu] >= fcnt[eu]) continue;  // beyond the outlet: zero gradient
            const std::size_t nbi = g.face(d, nb[0], nb[1], nb[2]);
            unb = ud[Eigen::Index(nbi)];
            F_out = s * 0.5 * (mflux[du][fe] + mflux[du][Eigen::Index(nbi)]);
            const long c_between = s > 0 ? fc.c1 : fc.c0;
            eps_cv = eps1[c_between];
          } else {
            // Mass flux through the control volume's edge: mean of the e-fluxes of the face's cells
            // on side s.
            double sum = 0.0;
            int count = 0;
            for (long c : {fc.c0, fc.c1}) {
              if (c < 0) continue;
              Index3 ci{
                  int(c % g.n[0]), int((c / g.n[0]) % g.n[1]), int(c / (long(g.n[0]) * g.n[1]))};
              if (s > 0) ci[eu] += 1;
              if (g.periodic(e)) ci[eu] %= g.n[eu];
              sum += mflux[eu][Eigen::Index(g.face(e, ci[0], ci[1], ci[2]))];
              ++count;
            }
            F_out = s * sum / count;
            const bool outside = nb[eu] < 0 || nb[eu] >= fcnt[eu];
            if (outside && g.periodic(e)) {
              nb[eu] = (nb[eu] + fcnt[eu]) % fcnt[eu];
            }
            if (outside && !g.periodic(e)) {
              // Ghost value: mirror for no-slip walls and the inlet (no tangential gas velocity at
              // the distributor), copy for slip walls and the outlet (zero gradient).
              const bool mirror = e == 2 ? s < 0 : options_.walls == WallType::kNoSlip;
              unb = mirror ? -uf : uf;
            } else {
              const std::size_t nbi = g.face(d, nb[0], nb[1], nb[2]);
              unb = ud[Eigen::Index(nbi)];
              eps_cv = 0.5 * (ef + face_mean(eps1, face_cells(d, nb)));
            }
          }
          if (F_out < 0.0) conv += -F_out * (uf - unb);  // first-order upwind, inflow sides only
          visc += mu * eps_cv * Ae / he * (unb - uf);
        }
      }
      double grad_p;
      if (kind == FaceKind::kOutlet)
        grad_p = (p_out - p_[fc.c0]) / (0.5 * g.spacing_m[d]);
      else
        grad_p = (p_[fc.c1] - p_[fc.c0]) / g.spacing_m[d];
      const double Kf = face_mean(K, fc);
      const double Sf = face_mean(S.col(d), fc);
      const double a = ef * rho / dt + Kf;
      const double rhs = ef * rho / dt * uf + (visc - conv) / V +
                         ef * rho * in.body_acceleration_m_per_s2[d] + Sf - ef * grad_p;
      uhat[du][fe] = rhs / a;
      coef[du][fe] = ef / a;
    });
  }

  // 2. Pressure correction phi: the corrected velocities u = u_hat - coef grad phi satisfy the
  // discrete Eq. (3), (eps1 - eps0) V / dt + sum_faces A eps_f u = 0, in every cell.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(7 * N);
  Eigen::VectorXd rhs = -((eps1 - eps_) * (V / dt)).matrix();
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const double A = g.face_area_m2(d);
    for_faces(d, [&](const Index3& f, std::size_t fi) {
      const Eigen::Index fe = Eigen::Index(fi);
      const FaceCells fc = face_cells(d, f);
      const double flux = A * epsf[du][fe] * uhat[du][fe];
      if (fc.c0 >= 0) rhs[fc.c0] -= flux;
      if (fc.c1 >= 0) rhs[fc.c1] += flux;
      const FaceKind kind = face_kind(d, f[du]);
      if (kind == FaceKind::kInterior) {
        const double C = A * epsf[du][fe] * coef[du][fe] / g.spacing_m[d];
        triplets.emplace_back(fc.c0, fc.c0, C);
        triplets.emplace_back(fc.c1, fc.c1, C);
        triplets.emplace_back(fc.c0, fc.c1, -C);
        triplets.emplace_back(fc.c1, fc.c0, -C);
      } else if (kind == FaceKind::kOutlet) {
        triplets.emplace_back(
            fc.c0, fc.c0, A * epsf[du][fe] * coef[du][fe] / (0.5 * g.spacing_m[d]));
      }
    });
  }
  Eigen::SparseMatrix<double> M(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(N));
  M.setFromTriplets(triplets.begin(), triplets.end());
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

  // 3. Correct velocities and pressure.
  StepReport report;
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const double A = g.face_area_m2(d);
    for_faces(d, [&](const Index3& f, std::size_t fi) {
      const Eigen::Index fe = Eigen::Index(fi);
      const FaceCells fc = face_cells(d, f);
      const FaceKind kind = face_kind(d, f[du]);
      double u = uhat[du][fe];
      if (kind == FaceKind::kInterior)
        u -= coef[du][fe] * (phi[fc.c1] - phi[fc.c0]) / g.spacing_m[d];
      else if (kind == FaceKind::kOutlet)
        u -= coef[du][fe] * (0.0 - phi[fc.c0]) / (0.5 * g.spacing_m[d]);
      u_[du][fe] = u;
      if (kind == FaceKind::kInlet) report.inflow_kg_per_s += rho * A * epsf[du][fe] * u;
      if (kind == FaceKind::kOutlet) report.outflow_kg_per_s += rho * A * epsf[du][fe] * u;
      report.courant = std::max(report.courant, std::abs(u) * dt / g.spacing_m[d]);
    });
  }
  p_ += phi.array();
  report.max_pressure_correction_pa = phi.cwiseAbs().maxCoeff();

  // Residual of the discrete Eq. (3) with the corrected fluxes.
  CellField div = (eps1 - eps_) * (V / dt);
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    const double A = g.face_area_m2(d);
    for_faces(d, [&](const Index3& f, std::size_t fi) {
      const FaceCells fc = face_cells(d, f);
      const double flux = A * epsf[du][Eigen::Index(fi)] * u_[du][Eigen::Index(fi)];
      if (fc.c0 >= 0) div[fc.c0] += flux;
      if (fc.c1 >= 0) div[fc.c1] -= flux;
    });
    report.diffusion_number += mu / rho * dt / (g.spacing_m[d] * g.spacing_m[d]);
  }
  report.continuity_residual = div.abs().maxCoeff() * dt / V;
  report.mass_change_kg = rho * V * (eps1 - eps_).sum();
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
          // Low face: between c - e_d and c.
          if (c[du] > 0 || g.periodic(d)) {
            Index3 lo = c;
            lo[du] = (c[du] - 1 + nd) % nd;
            sum += (p_[ci] - p_[Eigen::Index(g.cell(lo[0], lo[1], lo[2]))]) / h;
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
}

}  // namespace fingering::gas
