#include "fingering/coupling/exchange.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "fingering/core/error.hpp"

namespace fingering::coupling {

Coupler::Coupler(const gas::Grid& grid, const CouplerOptions& options)
    : options_(options), deposition_(grid, options.deposition) {
  if (!(options.min_void_fraction > 0.0 && options.min_void_fraction < 1.0)) {
    std::ostringstream msg;
    msg << "minimum void fraction = " << options.min_void_fraction
        << ": expected a value in (0, 1)";
    throw InputError(msg.str());
  }
  if (!(options.fluid_density_kg_per_m3 > 0.0) || !(options.fluid_viscosity_pa_s > 0.0))
    throw InputError("coupling: expected a gas density > 0 kg/m^3 and viscosity > 0 Pa s");
}

void Coupler::check(const ParticleView& p) const {
  const std::size_t n = p.position_m.size();
  if (p.radius_m.size() != n || (!p.velocity_m_per_s.empty() && p.velocity_m_per_s.size() != n)) {
    std::ostringstream msg;
    msg << "coupling: " << n << " positions but " << p.radius_m.size() << " radii and "
        << p.velocity_m_per_s.size() << " velocities; expected one of each per particle";
    throw InputError(msg.str());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius_m[i] > 0.0) || !p.position_m[i].allFinite()) {
      std::ostringstream msg;
      msg << "coupling: particle " << i << " has radius " << p.radius_m[i]
          << " m or a non-finite position; expected a radius > 0 and a finite position";
      throw InputError(msg.str());
    }
  }
}

VoidFraction Coupler::void_fraction(const ParticleView& p) const {
  check(p);
  const gas::Grid& g = deposition_.grid();
  VoidFraction out;
  out.solid_volume_m3 = gas::CellField::Zero(Eigen::Index(g.cells()));
  std::vector<CellWeight> w;
  for (std::size_t i = 0; i < p.position_m.size(); ++i) {
    const double r = p.radius_m[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    deposition_.weights(p.position_m[i], w);
    for (const CellWeight& cw : w) out.solid_volume_m3[Eigen::Index(cw.cell)] += cw.weight * volume;
  }
  out.void_fraction =
      (1.0 - out.solid_volume_m3 / g.cell_volume_m3()).max(options_.min_void_fraction);
  return out;
}

ParticleForces Coupler::exchange(const ParticleView& p,
                                 const gas::CellVectorField& u_gas,
                                 const gas::CellVectorField& grad_p,
                                 const gas::CellField& eps_field) const {
  check(p);
  const gas::Grid& g = deposition_.grid();
  const Eigen::Index N = Eigen::Index(g.cells());
  if (u_gas.rows() != N || grad_p.rows() != N || eps_field.size() != N)
    throw InputError("coupling: gas fields must have one row per cell of the grid");
  const std::size_t n = p.position_m.size();
  ParticleForces out;
  out.drag_coefficient_kg_per_s.resize(n);
  out.gas_velocity_m_per_s.resize(n);
  out.void_fraction.resize(n);
  out.pressure_force_n.resize(n);
  out.force_n.resize(n);
  out.drag_coefficient_kg_per_m3_s = gas::CellField::Zero(N);
  out.explicit_force_n_per_m3 = gas::CellVectorField::Zero(N, 3);
  const double inv_V = 1.0 / g.cell_volume_m3();
  std::vector<CellWeight> w;
  for (std::size_t i = 0; i < n; ++i) {
    deposition_.weights(p.position_m[i], w);
    Eigen::Vector3d uf = Eigen::Vector3d::Zero(), gp = Eigen::Vector3d::Zero();
    double eps = 0.0;
    for (const CellWeight& cw : w) {
      const Eigen::Index c = Eigen::Index(cw.cell);
      uf += cw.weight * u_gas.row(c).matrix().transpose();
      gp += cw.weight * grad_p.row(c).matrix().transpose();
      eps += cw.weight * eps_field[c];
    }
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
    for (const CellWeight& cw : w) {
      const Eigen::Index c = Eigen::Index(cw.cell);
      out.drag_coefficient_kg_per_m3_s[c] += cw.weight * K * inv_V;
      out.explicit_force_n_per_m3.row(c) += (cw.weight * K * inv_V) * v.array().transpose();
    }
  }
  return out;
}

}  // namespace fingering::coupling
