// The body of one vector contact loop (contact_simd.cpp), included once per instruction set
// inside that set's `#pragma GCC target` region and namespace, where S is the lane type.
// Not a header: it must be compiled whole for its target (a template shared by the two
// targets would be compiled for one of them only).

/// Pass 2: the contact law (hertz_mindlin in contact_law.hpp, operation for operation) of the
/// compacted contacts [c0, c0 + W).
[[gnu::always_inline]] inline void contact_lanes(const ContactArgs& a,
                                                 const double* const* d,
                                                 double* const* out,
                                                 const std::int32_t* const* n,
                                                 std::size_t c0,
                                                 std::size_t valid) {
  using V = S::V;
  const std::int32_t* I = n[kI] + c0;
  const std::int32_t* J = n[kJ] + c0;
  const std::int32_t* K = n[kK3] + c0;
  const V dx = S::load(d[kDx] + c0), dy = S::load(d[kDy] + c0), dz = S::load(d[kDz] + c0);
  const V rsq = S::load(d[kRsq] + c0);
  const V ri = S::gather(a.radius, I), rj = S::gather(a.radius, J);
  const V mi = S::gather(a.mass, I), mj = S::gather(a.mass, J);
  const V r = S::sqrt(rsq);
  const V rinv = S::set1(1.0) / r;
  const V nx = dx * rinv, ny = dy * rinv, nz = dz * rinv;
  const V radsum = ri + rj;
  const V delta = radsum - r;
  const V half = S::set1(0.5);
  const V ci = ri - half * delta, cj = rj - half * delta;
  const V vrx = S::gather(a.vx, I) - S::gather(a.vx, J);
  const V vry = S::gather(a.vy, I) - S::gather(a.vy, J);
  const V vrz = S::gather(a.vz, I) - S::gather(a.vz, J);
  const V wrx = ci * S::gather(a.wx, I) + cj * S::gather(a.wx, J);
  const V wry = ci * S::gather(a.wy, I) + cj * S::gather(a.wy, J);
  const V wrz = ci * S::gather(a.wz, I) + cj * S::gather(a.wz, J);
  const V reff = ri * rj / radsum;
  const V meff = mi * mj / (mi + mj);
  // One normal-force floor for every pair (EngineParams::limit_force): no gather needed.
  const V fn_floor = S::set1(a.pair_table[0].fn_floor);
  V knf, ktf, gnf, gtf, fric;
  if (a.uniform_pairs) {
    const PairConstants& pc = a.pair_table[0];
    knf = S::set1(pc.kn_factor);
    ktf = S::set1(pc.kt_factor);
    gnf = S::set1(pc.gn_factor);
    gtf = S::set1(pc.gt_factor);
    fric = S::set1(pc.friction);
  } else {
    const std::int32_t* P = n[kPc] + c0;
    const double* t = reinterpret_cast<const double*>(a.pair_table);
    constexpr std::size_t f = sizeof(double);
    knf = S::gather(t + offsetof(PairConstants, kn_factor) / f, P);
    ktf = S::gather(t + offsetof(PairConstants, kt_factor) / f, P);
    gnf = S::gather(t + offsetof(PairConstants, gn_factor) / f, P);
    gtf = S::gather(t + offsetof(PairConstants, gt_factor) / f, P);
    fric = S::gather(t + offsetof(PairConstants, friction) / f, P);
  }
  const V sqrtval = S::sqrt(reff * delta);
  const V sqrt_sm = S::sqrt(sqrtval * meff);
  const V kn = knf * sqrtval;
  const V kt = ktf * sqrtval;
  const V gamman = gnf * sqrt_sm;
  const V gammat = gtf * sqrt_sm;
  const V vn = vrx * nx + vry * ny + vrz * nz;
  V fn = kn * delta - gamman * vn;
  fn = fn < fn_floor ? fn_floor : fn;
  const V vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
  const V vtrx = vtx - (nz * wry - ny * wrz);
  const V vtry = vty - (nx * wrz - nz * wrx);
  const V vtrz = vtz - (ny * wrx - nx * wry);
  const V dt = S::set1(a.dt);
  V sx = S::gather(a.pair_shear, K) + vtrx * dt;
  V sy = S::gather(a.pair_shear + 1, K) + vtry * dt;
  V sz = S::gather(a.pair_shear + 2, K) + vtrz * dt;
  const V rsht = sx * nx + sy * ny + sz * nz;
  sx = sx - rsht * nx;
  sy = sy - rsht * ny;
  sz = sz - rsht * nz;
  const V shr2 = sx * sx + sy * sy + sz * sz;
  const V nkt = -kt;
  V ftx = nkt * sx, fty = nkt * sy, ftz = nkt * sz;
  const V ftf = fric * S::abs(fn);
  const auto slide = kt * kt * shr2 > ftf * ftf;
  // Sticking lanes may divide by zero here; their ratio is not used.
  const V ratio = ftf / (kt * S::sqrt(shr2));
  ftx = slide ? ftx * ratio : ftx - gammat * vtrx;
  fty = slide ? fty * ratio : fty - gammat * vtry;
  ftz = slide ? ftz * ratio : ftz - gammat * vtrz;
  sx = slide ? sx * ratio : sx;
  sy = slide ? sy * ratio : sy;
  sz = slide ? sz * ratio : sz;
  for (std::size_t l = 0; l < valid; ++l) {
    double* sh = a.pair_shear + K[l];
    sh[0] = sx[l];
    sh[1] = sy[l];
    sh[2] = sz[l];
  }
  S::store(out[kFx] + c0, fn * nx + ftx);
  S::store(out[kFy] + c0, fn * ny + fty);
  S::store(out[kFz] + c0, fn * nz + ftz);
  const V torx = ny * ftz - nz * fty;
  const V tory = nz * ftx - nx * ftz;
  const V torz = nx * fty - ny * ftx;
  const V nci = -ci, ncj = -cj;
  S::store(out[kTix] + c0, nci * torx);
  S::store(out[kTiy] + c0, nci * tory);
  S::store(out[kTiz] + c0, nci * torz);
  S::store(out[kTjx] + c0, ncj * torx);
  S::store(out[kTjy] + c0, ncj * tory);
  S::store(out[kTjz] + c0, ncj * torz);
  S::store(out[kDelta] + c0, delta);
}

