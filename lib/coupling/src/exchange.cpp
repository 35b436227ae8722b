#include "fingering/coupling/exchange.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "fingering/core/error.hpp"

namespace fingering::coupling {

Coupler::Coupler(const gas::Grid& grid, const CouplerOptions& options)
    : options_(options), deposition_(grid, options.deposition) {
  // The options come from a checked config (gas::validate): out of range is a caller's bug.
  FINGERING_ASSERT(options.min_void_fraction > 0.0 && options.min_void_fraction < 1.0,
                   "minimum void fraction in (0, 1)");
  FINGERING_ASSERT(options.fluid_density_kg_per_m3 > 0.0 && options.fluid_viscosity_pa_s > 0.0,
                   "gas density and viscosity > 0");
}

void Coupler::check(const ParticleView& p) const {
  const std::size_t n = p.position_m.size();
  FINGERING_ASSERT(
      p.radius_m.size() == n && (p.velocity_m_per_s.empty() || p.velocity_m_per_s.size() == n),
      "one radius and one velocity per particle position");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius_m[i] > 0.0) || !p.position_m[i].allFinite()) {
      std::ostringstream msg;
      msg << "coupling: particle " << i << " has radius " << p.radius_m[i]
          << " m or a non-finite position; expected a radius > 0 and a finite position";
      throw InputError(msg.str());
    }
  }
}

ParticleWeights Coupler::weights(const ParticleView& p) const {
  ParticleWeights out;
  weights(p, out);
  return out;
}

void Coupler::weights(const ParticleView& p, ParticleWeights& out) const {
  check(p);
  const std::size_t n = p.position_m.size();
  out.offset.resize(n + 1);
  out.weights.clear();
  out.offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    deposition_.append_weights(p.position_m[i], out.weights);
    out.offset[i + 1] = out.weights.size();
  }
}

VoidFraction Coupler::void_fraction(const ParticleView& p) const {
  return void_fraction(p, weights(p));
}

VoidFraction Coupler::void_fraction(const ParticleView& p, const ParticleWeights& pw) const {
  const gas::Grid& g = deposition_.grid();
  const std::size_t n = p.position_m.size();
  FINGERING_ASSERT(pw.offset.size() == n + 1, "weights of these particles");
  VoidFraction out;
  out.solid_volume_m3 = gas::CellField::Zero(Eigen::Index(g.cells()));
  double* solid = out.solid_volume_m3.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius_m[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    for (std::size_t k = pw.offset[i]; k < pw.offset[i + 1]; ++k)
      solid[pw.weights[k].cell] += pw.weights[k].weight * volume;
  }
  out.void_fraction =
      (1.0 - out.solid_volume_m3 / g.cell_volume_m3()).max(options_.min_void_fraction);
  return out;
}

ParticleForces Coupler::exchange(const ParticleView& p,
                                 const gas::CellVectorField& u_gas,
                                 const gas::CellVectorField& grad_p,
                                 const gas::CellField& eps_field) const {
  return exchange(p, u_gas, grad_p, eps_field, weights(p));
}

ParticleForces Coupler::exchange(const ParticleView& p,
                                 const gas::CellVectorField& u_gas,
                                 const gas::CellVectorField& grad_p,
                                 const gas::CellField& eps_field,
                                 const ParticleWeights& pw) const {
  const gas::Grid& g = deposition_.grid();
  const Eigen::Index N = Eigen::Index(g.cells());
  FINGERING_ASSERT(u_gas.rows() == N && grad_p.rows() == N && eps_field.size() == N,
                   "gas fields with one row per cell of the grid");
  const std::size_t n = p.position_m.size();
  FINGERING_ASSERT(pw.offset.size() == n + 1, "weights of these particles");
  ParticleForces out;
  out.drag_coefficient_kg_per_s.resize(n);
  out.gas_velocity_m_per_s.resize(n);
  out.void_fraction.resize(n);
  out.pressure_force_n.resize(n);
  out.force_n.resize(n);
  out.drag_coefficient_kg_per_m3_s = gas::CellField::Zero(N);
  out.explicit_force_n_per_m3 = gas::CellVectorField::Zero(N, 3);
  const double inv_V = 1.0 / g.cell_volume_m3();
  // Columns as plain arrays: a row of a column-major N x 3 array is strided.
  const double* ux = u_gas.col(0).data();
  const double* uy = u_gas.col(1).data();
  const double* uz = u_gas.col(2).data();
  const double* gx = grad_p.col(0).data();
  const double* gy = grad_p.col(1).data();
  const double* gz = grad_p.col(2).data();
  const double* ef = eps_field.data();
  double* ksl = out.drag_coefficient_kg_per_m3_s.data();
  double* fx = out.explicit_force_n_per_m3.col(0).data();
  double* fy = out.explicit_force_n_per_m3.col(1).data();
  double* fz = out.explicit_force_n_per_m3.col(2).data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k0 = pw.offset[i], k1 = pw.offset[i + 1];
    double u0 = 0, u1 = 0, u2 = 0, g0 = 0, g1 = 0, g2 = 0, eps = 0.0;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t c = pw.weights[k].cell;
      const double w = pw.weights[k].weight;
      u0 += w * ux[c];
      u1 += w * uy[c];
      u2 += w * uz[c];
      g0 += w * gx[c];
      g1 += w * gy[c];
      g2 += w * gz[c];
      eps += w * ef[c];
    }
    const Eigen::Vector3d uf(u0, u1, u2), gp(g0, g1, g2);
    eps = std::clamp(eps, options_.min_void_fraction, 1.0);
    const Eigen::Vector3d v =
        p.velocity_m_per_s.empty() ? Eigen::Vector3d::Zero() : p.velocity_m_per_s[i];
    const double r = p.radius_m[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const KochHill kh = koch_hill(2.0 * r,
                                  eps,
                                  (uf - v).norm(),
                                  options_.fluid_density_kg_per_m3,
                                  options_.fluid_viscosity_pa_s,
                                  options_.model);
    const double K = kh.coefficient;
    out.drag_coefficient_kg_per_s[i] = K;
    out.gas_velocity_m_per_s[i] = uf;
    out.void_fraction[i] = eps;
    out.pressure_force_n[i] = -volume * gp;
    out.force_n[i] = out.pressure_force_n[i] + K * (uf - v);
    const double kv = K * inv_V;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t c = pw.weights[k].cell;
      const double wk = pw.weights[k].weight * kv;
      ksl[c] += wk;
      fx[c] += wk * v.x();
      fy[c] += wk * v.y();
      fz[c] += wk * v.z();
    }
  }
  return out;
}

}  // namespace fingering::coupling
