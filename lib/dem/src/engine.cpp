#include "fingering/dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/dem/integrator.hpp"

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
                                                    params_.rolling_friction);
    }
    wall_table_[a] = make_pair_constants(params_.species[a].material,
                                         params_.wall_material,
                                         params_.wall_restitution,
                                         params_.wall_friction,
                                         params_.wall_rolling_friction);
  }
  threads_ = std::max(1, params_.threads);
  isa_ = resolve_contact_isa(params_.contact_isa);
  buf_.resize(static_cast<std::size_t>(threads_));
  thread_walls_.resize(static_cast<std::size_t>(threads_));
  thread_counts_.resize(static_cast<std::size_t>(threads_));
  block_.resize(static_cast<std::size_t>(threads_) + 1);
  reach_.resize(static_cast<std::size_t>(threads_));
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
  for (const auto& v : buf_) b += v.capacity() * sizeof(double);
  b += pair_force_.capacity() * sizeof(double) + wall_force_entry_.capacity() * sizeof(double);
  b += pair_periodic_.capacity();
  return b;
}

void Engine::prime() {
  lists_.build(s_, box_, time(), params_.skin, parallel() ? threads_ : 1);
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
  // First half-step fused with the largest displacement since the last list build.
#pragma omp parallel for num_threads(threads_) if (parallel()) schedule(static) \
    reduction(max                                                               \
              : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    verlet_first_half(s_, i, dt);
    if (refs) {
      const double dx = s_.x[i] - rx[i], dy = s_.y[i] - ry[i], dz = s_.z[i] - rz[i] - c_move;
      max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
    }
  }
  ++step_;
  const double t = time();
  if (!refs || 4.0 * max_d2 > params_.skin * params_.skin)
    lists_.build(s_, box_, t, params_.skin, parallel() ? threads_ : 1);
  if (record) {
    compute_forces<true, true>();
  } else {
    compute_forces<false, true>();
  }
}

