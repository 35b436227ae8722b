// The momentum predictor of the gas step (docs/gas.md): convection, viscous exchange, body
// force, drag and the old pressure gradient on every face of the staggered grid.
#include "staggered.hpp"

namespace fingering::gas::detail {
namespace {

// Convection (first-order upwind, inflow sides only) and viscous exchange of a face's control
// volume with its six neighbours, N.
struct Transport {
  double conv = 0.0, visc = 0.0;
};

// Transport of face f (index fe) of axis d, with cells fc, velocity uf and void fraction ef.
// Beyond a boundary a ghost value stands in for the missing neighbour.
Transport transport(const PredictorInput& in,
                    int d,
                    const Index3& f,
                    Eigen::Index fe,
                    const FaceCells& fc,
                    double uf,
                    double ef) {
  const Grid& g = in.faces.g;
  const std::size_t du = std::size_t(d);
  const auto fcnt = g.face_counts(d);
  const Eigen::ArrayXd& ud = in.u[du];
  const double mu = in.options.viscosity_pa_s;
  Transport t;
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
        F_out = s * 0.5 * (in.mflux[du][fe] + in.mflux[du][Eigen::Index(nbi)]);
        const long c_between = s > 0 ? fc.c1 : fc.c0;
        eps_cv = in.eps1[c_between];
      } else {
        // Mass flux through the control volume's edge: mean of the e-fluxes of the face's cells
        // on side s.
        double sum = 0.0;
        int count = 0;
        for (long c : {fc.c0, fc.c1}) {
          if (c < 0) continue;
          Index3 ci{int(c % g.n[0]), int((c / g.n[0]) % g.n[1]), int(c / (long(g.n[0]) * g.n[1]))};
          if (s > 0) ci[eu] += 1;
          if (g.periodic(e)) ci[eu] %= g.n[eu];
          sum += in.mflux[eu][Eigen::Index(g.face(e, ci[0], ci[1], ci[2]))];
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
          const bool mirror = e == 2 ? s < 0 : in.options.walls == WallType::kNoSlip;
          unb = mirror ? -uf : uf;
        } else {
          const std::size_t nbi = g.face(d, nb[0], nb[1], nb[2]);
          unb = ud[Eigen::Index(nbi)];
          eps_cv = 0.5 * (ef + in.faces.mean(in.eps1, in.faces.cells(d, nb)));
        }
      }
      if (F_out < 0.0) t.conv += -F_out * (uf - unb);  // first-order upwind, inflow sides only
      t.visc += mu * eps_cv * Ae / he * (unb - uf);
    }
  }
  return t;
}

}  // namespace

Predicted predict(const PredictorInput& in) {
  const Grid& g = in.faces.g;
  const double dt = in.step.dt_s;
  const double rho = in.options.density_kg_per_m3;
  const double V = g.cell_volume_m3();
  const double p_out = in.options.outlet_pressure_pa;
  Predicted out;
  for (int d = 0; d < 3; ++d) {
    const std::size_t du = std::size_t(d);
    out.uhat[du].resize(static_cast<Eigen::Index>(g.faces(d)));
    out.coef[du] = Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(g.faces(d)));
    out.epsf[du].resize(static_cast<Eigen::Index>(g.faces(d)));
    const Eigen::ArrayXd& ud = in.u[du];
    in.faces.for_each(d, [&](const Index3& f, std::size_t fi) {
      const Eigen::Index fe = Eigen::Index(fi);
      const FaceCells fc = in.faces.cells(d, f);
      const double ef = in.faces.mean(in.eps1, fc);
      out.epsf[du][fe] = ef;
      const FaceKind kind = face_kind(g, d, f[du]);
      if (kind == FaceKind::kWall) {
        out.uhat[du][fe] = 0.0;
        return;
      }
      if (kind == FaceKind::kInlet) {
        out.uhat[du][fe] = in.step.inlet_velocity_m_per_s / ef;  // superficial -> interstitial
        return;
      }
      const double uf = ud[fe];
      const Transport t = transport(in, d, f, fe, fc, uf, ef);
      double grad_p;
      if (kind == FaceKind::kOutlet)
        grad_p = (p_out - in.p[fc.c0]) / (0.5 * g.spacing_m[d]);
      else
        grad_p = (in.p[fc.c1] - in.p[fc.c0]) / g.spacing_m[d];
      const double Kf = in.faces.mean(in.K, fc);
      const double Sf = in.faces.mean(in.S.col(d), fc);
      const double a = ef * rho / dt + Kf;
      const double rhs = ef * rho / dt * uf + (t.visc - t.conv) / V +
                         ef * rho * in.step.body_acceleration_m_per_s2[d] + Sf - ef * grad_p;
      out.uhat[du][fe] = rhs / a;
      out.coef[du][fe] = ef / a;
    });
  }
  return out;
}

}  // namespace fingering::gas::detail
