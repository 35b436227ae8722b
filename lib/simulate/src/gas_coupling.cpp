#include "fingering/simulate/gas_coupling.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <span>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/gas/grid.hpp"
#include "fingering/simulate/setup.hpp"

namespace fingering::simulate {
using dem::Engine;
using dem::ParticleState;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Eigen::Vector3d extent(const Config& c) {
  return {c.container.width, c.container.depth, c.container.height};
}

coupling::CouplerOptions coupler_options(const gas::GasOptions& g) {
  coupling::CouplerOptions o;
  o.fluid_density_kg_per_m3 = g.density_kg_per_m3;
  o.fluid_viscosity_pa_s = g.viscosity_pa_s;
  return o;
}

}  // namespace

void validate_gas(const Config& c, double dt, double largest_particle_diameter_m) {
  gas::validate(c.gas, extent(c), largest_particle_diameter_m, dt);
}

GasCoupling::GasCoupling(const Config& c, double dt)
    : options_(c.gas),
      solver_options_(gas::solver_options(c.gas)),
      geometry_(c.container),
      gravity_(c.engine.gravity_m_per_s2),
      dt_(dt),
      every_(std::max<std::int64_t>(
          1, step_count(c.gas.coupling_interval_s, dt, "gas.coupling_interval_s"))),
      grid_(gas::make_grid(extent(c), c.gas.cell_size_m, c.container.periodic_x)),
      coupler_(grid_, coupler_options(c.gas)) {
  const auto N = Eigen::Index(grid_.cells());
  drag_coefficient_ = gas::CellField::Zero(N);
  explicit_force_ = gas::CellVectorField::Zero(N, 3);
}

Eigen::Vector3d GasCoupling::body_acceleration(double t) const {
  // Container frame: g minus the container's acceleration a_c = -A w^2 sin(w t) (z only).
  const double w = 2.0 * std::numbers::pi * geometry_.frequency;
  const double a_c = -geometry_.amplitude * w * w * std::sin(w * t);
  return {0.0, 0.0, -gravity_ - a_c};
}

void GasCoupling::gather(const Engine& e) {
  const ParticleState& s = e.state();
  const double t = e.time();
  const double off = e.container().offset(t), vc = e.container().velocity(t);
  const std::size_t n = s.size();
  position_.resize(n);
  velocity_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    position_[i] = {s.x[i] - geometry_.x0, s.y[i] - geometry_.y0, s.z[i] - geometry_.z0 - off};
    velocity_[i] = {s.vx[i], s.vy[i], s.vz[i] - vc};
  }
}

void GasCoupling::exchange(Engine& e) {
  const double t = e.time();
  const Eigen::Vector3d body = body_acceleration(t);
  auto t0 = Clock::now();
  gather(e);
  const ParticleState& s = e.state();
  const coupling::ParticleView view{std::span<const Eigen::Vector3d>(position_),
                                    std::span<const Eigen::Vector3d>(velocity_),
                                    std::span<const double>(s.radius)};
  coupler_.weights(view, weights_);  // once for both uses, memory reused
  const coupling::ParticleWeights& weights = weights_;
  const coupling::VoidFraction vf = coupler_.void_fraction(view, weights);
  timing_.void_fraction_s += seconds_since(t0);
  if (!solver_) {
    // First exchange: gas at rest in the bed's void fraction with its hydrostatic pressure, and
    // the drag coefficients of particles in that still gas, so the first step already feels
    // the bed (not an empty column).
    solver_ = std::make_unique<gas::Solver>(grid_, solver_options_, vf.void_fraction);
    solver_->set_hydrostatic_pressure(body);
    t0 = Clock::now();
    const coupling::ParticleForces f0 = coupler_.exchange(
        view, solver_->cell_velocity(), solver_->pressure_gradient(), vf.void_fraction, weights);
    drag_coefficient_ = f0.drag_coefficient_kg_per_m3_s;
    explicit_force_ = f0.explicit_force_n_per_m3;
    timing_.exchange_s += seconds_since(t0);
  }
  t0 = Clock::now();
  gas::StepInput in;
  in.dt_s = static_cast<double>(every_) * dt_;
  in.void_fraction = &vf.void_fraction;
  in.drag_coefficient = &drag_coefficient_;
  in.explicit_force = &explicit_force_;
  in.inlet_velocity_m_per_s = options_.inlet_velocity_m_per_s;
  in.body_acceleration_m_per_s2 = body;
  solver_->step(in);
  timing_.gas_step_s += seconds_since(t0);
  t0 = Clock::now();
  coupling::ParticleForces f = coupler_.exchange(view,
                                                 solver_->cell_velocity(),
                                                 solver_->pressure_gradient(),
                                                 solver_->void_fraction(),
                                                 weights);
  drag_coefficient_ = std::move(f.drag_coefficient_kg_per_m3_s);
  explicit_force_ = std::move(f.explicit_force_n_per_m3);
  // Lab frame: K (u_f - (v - v_c)) = K (u_f + v_c) - K v, with v_c frozen over the interval
  // (it changes by A w^2 x interval = 2e-3 m/s for the paper's vibration).
  const std::size_t n = s.size();
  const double vc = e.container().velocity(t);
  std::vector<double> force(3 * n), damping(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double K = f.drag_coefficient_kg_per_s[i];
    const Eigen::Vector3d& u = f.gas_velocity_m_per_s[i];
    const Eigen::Vector3d& fp = f.pressure_force_n[i];
    force[3 * i] = fp.x() + K * u.x();
    force[3 * i + 1] = fp.y() + K * u.y();
    force[3 * i + 2] = fp.z() + K * (u.z() + vc);
    damping[i] = K;
  }
  e.set_external_force(std::move(force), std::move(damping));
  timing_.exchange_s += seconds_since(t0);
  ++timing_.exchanges;
  last_step_ = e.step_count();
}