namespace {

/// Everything the contact loop reads or writes, gathered so that its builds (portable and
/// AVX2+FMA) share one body.
struct ContactArgs {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *radius, *mass;
  const std::uint8_t* species;
  const std::size_t* pair_offset;
  const std::uint32_t* pair_j;
  double* pair_shear;
  const std::size_t* wall_offset;
  const std::uint8_t* wall_id;
  double* wall_shear;
  const PairConstants* pair_table;  ///< species x species
  const PairConstants* wall_table;  ///< per species
  std::size_t species_count;
  const Plane* planes;
  const double* wall_pos;
  double wall_vz;
  bool periodic_x;
  double width, half_width;
  double dt;
  // Record steps only.
  double* pair_force;
  std::uint8_t* pair_periodic;
  double* wall_force;
};

/// A thread's record-step sums: force on each wall, largest overlap, contact counts.
struct ContactTally {
  std::array<double, 3 * kWallCount + 1> walls{};  // + max overlap
  std::size_t contacts = 0, wall_contacts = 0;
};

/// The contact loop of one thread: pair and wall contacts of particles [i_lo, i_hi), forces and
/// torques accumulated into B (6 per particle). Always inlined into its builds below. The
/// arrays are read through `a` rather than copied into 18 local pointers, which GCC kept in
/// registers for the whole loop and so spilled more (callgrind: 0.6 % more instructions).
template <bool Record>
[[gnu::always_inline]] inline void contact_block(
    const ContactArgs& a, std::size_t i_lo, std::size_t i_hi, double* B, ContactTally& tally) {
  const bool px = a.periodic_x;
  const double width = a.width, half = a.half_width;
  const double dt = a.dt;
  for (std::size_t i = i_lo; i < i_hi; ++i) {
    const double xi = a.x[i], yi = a.y[i], zi = a.z[i];
    const double vxi = a.vx[i], vyi = a.vy[i], vzi = a.vz[i];
    const double wxi = a.wx[i], wyi = a.wy[i], wzi = a.wz[i];
    const double ri = a.radius[i], mi = a.mass[i];
    const PairConstants* prow = a.pair_table + a.species[i] * a.species_count;
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::size_t k = a.pair_offset[i]; k < a.pair_offset[i + 1]; ++k) {
      const std::uint32_t j = a.pair_j[k];
      double dx = xi - a.x[j];
      std::uint8_t wrapped = 0;
      if (px) {
        if (dx > half) {
          dx -= width;
          wrapped = 1;
        } else if (dx < -half) {
          dx += width;
          wrapped = 1;
        }
      }
      const double dy = yi - a.y[j], dz = zi - a.z[j];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double rj = a.radius[j];
      const double radsum = ri + rj;
      double* sh = a.pair_shear + 3 * k;
      if (rsq >= radsum * radsum) {
        // Contact lost: history gone (LIGGGHTS surfacesClose). Written only when set, so that
        // the many near-but-apart pairs leave their cache lines clean.
        if (sh[0] != 0.0 || sh[1] != 0.0 || sh[2] != 0.0) sh[0] = sh[1] = sh[2] = 0.0;
        continue;
      }
      const double r = std::sqrt(rsq);
      const double rinv = 1.0 / r;
      const double nx = dx * rinv, ny = dy * rinv, nz = dz * rinv;
      const double delta = radsum - r;
      const double ci = ri - 0.5 * delta, cj = rj - 0.5 * delta;
      const double mj = a.mass[j];
      const PairConstants& pc = prow[a.species[j]];
      const ContactForce cf = hertz_mindlin(pc,
                                            nx,
                                            ny,
                                            nz,
                                            delta,
                                            vxi - a.vx[j],
                                            vyi - a.vy[j],
                                            vzi - a.vz[j],
                                            ci * wxi + cj * a.wx[j],
                                            ci * wyi + cj * a.wy[j],
                                            ci * wzi + cj * a.wz[j],
                                            ri * rj / radsum,
                                            mi * mj / (mi + mj),
                                            sh,
                                            dt);
      double tix = -ci * cf.torx, tiy = -ci * cf.tory, tiz = -ci * cf.torz;
      double tjx = -cj * cf.torx, tjy = -cj * cf.tory, tjz = -cj * cf.torz;
      if (pc.rolling > 0.0) {
        double rt[3];
        rolling_torque(pc.rolling,
                       cf.kn,
                       delta,
                       ri * rj / radsum,
                       nx,
                       ny,
                       nz,
                       wxi - a.wx[j],
                       wyi - a.wy[j],
                       wzi - a.wz[j],
                       rt);
        tix -= rt[0];
        tiy -= rt[1];
        tiz -= rt[2];
        tjx += rt[0];
        tjy += rt[1];
        tjz += rt[2];
      }
      fxi += cf.fx;
      fyi += cf.fy;
      fzi += cf.fz;
      txi += tix;
      tyi += tiy;
      tzi += tiz;
      double* bj = B + 6 * j;
      bj[0] -= cf.fx;
      bj[1] -= cf.fy;
      bj[2] -= cf.fz;
      bj[3] += tjx;
      bj[4] += tjy;
      bj[5] += tjz;
      if constexpr (Record) {
        a.pair_force[3 * k] = cf.fx;
        a.pair_force[3 * k + 1] = cf.fy;
        a.pair_force[3 * k + 2] = cf.fz;
        a.pair_periodic[k] = wrapped;
        ++tally.contacts;
        tally.walls[3 * kWallCount] = std::max(tally.walls[3 * kWallCount], delta);
      }
    }
    for (std::size_t k = a.wall_offset[i]; k < a.wall_offset[i + 1]; ++k) {
      const int w = a.wall_id[k];
      const Plane& p = a.planes[w];
      const double pos = p.axis == 0 ? xi : (p.axis == 1 ? yi : zi);
      const double dist = p.sign * (pos - a.wall_pos[w]);
      double* sh = a.wall_shear + 3 * k;
      if (dist >= ri) {
        if (sh[0] != 0.0 || sh[1] != 0.0 || sh[2] != 0.0) sh[0] = sh[1] = sh[2] = 0.0;
        continue;
      }
      const double delta = ri - dist;
      const double nx = p.axis == 0 ? p.sign : 0.0;
      const double ny = p.axis == 1 ? p.sign : 0.0;
      const double nz = p.axis == 2 ? p.sign : 0.0;
      const double ci = ri - 0.5 * delta;
      const PairConstants& pc = a.wall_table[a.species[i]];
      const ContactForce cf = hertz_mindlin(pc,
                                            nx,
                                            ny,
                                            nz,
                                            delta,
                                            vxi,
                                            vyi,
                                            vzi - a.wall_vz,
                                            ci * wxi,
                                            ci * wyi,
                                            ci * wzi,
                                            ri,
                                            mi,
                                            sh,
                                            dt);
      double tix = -ci * cf.torx, tiy = -ci * cf.tory, tiz = -ci * cf.torz;
      if (pc.rolling > 0.0) {
        double rt[3];
        rolling_torque(pc.rolling, cf.kn, delta, ci, nx, ny, nz, wxi, wyi, wzi, rt);
        tix -= rt[0];
        tiy -= rt[1];
        tiz -= rt[2];
      }
      fxi += cf.fx;
      fyi += cf.fy;
      fzi += cf.fz;
      txi += tix;
      tyi += tiy;
      tzi += tiz;
      if constexpr (Record) {
        a.wall_force[3 * k] = cf.fx;
        a.wall_force[3 * k + 1] = cf.fy;
        a.wall_force[3 * k + 2] = cf.fz;
        tally.walls[3 * static_cast<std::size_t>(w)] -= cf.fx;
        tally.walls[3 * static_cast<std::size_t>(w) + 1] -= cf.fy;
        tally.walls[3 * static_cast<std::size_t>(w) + 2] -= cf.fz;
        tally.walls[3 * kWallCount] = std::max(tally.walls[3 * kWallCount], delta);
        ++tally.wall_contacts;
      }
    }
    double* bi = B + 6 * i;
    bi[0] += fxi;
    bi[1] += fyi;
    bi[2] += fzi;
    bi[3] += txi;
    bi[4] += tyi;
    bi[5] += tzi;
  }
}

