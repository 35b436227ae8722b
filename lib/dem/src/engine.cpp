#include "fingering/dem/engine.hpp"

// The engine's state and its time step (engine.hpp): construction, the pair tables, the first
// half-step of velocity Verlet and the list rebuild it triggers. The force evaluation is in
// engine_forces.cpp, the outputs in engine_output.cpp.
#include <algorithm>
#include <cstring>
#include <numeric>

#include "fingering/core/error.hpp"

namespace fingering::dem {

Engine::Engine(EngineParams params, ParticleState state)
    : params_(std::move(params)), box_(params_.container), s_(std::move(state)) {
  FINGERING_ASSERT(!params_.species.empty(), "no species");
  for (std::size_t i = 0; i < s_.size(); ++i)
    FINGERING_ASSERT(s_.species[i] < params_.species.size(), "species index out of range");
  const std::size_t ns = params_.species.size();
  pair_table_.resize(ns * ns);
  wall_table_.resize(ns);
  for (std::size_t a = 0; a < ns; ++a) {
    for (std::size_t b = 0; b < ns; ++b) {
      pair_table_[a * ns + b] = make_pair_constants(params_.species[a].material,
                                                    params_.species[b].material,
                                                    params_.restitution,
                                                    params_.friction,
                                                    params_.rolling_friction,
                                                    params_.limit_force);
    }
    wall_table_[a] = make_pair_constants(params_.species[a].material,
                                         params_.wall_material,
                                         params_.wall_restitution,
                                         params_.wall_friction,
                                         params_.wall_rolling_friction,
                                         params_.limit_force);
  }
  threads_ = std::max(1, params_.threads);
  buf_.resize(static_cast<std::size_t>(threads_));
  scratch_d_.resize(static_cast<std::size_t>(threads_));
  scratch_n_.resize(static_cast<std::size_t>(threads_));
  for (const PairConstants& pc : pair_table_) {
    rolling_ = rolling_ || pc.rolling > 0.0;
    uniform_pairs_ =
        uniform_pairs_ && std::memcmp(&pc, pair_table_.data(), sizeof(PairConstants)) == 0;
  }
  isa_ = resolve_contact_isa(params_.contact_isa);
  // The vector loops do not do rolling friction between particles: the scalar AVX2 loop, which
  // gives the same results, runs instead.
  if (rolling_ && (isa_ == ContactIsa::kAvx2x4 || isa_ == ContactIsa::kAvx512x8))
    isa_ = resolve_contact_isa(ContactIsa::kAvx2);
  thread_walls_.resize(static_cast<std::size_t>(threads_));
  thread_counts_.resize(static_cast<std::size_t>(threads_));
  block_.resize(static_cast<std::size_t>(threads_) + 1);
  reach_.resize(static_cast<std::size_t>(threads_));
  input_index_.resize(s_.size());
  std::iota(input_index_.begin(), input_index_.end(), std::uint32_t{0});
}

void Engine::build_lists(bool sort) {
  lists_.build(s_, box_, time(), params_.skin, parallel() ? threads_ : 1, sort);
  if (!sort) return;
  // As LIGGGHTS: the next sort at the first rebuild on or after the next multiple of the
  // interval (a function of the step, so a resumed run sorts where the uninterrupted one does).
  next_sort_ = (step_ / params_.sort_interval + 1) * params_.sort_interval;
  const std::vector<std::uint32_t>& from = lists_.moved_from;
  const std::size_t n = from.size();
  std::vector<std::uint32_t> idx(n);
  for (std::size_t a = 0; a < n; ++a) idx[a] = input_index_[from[a]];
  input_index_.swap(idx);
  if (!ext_force_.empty()) {
    std::vector<double> f(3 * n), d(n);
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t c = 0; c < 3; ++c) f[3 * a + c] = ext_force_[3 * from[a] + c];
      d[a] = ext_damping_[from[a]];
    }
    ext_force_.swap(f);
    ext_damping_.swap(d);
  }
}

ParticleState Engine::state_in_input_order() const {
  ParticleState s = s_;
  std::vector<std::uint32_t> from(s_.size());
  for (std::size_t i = 0; i < from.size(); ++i)
    from[input_index_[i]] = static_cast<std::uint32_t>(i);
  s.permute(from);
  return s;
}

void Engine::set_external_force(std::vector<double> force, std::vector<double> damping) {
  FINGERING_ASSERT((force.empty() && damping.empty()) ||
                       (force.size() == 3 * s_.size() && damping.size() == s_.size()),
                   "external force: 3 values and 1 damping per particle expected");
  ext_force_ = std::move(force);
  ext_damping_ = std::move(damping);
}