particles::GasFields GasCoupling::fields(const Engine& e) const {
  particles::GasFields g;
  if (!solver_) return g;
  g.cells = grid_.n;
  g.origin_m = {geometry_.x0, geometry_.y0, geometry_.z0 + e.container().offset(e.time())};
  g.spacing_m = grid_.spacing_m;
  const gas::CellField& eps = solver_->void_fraction();
  const gas::CellField& p = solver_->pressure_pa();
  const gas::CellVectorField u = solver_->cell_velocity();
  const std::size_t N = grid_.cells();
  g.void_fraction.assign(eps.data(), eps.data() + N);
  g.pressure_pa.assign(p.data(), p.data() + N);
  g.velocity_m_per_s.resize(N);
  for (std::size_t c = 0; c < N; ++c) {
    const auto r = Eigen::Index(c);
    g.velocity_m_per_s[c] = {u(r, 0), u(r, 1), u(r, 2)};
  }
  return g;
}

void GasCoupling::start(Engine& e) {
  exchange(e);
  e.prime();
}

void GasCoupling::before_step(Engine& e) {
  if (due(e)) exchange(e);
}

void GasCoupling::save(dem::ByteWriter& w, const Engine& e) const {
  w.pod(last_step_);
  std::vector<double> eps, p;
  std::array<std::vector<double>, 3> face;
  if (solver_) {
    const auto& ev = solver_->void_fraction();
    const auto& pv = solver_->pressure_pa();
    eps.assign(ev.data(), ev.data() + ev.size());
    p.assign(pv.data(), pv.data() + pv.size());
    for (int a = 0; a < 3; ++a) {
      const Eigen::ArrayXd& u = solver_->face_velocity(a);
      face[std::size_t(a)].assign(u.data(), u.data() + u.size());
    }
  }
  w.vec(eps);
  w.vec(p);
  for (const auto& u : face) w.vec(u);
  w.vec(std::vector<double>(drag_coefficient_.data(),
                            drag_coefficient_.data() + drag_coefficient_.size()));
  std::vector<double> explicit_force(std::size_t(explicit_force_.rows()) * 3);
  for (Eigen::Index c = 0; c < explicit_force_.rows(); ++c)
    for (Eigen::Index a = 0; a < 3; ++a)
      explicit_force[std::size_t(3 * c + a)] = explicit_force_(c, a);
  w.vec(explicit_force);
  w.vec(e.external_force());
  w.vec(e.external_damping());
}

void GasCoupling::restore(dem::ByteReader& r, Engine& e) {
  const std::int64_t last = r.pod<std::int64_t>();
  std::vector<double> eps_in, p_in, drag, explicit_force, force, damping;
  std::array<std::vector<double>, 3> face;
  r.vec(eps_in);
  r.vec(p_in);
  for (auto& u : face) r.vec(u);
  r.vec(drag);
  r.vec(explicit_force);
  r.vec(force);
  r.vec(damping);
  // A checkpoint of a gas run is saved after the first exchange (start): the gas forces are
  // always there, and the gas state too (save writes it whenever the solver exists).
  const std::size_t n = e.state().size();
  if (force.size() != 3 * n || damping.size() != n)
    throw InputError(r.where + ": checkpoint gas arrays differ in length");
  const std::size_t N = grid_.cells();
  if (drag.size() != N || explicit_force.size() != 3 * N || eps_in.size() != N || p_in.size() != N)
    throw InputError(r.where + ": the gas state does not match the grid of gas.cell_size_m");
  if (last < -1 || last > e.step_count())
    throw InputError(r.where + ": checkpoint's last gas exchange is not of this run");
  for (const auto* v :
       {&eps_in, &p_in, &face[0], &face[1], &face[2], &drag, &explicit_force, &force, &damping})
    for (double x : *v)
      if (!std::isfinite(x))
        throw InputError(r.where + ": checkpoint holds a gas value that is NaN or inf");
  for (double x : eps_in)
    if (!(x > 0.0 && x <= 1.0))
      throw InputError(r.where + ": checkpoint holds a gas void fraction outside (0, 1]");
  last_step_ = last;
  drag_coefficient_ = Eigen::Map<const gas::CellField>(drag.data(), Eigen::Index(N));
  for (std::size_t c = 0; c < N; ++c)
    for (std::size_t a = 0; a < 3; ++a)
      explicit_force_(Eigen::Index(c), Eigen::Index(a)) = explicit_force[3 * c + a];
  if (!eps_in.empty()) {
    const gas::CellField eps = Eigen::Map<const gas::CellField>(eps_in.data(), Eigen::Index(N));
    const gas::CellField p = Eigen::Map<const gas::CellField>(p_in.data(), Eigen::Index(N));
    std::array<Eigen::ArrayXd, 3> u;
    for (std::size_t a = 0; a < 3; ++a)
      u[a] = Eigen::Map<const Eigen::ArrayXd>(face[a].data(), Eigen::Index(face[a].size()));
    solver_ = std::make_unique<gas::Solver>(grid_, solver_options_, eps);
    for (std::size_t a = 0; a < 3; ++a)
      if (u[a].size() != solver_->face_velocity(int(a)).size())
        throw InputError(r.where + ": the gas state does not match the grid of gas.cell_size_m");
    solver_->restore(eps, p, u);
  }
  e.set_external_force(std::move(force), std::move(damping));
}

}  // namespace fingering::simulate