// The builds of the contact loop. The library targets plain x86-64; where the CPU has AVX2 and
// FMA (checked once, when the engine is made) the loop runs compiled for them: three-operand
// VEX code and fused multiply-adds. The fused products round once instead of twice, so that
// build's results differ from the portable one's in the last bits (docs/generator.md).
template <bool Record>
void contact_block_portable(
    const ContactArgs& a, std::size_t i_lo, std::size_t i_hi, double* B, ContactTally& t) {
  contact_block<Record>(a, i_lo, i_hi, B, t);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define FINGERING_DEM_AVX2 1
template <bool Record>
__attribute__((target("avx2"))) void contact_block_avx2(
    const ContactArgs& a, std::size_t i_lo, std::size_t i_hi, double* B, ContactTally& t) {
  contact_block<Record>(a, i_lo, i_hi, B, t);
}
template <bool Record>
__attribute__((target("avx2,fma"))) void contact_block_avx2_fma(
    const ContactArgs& a, std::size_t i_lo, std::size_t i_hi, double* B, ContactTally& t) {
  contact_block<Record>(a, i_lo, i_hi, B, t);
}
#endif

}  // namespace

ContactIsa resolve_contact_isa(ContactIsa wanted) {
#ifdef FINGERING_DEM_AVX2
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") != 0;
  const bool fma = avx2 && __builtin_cpu_supports("fma") != 0;
  switch (wanted) {
    case ContactIsa::kAuto:
      return fma ? ContactIsa::kAvx2Fma : ContactIsa::kPortable;
    case ContactIsa::kAvx2:
      return avx2 ? wanted : ContactIsa::kPortable;
    case ContactIsa::kAvx2Fma:
      return fma ? wanted : ContactIsa::kPortable;
    case ContactIsa::kPortable:
      break;
  }
  return ContactIsa::kPortable;
#else
  (void)wanted;
  return ContactIsa::kPortable;
#endif
}

