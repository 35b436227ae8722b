// The vector contact loops: the pair contacts of a batch of particles evaluated 4 (AVX2) or 8
// (AVX-512F) at a time. Why: the scalar loop is bound by the latency of each contact's chain of
// square roots and divisions (about 80 cycles) and by the mispredicted "touching?" test, not by
// the instructions it issues; lanes run W contacts' chains at once. Three passes per batch
// of particles (at most kScratchBatch list entries):
//   1. scalar, branch-free: each list entry's separation; the touching ones are compacted
//      into the scratch arrays (the springs of pairs that came apart are cleared, as before);
//   2. vector: the contact law of W compacted contacts at a time (particle data gathered by
//      index), the springs written back, the forces and torques stored per contact;
//   3. scalar: each particle's sums, in the scalar loop's order (pairs in list order, then its
//      wall contacts), and the reactions on the partners.
// Every operation is the scalar loop's, in its order, with no fused multiply-add
// (-ffp-contract=off for this file): the results are bit for bit those of the portable loop
// (DemContactIsa tests). Rolling friction is not vectorised (the engine then runs the scalar
// loop). Compiled for GCC only (the fuzz build's clang gets the scalar loops).
#include <cstring>

#include "contact_loop.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FINGERING_DEM_SIMD 1
// GCC 12's AVX-512 headers start many intrinsics from _mm512_undefined_pd(), which
// -Wmaybe-uninitialized reports as uninitialised once inlined (a false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#endif

namespace fingering::dem::detail {

#ifdef FINGERING_DEM_SIMD
namespace {

// Scratch arrays (ContactScratch), each of capacity + 8 entries.
enum ScratchDouble : std::size_t {
  kDx,
  kDy,
  kDz,
  kRsq,
  kFx,
  kFy,
  kFz,
  kTix,
  kTiy,
  kTiz,
  kTjx,
  kTjy,
  kTjz,
  kDelta,
};
enum ScratchInt : std::size_t { kI, kJ, kK3, kPc, kWrap };
static_assert(kDelta + 1 == kScratchDoubles && kWrap + 1 == kScratchInts);

// A PairConstants field as a gather base: the table read as doubles, kPcStride per entry.
constexpr std::int32_t kPcStride = sizeof(PairConstants) / sizeof(double);
static_assert(sizeof(PairConstants) % sizeof(double) == 0);

/// Pass 1 for particle i (both vector loops): each list entry's separation, written at
/// slot m of the scratch arrays; m advances only for touching pairs, so the touching entries
/// end up compacted without a branch. Returns the new m.
[[gnu::always_inline]] inline std::size_t separations(
    const ContactArgs& a, std::size_t i, double* const* d, std::int32_t* const* n, std::size_t m) {
  const double xi = a.x[i], yi = a.y[i], zi = a.z[i], ri = a.radius[i];
  const std::int32_t pci = static_cast<std::int32_t>(a.species[i] * a.species_count);
  for (std::size_t k = a.pair_offset[i]; k < a.pair_offset[i + 1]; ++k) {
    const std::uint32_t j = a.pair_j[k];
    const Separation sep = separation(a, xi, yi, zi, j);
    const double rsq = sep.rsq;
    const double radsum = ri + a.radius[j];
    n[kI][m] = static_cast<std::int32_t>(i);
    n[kJ][m] = static_cast<std::int32_t>(j);
    n[kK3][m] = static_cast<std::int32_t>(3 * k);
    n[kPc][m] = (pci + a.species[j]) * kPcStride;
    n[kWrap][m] = sep.wrapped;
    d[kDx][m] = sep.dx;
    d[kDy][m] = sep.dy;
    d[kDz][m] = sep.dz;
    d[kRsq][m] = rsq;
    const bool apart = rsq >= radsum * radsum;
    // Contact lost: history gone (LIGGGHTS surfacesClose), cleared to +0 through a bit mask,
    // not a branch: whether a pair touches is close to random along the list, and the
    // mispredicted branch cost more than the whole vector contact law (docs/performance.md).
    // The scalar loop clears the same springs (any bit set), so the results agree.
    double* sh = a.pair_shear + 3 * k;
    const std::uint64_t keep = static_cast<std::uint64_t>(apart) - 1;  // 0 or all ones
    for (int q = 0; q < 3; ++q) {
      std::uint64_t bits;
      std::memcpy(&bits, sh + q, sizeof bits);
      bits &= keep;
      std::memcpy(sh + q, &bits, sizeof bits);
    }
    m += apart ? 0 : 1;
  }
  return m;
}

#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
struct S {
  static constexpr int kLanes = 4;
  typedef double V __attribute__((vector_size(32)));
  static V set1(double x) { return V{x, x, x, x}; }
  static V load(const double* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void store(double* p, V v) { std::memcpy(p, &v, sizeof v); }
  static V gather(const double* base, const std::int32_t* idx) {
    // The masked form: the plain one trips GCC 12's -Wmaybe-uninitialized in its header.
    return _mm256_mask_i32gather_pd(_mm256_setzero_pd(),
                                    base,
                                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx)),
                                    _mm256_castsi256_pd(_mm256_set1_epi64x(-1)),
                                    8);
  }
  static V sqrt(V v) { return _mm256_sqrt_pd(v); }
  static V abs(V v) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), v); }
};
#include "contact_lanes.inc"
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
namespace avx512 {
struct S {
  static constexpr int kLanes = 8;
  typedef double V __attribute__((vector_size(64)));
  static V set1(double x) { return V{x, x, x, x, x, x, x, x}; }
  static V load(const double* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void store(double* p, V v) { std::memcpy(p, &v, sizeof v); }
  static V gather(const double* base, const std::int32_t* idx) {
    return _mm512_mask_i32gather_pd(_mm512_setzero_pd(),
                                    __mmask8{0xff},
                                    _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx)),
                                    base,
                                    8);
  }
  static V sqrt(V v) { return _mm512_sqrt_pd(v); }
  static V abs(V v) { return _mm512_abs_pd(v); }
};
#include "contact_lanes.inc"
}  // namespace avx512
#pragma GCC pop_options

}  // namespace
#endif

ContactBlockFn vector_contact_block(int lanes, bool record) {
#ifdef FINGERING_DEM_SIMD
  if (lanes == 4) return record ? &avx2::vector_block<true> : &avx2::vector_block<false>;
  if (lanes == 8) return record ? &avx512::vector_block<true> : &avx512::vector_block<false>;
#else
  (void)lanes;
  (void)record;
#endif
  return nullptr;
}

}  // namespace fingering::dem::detail
