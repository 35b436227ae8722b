// The force evaluation of the engine (engine.hpp): the builds of the contact loop and the one
// that runs, the per-thread contact blocks, their deterministic sum, gravity, the external force
// and the second half-step of velocity Verlet.
#include <omp.h>

#include <algorithm>
#include <cstring>

#include "contact_loop.hpp"
#include "fingering/core/error.hpp"
#include "fingering/dem/engine.hpp"

namespace fingering::dem {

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
  const double t = time();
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
  const ContactArgs args = contact_args(planes, wall_pos, t);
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
#pragma omp barrier
    sum_forces<Kick>(tid, nt);
  }
  if constexpr (Record) reduce_diagnostics();
}

template <bool Kick>
void Engine::sum_forces(std::size_t tid, std::size_t nt) {
  const std::size_t n = s_.size();
  const double dt = params_.dt;
  const double* M = s_.mass.data();
  const double* VX = s_.vx.data();
  const double* VY = s_.vy.data();
  const double* VZ = s_.vz.data();
  const double g_acc = params_.gravity;
  const double* EF = ext_force_.empty() ? nullptr : ext_force_.data();
  const double* ED = ext_damping_.data();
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

void Engine::reduce_diagnostics() {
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

detail::ContactArgs Engine::contact_args(const Plane* planes, const double* wall_pos, double t) {
  const ContainerGeometry& g = box_.geometry();
  const double dt = params_.dt;
  const std::size_t* poff = lists_.pair_offset.data();
  const std::uint32_t* pj = lists_.pair_j.data();
  return ContactArgs{s_.x.data(),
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
}

template void Engine::compute_forces<true, false>();
template void Engine::compute_forces<true, true>();
template void Engine::compute_forces<false, true>();

}  // namespace fingering::dem