template <bool Record, bool Kick>
void Engine::compute_forces() {
  const std::size_t n = s_.size();
  const double dt = params_.dt;
  const double t = time();
  const ContainerGeometry& g = box_.geometry();
  double wall_pos[kWallCount] = {0, 0, 0, 0, 0, 0};
  for (int w : box_.walls()) wall_pos[w] = box_.position(w, t);
  Plane planes[kWallCount];
  for (int w = 0; w < kWallCount; ++w) planes[w] = box_.plane(w);
  const std::size_t* poff = lists_.pair_offset.data();
  const std::uint32_t* pj = lists_.pair_j.data();
  if constexpr (Record) {
    pair_force_.assign(3 * lists_.pairs(), 0.0);
    pair_periodic_.assign(lists_.pairs(), 0);
    wall_force_entry_.assign(3 * lists_.wall_id.size(), 0.0);
  }
  const ContactArgs args{s_.x.data(),
                         s_.y.data(),
                         s_.z.data(),
                         s_.vx.data(),
                         s_.vy.data(),
                         s_.vz.data(),
                         s_.wx.data(),
                         s_.wy.data(),
                         s_.wz.data(),
                         s_.radius.data(),
                         s_.mass.data(),
                         s_.species.data(),
                         poff,
                         pj,
                         lists_.pair_shear.data(),
                         lists_.wall_offset.data(),
                         lists_.wall_id.data(),
                         lists_.wall_shear.data(),
                         pair_table_.data(),
                         wall_table_.data(),
                         params_.species.size(),
                         planes,
                         wall_pos,
                         box_.velocity(t),
                         g.periodic_x,
                         g.width,
                         0.5 * g.width,
                         dt,
                         pair_force_.data(),
                         pair_periodic_.data(),
                         wall_force_entry_.data()};
  using Block = void (*)(const ContactArgs&, std::size_t, std::size_t, double*, ContactTally&);
  Block block = &contact_block_portable<Record>;
#ifdef FINGERING_DEM_AVX2
  if (isa_ == ContactIsa::kAvx2) block = &contact_block_avx2<Record>;
  if (isa_ == ContactIsa::kAvx2Fma) block = &contact_block_avx2_fma<Record>;
#endif
  const double* M = s_.mass.data();
  const double* VX = s_.vx.data();
  const double* VY = s_.vy.data();
  const double* VZ = s_.vz.data();

  // Work per particle ~ its list length plus a fixed part: thread blocks of equal work (a bed
  // indexed bottom to top has fewer pairs per particle near its surface). The blocks depend on
  // the lists only, so they are the same in a resumed run.
  constexpr std::size_t kParticleWeight = 2;  // fixed cost of a particle in units of list entries
  const std::size_t total_work = poff[n] + kParticleWeight * n;
  auto block_start = [&](std::size_t q, std::size_t nt) {
    if (q >= nt) return n;
    const std::size_t target = total_work / nt * q;
    std::size_t lo = 0, hi = n;
    while (lo < hi) {  // first i with work(i) >= target
      const std::size_t mid = (lo + hi) / 2;
      if (poff[mid] + kParticleWeight * mid < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };

#pragma omp parallel num_threads(threads_) if (parallel())
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t i_lo = block_start(tid, nt), i_hi = block_start(tid + 1, nt);
    block_[tid] = i_lo;
    // Half lists (j > i): this thread adds forces only to particles in [i_lo, reach).
    std::size_t reach = i_hi;
    for (std::size_t i = i_lo; i < i_hi; ++i)
      if (poff[i + 1] > poff[i]) reach = std::max<std::size_t>(reach, pj[poff[i + 1] - 1] + 1);
    reach_[tid] = reach;
    std::vector<double>& bv = buf_[tid];
    if (bv.size() != 6 * n) bv.resize(6 * n);
    std::fill(bv.begin() + static_cast<std::ptrdiff_t>(6 * i_lo),
              bv.begin() + static_cast<std::ptrdiff_t>(6 * reach),
              0.0);
    ContactTally tally;
    block(args, i_lo, i_hi, bv.data(), tally);
    if constexpr (Record) {
      thread_walls_[tid] = tally.walls;
      thread_counts_[tid] = {tally.contacts, tally.wall_contacts};
    }
    // Sum the thread buffers in thread order (deterministic for a given thread count); thread q
    // touched only [block q, reach q).
    const double g_acc = params_.gravity;
    const double* EF = ext_force_.empty() ? nullptr : ext_force_.data();
    const double* ED = ext_damping_.data();
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double f[6] = {0, 0, 0, 0, 0, 0};
      for (std::size_t q = 0; q < nt && block_[q] <= i; ++q) {
        if (i >= reach_[q]) continue;
        const double* b = buf_[q].data() + 6 * i;
        for (int c = 0; c < 6; ++c) f[c] += b[c];
      }
      s_.fx[i] = f[0];
      s_.fy[i] = f[1];
      s_.fz[i] = f[2] - M[i] * g_acc;
      s_.tx[i] = f[3];
      s_.ty[i] = f[4];
      s_.tz[i] = f[5];
      if (EF != nullptr) {  // the gas (set_external_force), with the half-step velocity
        s_.fx[i] += EF[3 * i] - ED[i] * VX[i];
        s_.fy[i] += EF[3 * i + 1] - ED[i] * VY[i];
        s_.fz[i] += EF[3 * i + 2] - ED[i] * VZ[i];
      }
      if constexpr (Kick) verlet_second_half(s_, i, dt);
    }
  }
  if constexpr (Record) {
    recorded_ = true;
    diag_ = Diagnostics{};
    for (std::size_t q = 0; q < thread_walls_.size(); ++q) {
      for (int w = 0; w < kWallCount; ++w)
        for (int c = 0; c < 3; ++c)
          diag_.wall_force[static_cast<std::size_t>(w)][static_cast<std::size_t>(c)] +=
              thread_walls_[q][static_cast<std::size_t>(3 * w + c)];
      diag_.max_overlap = std::max(diag_.max_overlap, thread_walls_[q][3 * kWallCount]);
      diag_.contacts += thread_counts_[q][0];
      diag_.wall_contacts += thread_counts_[q][1];
      thread_walls_[q] = {};
      thread_counts_[q] = {0, 0};
    }
  }
}

