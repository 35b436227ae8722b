#pragma once
// The contact loop of Engine::compute_forces, private to lib/dem: what it reads and writes
// (ContactArgs), its per-thread sums (ContactTally), the scalar loop (contact_block, compiled
// by engine.cpp for plain x86-64, AVX2 and AVX2+FMA) and the entry points of the vector loops
// (contact_simd.cpp). The wall contacts of one particle are one helper shared by both, so that
// the vector loops sum each particle's forces in exactly the scalar order.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fingering/dem/contact_law.hpp"
#include "fingering/dem/walls.hpp"

namespace fingering::dem::detail {

/// Everything the contact loop reads or writes, gathered so that its builds share one body.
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
  bool uniform_pairs;  ///< every entry of pair_table equal (the vector loops broadcast it)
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

/// Scratch memory of one thread's vector loop (contact_simd.cpp says what it holds).
struct ContactScratch {
  double* d = nullptr;        ///< kScratchDoubles x (capacity + 8)
  std::int32_t* n = nullptr;  ///< kScratchInts x (capacity + 8)
  std::size_t capacity = 0;   ///< list entries of one batch, >= the longest list of the block
};
inline constexpr std::size_t kScratchDoubles = 14;
inline constexpr std::size_t kScratchInts = 5;
inline constexpr std::size_t kScratchBatch = 128;  ///< list entries per batch (fits L1)

using ContactBlockFn = void (*)(
    const ContactArgs&, std::size_t, std::size_t, double*, ContactTally&, const ContactScratch&);

/// The vector loops (lanes = 4: AVX2, 8: AVX-512F), or nullptr where not compiled in.
/// Both give bit for bit the portable scalar loop's results (no fused multiply-adds, the same
/// operations in the same order, each particle's sums in the same order).
ContactBlockFn vector_contact_block(int lanes, bool record);

/// The separation of particle i (at xi, yi, zi) from j and its square, x wrapped across a
/// periodic container (wrapped = 1 then). One helper for the scalar and the vector loops, so
/// that both round alike.
struct Separation {
  double dx, dy, dz, rsq;
  std::uint8_t wrapped;
};
[[gnu::always_inline]] inline Separation separation(
    const ContactArgs& a, double xi, double yi, double zi, std::uint32_t j) {
  double dx = xi - a.x[j];
  std::uint8_t wrapped = 0;
  if (a.periodic_x) {
    if (dx > a.half_width) {
      dx -= a.width;
      wrapped = 1;
    } else if (dx < -a.half_width) {
      dx += a.width;
      wrapped = 1;
    }
  }
  const double dy = yi - a.y[j], dz = zi - a.z[j];
  return {dx, dy, dz, dx * dx + dy * dy + dz * dz, wrapped};
}

/// Whether any of a spring's three doubles has a bit set (+0 is the only "unset").
[[gnu::always_inline]] inline bool any_bits(const double* sh) {
  std::uint64_t b[3];
  std::memcpy(b, sh, sizeof b);
  return (b[0] | b[1] | b[2]) != 0;
}

/// The wall contacts of particle i, added to its force and torque sums acc (in the scalar
/// loop's order: after its pair contacts).
template <bool Record>
[[gnu::always_inline]] inline void wall_contacts(const ContactArgs& a,
                                                 std::size_t i,
                                                 double acc[6],
                                                 ContactTally& tally) {
  const double xi = a.x[i], yi = a.y[i], zi = a.z[i];
  const double vxi = a.vx[i], vyi = a.vy[i], vzi = a.vz[i];
  const double wxi = a.wx[i], wyi = a.wy[i], wzi = a.wz[i];
  const double ri = a.radius[i], mi = a.mass[i];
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
                                          a.dt);
    double tix = -ci * cf.torx, tiy = -ci * cf.tory, tiz = -ci * cf.torz;
    if (pc.rolling > 0.0) {
      double rt[3];
      rolling_torque(pc.rolling, cf.kn, delta, ci, nx, ny, nz, wxi, wyi, wzi, rt);
      tix -= rt[0];
      tiy -= rt[1];
      tiz -= rt[2];
    }
    acc[0] += cf.fx;
    acc[1] += cf.fy;
    acc[2] += cf.fz;
    acc[3] += tix;
    acc[4] += tiy;
    acc[5] += tiz;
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
}

/// The scalar contact loop of one thread: pair and wall contacts of particles [i_lo, i_hi),
/// forces and torques accumulated into B (6 per particle). Always inlined into its builds
/// (engine.cpp). The arrays are read through `a` rather than copied into 18 local pointers,
/// which GCC kept in registers for the whole loop and so spilled more (callgrind: 0.6 % more
/// instructions).
template <bool Record>
[[gnu::always_inline]] inline void contact_block(
    const ContactArgs& a, std::size_t i_lo, std::size_t i_hi, double* B, ContactTally& tally) {
  const double dt = a.dt;
  for (std::size_t i = i_lo; i < i_hi; ++i) {
    const double xi = a.x[i], yi = a.y[i], zi = a.z[i];
    const double vxi = a.vx[i], vyi = a.vy[i], vzi = a.vz[i];
    const double wxi = a.wx[i], wyi = a.wy[i], wzi = a.wz[i];
    const double ri = a.radius[i], mi = a.mass[i];
    const PairConstants* prow = a.pair_table + a.species[i] * a.species_count;
    double acc[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t k = a.pair_offset[i]; k < a.pair_offset[i + 1]; ++k) {
      const std::uint32_t j = a.pair_j[k];
      const Separation sep = separation(a, xi, yi, zi, j);
      const double dx = sep.dx, dy = sep.dy, dz = sep.dz, rsq = sep.rsq;
      const std::uint8_t wrapped = sep.wrapped;
      const double rj = a.radius[j];
      const double radsum = ri + rj;
      double* sh = a.pair_shear + 3 * k;
      if (rsq >= radsum * radsum) {
        // Contact lost: history gone (LIGGGHTS surfacesClose). Written only when set, so that
        // the many near-but-apart pairs leave their cache lines clean; "set" is any bit (a -0
        // too), so that the result is the vector loops' unconditional +0.
        if (any_bits(sh)) sh[0] = sh[1] = sh[2] = 0.0;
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
      acc[0] += cf.fx;
      acc[1] += cf.fy;
      acc[2] += cf.fz;
      acc[3] += tix;
      acc[4] += tiy;
      acc[5] += tiz;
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
    wall_contacts<Record>(a, i, acc, tally);
    double* bi = B + 6 * i;
    for (int c = 0; c < 6; ++c) bi[c] += acc[c];
  }
}

}  // namespace fingering::dem::detail
