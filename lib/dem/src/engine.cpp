#include "fingering/dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "contact_loop.hpp"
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
  for (const auto& v : scratch_d_) b += v.capacity() * sizeof(double);
  for (const auto& v : scratch_n_) b += v.capacity() * sizeof(std::int32_t);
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

using detail::contact_block;
using detail::ContactArgs;
using detail::ContactTally;

// The builds of the contact loop. The library targets plain x86-64; where the CPU has AVX2 and
// FMA (checked once, when the engine is made) the loop runs compiled for them: three-operand
// VEX code and fused multiply-adds. The fused products round once instead of twice, so that
// build's results differ from the portable one's in the last bits (docs/generator.md).
template <bool Record>
void contact_block_portable(const ContactArgs& a,
                            std::size_t i_lo,
                            std::size_t i_hi,
                            double* B,
                            ContactTally& t,
                            const detail::ContactScratch&) {
  contact_block<Record>(a, i_lo, i_hi, B, t);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define FINGERING_DEM_AVX2 1
template <bool Record>
__attribute__((target("avx2"))) void contact_block_avx2(const ContactArgs& a,
                                                        std::size_t i_lo,
                                                        std::size_t i_hi,
                                                        double* B,
                                                        ContactTally& t,
                                                        const detail::ContactScratch&) {
  contact_block<Record>(a, i_lo, i_hi, B, t);
}
template <bool Record>
__attribute__((target("avx2,fma"))) void contact_block_avx2_fma(const ContactArgs& a,
                                                                std::size_t i_lo,
                                                                std::size_t i_hi,
                                                                double* B,
                                                                ContactTally& t,
                                                                const detail::ContactScratch&) {
  contact_block<Record>(a, i_lo, i_hi, B, t);
}
#endif

}  // namespace

const char* contact_isa_name(ContactIsa isa) {
  switch (isa) {
    case ContactIsa::kAuto:
      return "auto";
    case ContactIsa::kPortable:
      return "portable";
    case ContactIsa::kAvx2:
      return "avx2";
    case ContactIsa::kAvx2Fma:
      return "avx2fma";
    case ContactIsa::kAvx2x4:
      return "avx2x4";
    case ContactIsa::kAvx512x8:
      return "avx512x8";
  }
  return "?";
}

ContactIsa resolve_contact_isa(ContactIsa wanted) {
#ifdef FINGERING_DEM_AVX2
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") != 0;
  const bool fma = avx2 && __builtin_cpu_supports("fma") != 0;
  const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") != 0;
  const bool x4 = avx2 && detail::vector_contact_block(4, false) != nullptr;
  const bool x8 = avx512 && detail::vector_contact_block(8, false) != nullptr;
  switch (wanted) {
    case ContactIsa::kAuto:
      return x8 ? ContactIsa::kAvx512x8 : (x4 ? ContactIsa::kAvx2x4 : ContactIsa::kPortable);
    case ContactIsa::kAvx2:
      return avx2 ? wanted : ContactIsa::kPortable;
    case ContactIsa::kAvx2Fma:
      return fma ? wanted : ContactIsa::kPortable;
    case ContactIsa::kAvx512x8:
      if (x8) return wanted;
      [[fallthrough]];
    case ContactIsa::kAvx2x4:
      return x4 ? ContactIsa::kAvx2x4 : ContactIsa::kPortable;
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
                         uniform_pairs_,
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
  using Block = detail::ContactBlockFn;
  Block block = &contact_block_portable<Record>;
#ifdef FINGERING_DEM_AVX2
  if (isa_ == ContactIsa::kAvx2) block = &contact_block_avx2<Record>;
  if (isa_ == ContactIsa::kAvx2Fma) block = &contact_block_avx2_fma<Record>;
#endif
  // The vector loops' indices are 32-bit (beyond, the portable loop: the same results).
  const bool vector = 3 * lists_.pairs() < (std::size_t{1} << 31) &&
                      (isa_ == ContactIsa::kAvx2x4 || isa_ == ContactIsa::kAvx512x8);
  if (vector) block = detail::vector_contact_block(isa_ == ContactIsa::kAvx512x8 ? 8 : 4, Record);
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
    detail::ContactScratch scratch;
    if (vector) {
      std::size_t longest = 0;
      for (std::size_t i = i_lo; i < i_hi; ++i) longest = std::max(longest, poff[i + 1] - poff[i]);
      scratch.capacity = std::max(detail::kScratchBatch, longest);
      std::vector<double>& sd = scratch_d_[tid];
      std::vector<std::int32_t>& sn = scratch_n_[tid];
      sd.resize(std::max(sd.size(), detail::kScratchDoubles * (scratch.capacity + 8)));
      sn.resize(std::max(sn.size(), detail::kScratchInts * (scratch.capacity + 8)));
      scratch.d = sd.data();
      scratch.n = sn.data();
    }
    ContactTally tally;
    block(args, i_lo, i_hi, bv.data(), tally, scratch);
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
    // This thread's share of the particles; each is summed on its own, so any split gives the
    // same bits. The loops are split by buffer so that they vectorise.
    const std::size_t share = (n + nt - 1) / nt;
    const std::size_t lo = std::min(n, tid * share), hi = std::min(n, lo + share);
    double* __restrict F[6] = {
        s_.fx.data(), s_.fy.data(), s_.fz.data(), s_.tx.data(), s_.ty.data(), s_.tz.data()};
    for (double* f : F) std::fill(f + lo, f + hi, 0.0);
    for (std::size_t q = 0; q < nt; ++q) {
      const std::size_t b0 = std::max(lo, block_[q]), b1 = std::min(hi, reach_[q]);
      const double* __restrict b = buf_[q].data();
#pragma omp simd
      for (std::size_t i = b0; i < b1; ++i)
        for (int c = 0; c < 6; ++c) F[c][i] += b[6 * i + c];
    }
    double* __restrict fxs = F[0];
    double* __restrict fys = F[1];
    double* __restrict fzs = F[2];
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) fzs[i] -= M[i] * g_acc;
    if (EF != nullptr) {  // the gas (set_external_force), with the half-step velocity
#pragma omp simd
      for (std::size_t i = lo; i < hi; ++i) {
        fxs[i] += EF[3 * i] - ED[i] * VX[i];
        fys[i] += EF[3 * i + 1] - ED[i] * VY[i];
        fzs[i] += EF[3 * i + 2] - ED[i] * VZ[i];
      }
    }
    if constexpr (Kick) {
      // Second half-step of velocity Verlet (engine.hpp).
      double* __restrict vx = s_.vx.data();
      double* __restrict vy = s_.vy.data();
      double* __restrict vz = s_.vz.data();
      double* __restrict wx = s_.wx.data();
      double* __restrict wy = s_.wy.data();
      double* __restrict wz = s_.wz.data();
      const double* __restrict im = s_.inv_mass.data();
      const double* __restrict ii = s_.inv_inertia.data();
      const double h = 0.5 * dt;
#pragma omp simd
      for (std::size_t i = lo; i < hi; ++i) {
        const double a = h * im[i];
        vx[i] += a * fxs[i];
        vy[i] += a * fys[i];
        vz[i] += a * fzs[i];
        const double bb = h * ii[i];
        wx[i] += bb * F[3][i];
        wy[i] += bb * F[4][i];
        wz[i] += bb * F[5][i];
      }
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