template void Engine::compute_forces<true, false>();
template void Engine::compute_forces<true, true>();
template void Engine::compute_forces<false, true>();

double Engine::kinetic_energy() const {
  double ke = 0.0;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const double v2 = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i];
    const double w2 = s_.wx[i] * s_.wx[i] + s_.wy[i] * s_.wy[i] + s_.wz[i] * s_.wz[i];
    ke += 0.5 * s_.mass[i] * v2 + 0.5 * w2 / s_.inv_inertia[i];
  }
  return ke;
}

Diagnostics Engine::diagnostics() const {
  Diagnostics d = diag_;
  d.kinetic_energy = kinetic_energy();
  return d;
}

double Engine::potential_energy() const {
  // U = (8/15) E* sqrt(R*) delta^(5/2) per contact (integral of k_n delta), plus m g z.
  const ContainerGeometry& g = box_.geometry();
  const std::size_t ns = params_.species.size();
  const double t = time();
  double u = 0.0;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    u += s_.mass[i] * params_.gravity * s_.z[i];
    for (std::size_t k = lists_.pair_offset[i]; k < lists_.pair_offset[i + 1]; ++k) {
      const std::uint32_t j = lists_.pair_j[k];
      double dx = s_.x[i] - s_.x[j];
      if (g.periodic_x) dx -= g.width * std::round(dx / g.width);
      const double dy = s_.y[i] - s_.y[j], dz = s_.z[i] - s_.z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double delta = s_.radius[i] + s_.radius[j] - r;
      if (delta <= 0.0) continue;
      const double reff = s_.radius[i] * s_.radius[j] / (s_.radius[i] + s_.radius[j]);
      const double es = pair_table_[s_.species[i] * ns + s_.species[j]].e_star;
      u += 8.0 / 15.0 * es * std::sqrt(reff) * std::pow(delta, 2.5);
    }
    for (std::size_t k = lists_.wall_offset[i]; k < lists_.wall_offset[i + 1]; ++k) {
      const int w = lists_.wall_id[k];
      const Plane& p = box_.plane(w);
      const double pos = p.axis == 0 ? s_.x[i] : (p.axis == 1 ? s_.y[i] : s_.z[i]);
      const double delta = s_.radius[i] - p.sign * (pos - box_.position(w, t));
      if (delta <= 0.0) continue;
      u += 8.0 / 15.0 * wall_table_[s_.species[i]].e_star * std::sqrt(s_.radius[i]) *
           std::pow(delta, 2.5);
    }
  }
  return u;
}