void Engine::set_container(const ContainerGeometry& g) {
  params_.container = g;
  box_ = Container(g);
  lists_.ref_x.clear();  // forces a rebuild (wall set or motion may differ)
}

std::size_t Engine::bytes() const {
  std::size_t b = lists_.bytes();
  b += s_.size() * (19 * sizeof(double) + sizeof(std::int64_t) + 1);
  b += input_index_.capacity() * sizeof(std::uint32_t);
  b += (ext_force_.capacity() + ext_damping_.capacity()) * sizeof(double);
  for (const auto& v : buf_) b += v.capacity() * sizeof(double);
  for (const auto& v : scratch_d_) b += v.capacity() * sizeof(double);
  for (const auto& v : scratch_n_) b += v.capacity() * sizeof(std::int32_t);
  b += pair_force_.capacity() * sizeof(double) + wall_force_entry_.capacity() * sizeof(double);
  b += pair_periodic_.capacity();
  return b;
}

void Engine::prime() {
  build_lists(params_.sort_interval > 0);  // LIGGGHTS sorts at every run's setup
  // LIGGGHTS evaluates the setup forces without advancing the springs.
  const std::vector<double> pair_keep = lists_.pair_shear, wall_keep = lists_.wall_shear;
  compute_forces<true, false>();
  lists_.pair_shear = pair_keep;
  lists_.wall_shear = wall_keep;
}

void Engine::step(bool record) {
  const std::size_t n = s_.size();
  const double dt = params_.dt;
  const bool refs = lists_.ref_x.size() == n;
  const double* rx = lists_.ref_x.data();
  const double* ry = lists_.ref_y.data();
  const double* rz = lists_.ref_z.data();
  // Displacements are measured relative to the container's own motion c since the last build:
  // a pair's distance changes by |(d_i - c) - (d_j - c)| <= 2 max |d_i - c|, a particle's distance
  // to a wall (moving by c, along z) by at most |d_i - c|. So the lists stay valid while
  // 2 max |d_i - c| <= skin, and a bed riding on the vibrating container needs no rebuild.
  const double c_move =
      refs ? box_.offset(static_cast<double>(step_ + 1) * dt) - lists_.ref_offset : 0.0;
  double max_d2 = 0.0;
  // First half-step of velocity Verlet (engine.hpp) fused with the largest displacement
  // since the last list build, on raw arrays so that it vectorises.
  double* __restrict x = s_.x.data();
  double* __restrict y = s_.y.data();
  double* __restrict z = s_.z.data();
  double* __restrict vx = s_.vx.data();
  double* __restrict vy = s_.vy.data();
  double* __restrict vz = s_.vz.data();
  double* __restrict wx = s_.wx.data();
  double* __restrict wy = s_.wy.data();
  double* __restrict wz = s_.wz.data();
  const double* __restrict fx = s_.fx.data();
  const double* __restrict fy = s_.fy.data();
  const double* __restrict fz = s_.fz.data();
  const double* __restrict tx = s_.tx.data();
  const double* __restrict ty = s_.ty.data();
  const double* __restrict tz = s_.tz.data();
  const double* __restrict im = s_.inv_mass.data();
  const double* __restrict ii = s_.inv_inertia.data();
  const double h = 0.5 * dt;
  // Without the reference positions (before the first build) the displacement is not needed.
  const double* rxs = refs ? rx : x;
  const double* rys = refs ? ry : y;
  const double* rzs = refs ? rz : z;
#pragma omp parallel for simd num_threads(threads_) if (parallel()) schedule(static) \
    reduction(max                                                                    \
              : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    const double a = h * im[i];
    const double vxi = vx[i] + a * fx[i], vyi = vy[i] + a * fy[i], vzi = vz[i] + a * fz[i];
    const double xi = x[i] + dt * vxi, yi = y[i] + dt * vyi, zi = z[i] + dt * vzi;
    const double b = h * ii[i];
    vx[i] = vxi;
    vy[i] = vyi;
    vz[i] = vzi;
    wx[i] += b * tx[i];
    wy[i] += b * ty[i];
    wz[i] += b * tz[i];
    const double dx = xi - rxs[i], dy = yi - rys[i], dz = zi - rzs[i] - c_move;
    x[i] = xi;
    y[i] = yi;
    z[i] = zi;
    const double d2 = dx * dx + dy * dy + dz * dz;
    max_d2 = d2 > max_d2 ? d2 : max_d2;
  }
  if (!refs) max_d2 = 0.0;
  ++step_;
  if (!refs || 4.0 * max_d2 > params_.skin * params_.skin)
    build_lists(params_.sort_interval > 0 && step_ >= next_sort_);
  if (record) {
    compute_forces<true, true>();
  } else {
    compute_forces<false, true>();
  }
}

}  // namespace fingering::dem