template <bool Record>
void vector_block(const ContactArgs& a,
                  std::size_t i_lo,
                  std::size_t i_hi,
                  double* B,
                  ContactTally& tally,
                  const ContactScratch& scratch) {
  constexpr std::size_t W = S::kLanes;
  const std::size_t stride = scratch.capacity + 8;
  double* d[kScratchDoubles];
  for (std::size_t q = 0; q < kScratchDoubles; ++q) d[q] = scratch.d + q * stride;
  std::int32_t* n[kScratchInts];
  for (std::size_t q = 0; q < kScratchInts; ++q) n[q] = scratch.n + q * stride;
  std::size_t i = i_lo;
  while (i < i_hi) {
    const std::size_t i0 = i;
    std::size_t m = 0;
    // Pass 1: separations; touching entries compacted without a branch (separations()).
    for (; i < i_hi; ++i) {
      const std::size_t k0 = a.pair_offset[i], k1 = a.pair_offset[i + 1];
      if (i > i0 && m + (k1 - k0) > scratch.capacity) break;
      m = separations(a, i, d, n, m);
    }
    // Pass 2: W contacts at a time; the last group padded with copies of the last contact
    // (computed, never written back).
    if (m > 0) {
      const std::size_t mv = (m + W - 1) / W * W;
      for (std::size_t c = m; c < mv; ++c) {
        for (std::size_t q = 0; q < kScratchInts; ++q) n[q][c] = n[q][m - 1];
        for (std::size_t q = kDx; q <= kRsq; ++q) d[q][c] = d[q][m - 1];
      }
      for (std::size_t c0 = 0; c0 < m; c0 += W) contact_lanes(a, d, d, n, c0, std::min(W, m - c0));
    }
    // Pass 3: per particle, in the scalar loop's order.
    std::size_t c = 0;
    for (std::size_t p = i0; p < i; ++p) {
      double acc[6] = {0, 0, 0, 0, 0, 0};
      for (; c < m && static_cast<std::size_t>(n[kI][c]) == p; ++c) {
        const double fx = d[kFx][c], fy = d[kFy][c], fz = d[kFz][c];
        acc[0] += fx;
        acc[1] += fy;
        acc[2] += fz;
        acc[3] += d[kTix][c];
        acc[4] += d[kTiy][c];
        acc[5] += d[kTiz][c];
        double* bj = B + 6 * static_cast<std::size_t>(n[kJ][c]);
        bj[0] -= fx;
        bj[1] -= fy;
        bj[2] -= fz;
        bj[3] += d[kTjx][c];
        bj[4] += d[kTjy][c];
        bj[5] += d[kTjz][c];
        if constexpr (Record) {
          const auto k3 = static_cast<std::size_t>(n[kK3][c]);
          a.pair_force[k3] = fx;
          a.pair_force[k3 + 1] = fy;
          a.pair_force[k3 + 2] = fz;
          a.pair_periodic[k3 / 3] = static_cast<std::uint8_t>(n[kWrap][c]);
          ++tally.contacts;
          tally.walls[3 * kWallCount] = std::max(tally.walls[3 * kWallCount], d[kDelta][c]);
        }
      }
      wall_contacts<Record>(a, p, acc, tally);
      double* bp = B + 6 * p;
      for (int q = 0; q < 6; ++q) bp[q] += acc[q];
    }
  }
}