particles::Snapshot Engine::snapshot() const {
  particles::Snapshot out;
  const std::size_t n = s_.size();
  const ContainerGeometry& g = box_.geometry();
  const double off = box_.offset(time());
  out.step = step_;
  out.time_s = time();
  out.time_known = true;
  out.box.lo = Eigen::Vector3d(g.x0, g.y0, g.z0 + off);
  out.box.hi = Eigen::Vector3d(g.x0 + g.width, g.y0 + g.depth, g.z0 + g.height + off);
  out.box.periodic = {g.periodic_x, false, false};
  out.source = "fingering simulate, step " + std::to_string(step_);
  out.id = s_.id;
  out.type.resize(n);
  out.position_m.resize(n);
  out.velocity_m_per_s.resize(n);
  out.omega_rad_per_s.resize(n);
  out.force_n.resize(n);
  out.radius_m = s_.radius;
  out.mass_kg = s_.mass;
  out.density_kg_per_m3.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.type[i] = params_.species[s_.species[i]].type;
    out.position_m[i] = Eigen::Vector3d(s_.x[i], s_.y[i], s_.z[i]);
    out.velocity_m_per_s[i] = Eigen::Vector3d(s_.vx[i], s_.vy[i], s_.vz[i]);
    out.omega_rad_per_s[i] = Eigen::Vector3d(s_.wx[i], s_.wy[i], s_.wz[i]);
    out.force_n[i] = Eigen::Vector3d(s_.fx[i], s_.fy[i], s_.fz[i]);
    out.density_kg_per_m3[i] =
        s_.mass[i] / (4.0 / 3.0 * std::numbers::pi * s_.radius[i] * s_.radius[i] * s_.radius[i]);
  }
  out.columns = {"id",
                 "type",
                 "x",
                 "y",
                 "z",
                 "vx",
                 "vy",
                 "vz",
                 "fx",
                 "fy",
                 "fz",
                 "radius",
                 "mass",
                 "density",
                 "omegax",
                 "omegay",
                 "omegaz"};
  return out;
}

particles::Contacts Engine::contacts() const {
  FINGERING_ASSERT(recorded_ && pair_force_.size() == 3 * lists_.pairs(),
                   "contacts() needs a record step with the current lists");
  particles::Contacts c;
  c.step = step_;
  c.source = "fingering simulate, step " + std::to_string(step_);
  const ContainerGeometry& g = box_.geometry();
  const double t = time();
  const double off = box_.offset(t);
  c.box.lo = Eigen::Vector3d(g.x0, g.y0, g.z0 + off);
  c.box.hi = Eigen::Vector3d(g.x0 + g.width, g.y0 + g.depth, g.z0 + g.height + off);
  c.box.periodic = {g.periodic_x, false, false};
  auto add = [&](std::int64_t a,
                 std::int64_t b,
                 const Eigen::Vector3d& f,
                 const Eigen::Vector3d& cp,
                 const Eigen::Vector3d& pi,
                 const Eigen::Vector3d& pjv,
                 std::uint8_t per,
                 int mesh) {
    c.id_i.push_back(a);
    c.id_j.push_back(b);
    c.force_on_i_n.push_back(f);
    c.contact_point_m.push_back(cp);
    c.position_i_m.push_back(pi);
    c.position_j_m.push_back(pjv);
    c.periodic.push_back(per);
    c.wall_mesh_id.push_back(mesh);
  };
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const Eigen::Vector3d xi(s_.x[i], s_.y[i], s_.z[i]);
    for (std::size_t k = lists_.pair_offset[i]; k < lists_.pair_offset[i + 1]; ++k) {
      const std::uint32_t j = lists_.pair_j[k];
      Eigen::Vector3d d = xi - Eigen::Vector3d(s_.x[j], s_.y[j], s_.z[j]);
      if (pair_periodic_[k]) d.x() -= g.width * std::round(d.x() / g.width);
      const double r = d.norm();
      const double delta = s_.radius[i] + s_.radius[j] - r;
      if (delta <= 0.0) continue;
      const Eigen::Vector3d nrm = d / r;
      add(s_.id[i],
          s_.id[j],
          Eigen::Vector3d(pair_force_[3 * k], pair_force_[3 * k + 1], pair_force_[3 * k + 2]),
          xi - (s_.radius[i] - 0.5 * delta) * nrm,
          xi,
          Eigen::Vector3d(s_.x[j], s_.y[j], s_.z[j]),
          pair_periodic_[k],
          -1);
    }
    for (std::size_t k = lists_.wall_offset[i]; k < lists_.wall_offset[i + 1]; ++k) {
      const int w = lists_.wall_id[k];
      const Plane& p = box_.plane(w);
      const double pos = p.axis == 0 ? s_.x[i] : (p.axis == 1 ? s_.y[i] : s_.z[i]);
      const double dist = p.sign * (pos - box_.position(w, t));
      if (dist >= s_.radius[i]) continue;
      Eigen::Vector3d cp = xi;
      cp[p.axis] = box_.position(w, t);
      add(s_.id[i],
          particles::Contacts::kWallId,
          Eigen::Vector3d(
              wall_force_entry_[3 * k], wall_force_entry_[3 * k + 1], wall_force_entry_[3 * k + 2]),
          cp,
          xi,
          cp,
          0,
          w);
    }
  }
  return c;
}

}  // namespace fingering::dem
