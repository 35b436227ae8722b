// The kernel sums of coarse-graining: every particle's psi and every contact's branch integral
// added to the grid points within the kernel's support, on the threads' slabs of the grid. The
// loops are compiled once per (kernel, kept dimensions) and chosen by one table (kAccumulate).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "fingering/core/parallel.hpp"
#include "kernel_impl.hpp"
#include "prepared.hpp"

namespace fingering::coarsegrain::detail {

namespace {

/// Shifts by whole periods along wrapping grid axes that bring [xmin - R, xmax + R] onto the grid.
void image_shifts(const Layout& L,
                  const Eigen::Vector3d& xmin,
                  const Eigen::Vector3d& xmax,
                  double R,
                  std::vector<Eigen::Vector3d>& out) {
  out.clear();
  if (!L.any_wrap) {  // the common case: no periodic grid axis, one image (clipping comes later)
    out.emplace_back(Eigen::Vector3d::Zero());
    return;
  }
  std::array<std::array<double, 3>, 3> cand{};
  std::array<int, 3> count{};
  for (std::size_t a = 0; a < 3; ++a) {
    count[a] = 0;
    const int lo_k = L.wrap[a] ? -1 : 0;
    const int hi_k = L.wrap[a] ? 1 : 0;
    for (int kk = lo_k; kk <= hi_k; ++kk) {
      const double s = kk * L.period[a];
      int i0 = 0, i1 = 0;
      const auto ai = static_cast<Eigen::Index>(a);
      L.range(a, xmin[ai] + s, xmax[ai] + s, R, i0, i1);
      if (i0 <= i1) cand[a][static_cast<std::size_t>(count[a]++)] = s;
    }
  }
  for (int i = 0; i < count[0]; ++i)
    for (int j = 0; j < count[1]; ++j)
      for (int k = 0; k < count[2]; ++k) out.emplace_back(cand[0][i], cand[1][j], cand[2][k]);
}

/// Slab of the split axis a thread owns: [s0, s1).
struct Slab {
  std::size_t axis = 2;
  int s0 = 0;
  int s1 = 1;
};

template <KernelType K, int D>
class Worker {
 public:
  Worker(const KernelParams& k, const Layout& L, Slab slab) : k_(k), L_(L), slab_(slab) {}

  /// Calls f(index, psi) for every grid point of this slab within the support of a particle at r.
  template <class F>
  void for_points(const Eigen::Vector3d& r, F&& f) {
    image_shifts(L_, r, r, k_.R, shifts_);
    for (const Eigen::Vector3d& s : shifts_) {
      const Eigen::Vector3d q = r + s;
      std::array<int, 3> i0{}, i1{};
      for (std::size_t a = 0; a < 3; ++a) {
        const auto ai = static_cast<Eigen::Index>(a);
        L_.range(a, q[ai], q[ai], k_.R, i0[a], i1[a]);
      }
      if (!clip(i0, i1)) continue;
      for (std::size_t a = 0; a < 3; ++a) {
        auto& d2 = d2_[a];
        d2.resize(static_cast<std::size_t>(i1[a] - i0[a] + 1));
        for (int i = i0[a]; i <= i1[a]; ++i) {
          const double d = L_.grid[a] ? L_.coord(a, i) - q[static_cast<Eigen::Index>(a)] : 0.0;
          d2[static_cast<std::size_t>(i - i0[a])] = d * d;
        }
      }
      for (int iz = i0[2]; iz <= i1[2]; ++iz) {
        const double dz2 = d2_[2][static_cast<std::size_t>(iz - i0[2])];
        for (int iy = i0[1]; iy <= i1[1]; ++iy) {
          const double dyz2 = dz2 + d2_[1][static_cast<std::size_t>(iy - i0[1])];
          const std::size_t base = L_.g->index(0, iy, iz);
          for (int ix = i0[0]; ix <= i1[0]; ++ix) {
            const double psi =
                detail::reduced<K, D>(k_, dyz2 + d2_[0][static_cast<std::size_t>(ix - i0[0])]);
            if (psi != 0.0) f(base + static_cast<std::size_t>(ix), psi);
          }
        }
      }
    }
  }

  /// Calls f(index, integral) for every grid point of this slab near the segment r0 .. r0 + b.
  template <class F>
  void for_segment(const Eigen::Vector3d& r0, const Eigen::Vector3d& b, F&& f) {
    Eigen::Vector3d b_kept = Eigen::Vector3d::Zero();
    for (std::size_t a = 0; a < 3; ++a)
      if (L_.grid[a]) b_kept[static_cast<Eigen::Index>(a)] = b[static_cast<Eigen::Index>(a)];
    const detail::Segment seg = detail::make_segment(k_, b_kept);
    const Eigen::Vector3d r1 = r0 + b;
    const Eigen::Vector3d lo = r0.cwiseMin(r1);
    const Eigen::Vector3d hi = r0.cwiseMax(r1);
    image_shifts(L_, lo, hi, k_.R, shifts_);
    for (const Eigen::Vector3d& s : shifts_) {
      std::array<int, 3> i0{}, i1{};
      for (std::size_t a = 0; a < 3; ++a) {
        const auto ai = static_cast<Eigen::Index>(a);
        L_.range(a, lo[ai] + s[ai], hi[ai] + s[ai], k_.R, i0[a], i1[a]);
      }
      if (!clip(i0, i1)) continue;
      const Eigen::Vector3d q = r0 + s;
      // Offsets of the grid coordinates from the segment start, per axis (0 on averaged axes),
      // and their projections on the segment direction: the inner loop is then two fused
      // multiply-adds before the kernel.
      for (std::size_t a = 0; a < 3; ++a) {
        auto& pa = d2_[a];
        pa.resize(static_cast<std::size_t>(i1[a] - i0[a] + 1));
        for (int i = i0[a]; i <= i1[a]; ++i)
          pa[static_cast<std::size_t>(i - i0[a])] =
              L_.grid[a] ? L_.coord(a, i) - q[static_cast<Eigen::Index>(a)] : 0.0;
      }
      const double ex = seg.dir[0], ey = seg.dir[1], ez = seg.dir[2];
      for (int iz = i0[2]; iz <= i1[2]; ++iz) {
        const double pz = d2_[2][static_cast<std::size_t>(iz - i0[2])];
        for (int iy = i0[1]; iy <= i1[1]; ++iy) {
          const double py = d2_[1][static_cast<std::size_t>(iy - i0[1])];
          const double t_yz = py * ey + pz * ez;
          const double p2_yz = py * py + pz * pz;
          const std::size_t base = L_.g->index(0, iy, iz);
          const double* px = d2_[0].data() - i0[0];
          for (int ix = i0[0]; ix <= i1[0]; ++ix) {
            const double v =
                detail::segment_value<K, D>(k_, seg, p2_yz + px[ix] * px[ix], t_yz + px[ix] * ex);
            if (v != 0.0) f(base + static_cast<std::size_t>(ix), v);
          }
        }
      }
    }
  }

 private:
  bool clip(std::array<int, 3>& i0, std::array<int, 3>& i1) const {
    i0[slab_.axis] = std::max(i0[slab_.axis], slab_.s0);
    i1[slab_.axis] = std::min(i1[slab_.axis], slab_.s1 - 1);
    return i0[0] <= i1[0] && i0[1] <= i1[1] && i0[2] <= i1[2];
  }

  const KernelParams& k_;
  const Layout& L_;
  Slab slab_;
  std::vector<Eigen::Vector3d> shifts_;
  std::array<std::vector<double>, 3> d2_;
};

/// Runs fn(slab) for every slab, one thread per slab (core/parallel.hpp); rethrows the first
/// error. The slabs own disjoint grid points, so the sums do not depend on the thread count.
template <class Fn>
void run_slabs(const std::vector<Slab>& slabs, Fn&& fn) {
  parallel_for(slabs.size(), static_cast<unsigned>(slabs.size()), [&](std::size_t i, unsigned) {
    fn(slabs[i]);
  });
}

/// Splits the grid along its longest grid axis into up to `threads` slabs of similar work, from a
/// histogram of how many items touch each index along that axis.
std::vector<Slab> make_slabs(const Layout& L,
                             int threads,
                             const std::vector<Particle>& particles,
                             const std::vector<ContactItem>& contacts,
                             double R) {
  Slab whole;
  std::size_t axis = 3;
  for (std::size_t a = 0; a < 3; ++a)
    if (L.grid[a] && (axis == 3 || L.n[a] > L.n[axis])) axis = a;
  if (axis == 3) {
    whole.axis = 0;
    whole.s0 = 0;
    whole.s1 = 1;
    return {whole};
  }
  whole.axis = axis;
  whole.s0 = 0;
  whole.s1 = L.n[axis];
  const int parts = std::min(threads, L.n[axis]);
  if (parts <= 1) return {whole};

  const auto ai = static_cast<Eigen::Index>(axis);
  std::vector<double> diff(static_cast<std::size_t>(L.n[axis]) + 1, 0.0);
  auto add = [&](double lo, double hi, double weight) {
    int i0 = 0, i1 = 0;
    L.range(axis, lo, hi, R, i0, i1);
    if (i0 > i1) return;
    diff[static_cast<std::size_t>(i0)] += weight;
    diff[static_cast<std::size_t>(i1) + 1] -= weight;
  };
  for (const Particle& p : particles) add(p.r[ai], p.r[ai], 1.0);
  for (const ContactItem& c : contacts)
    add(std::min(c.r0[ai], c.r0[ai] + c.b[ai]), std::max(c.r0[ai], c.r0[ai] + c.b[ai]), 2.0);
  std::vector<double> cum(static_cast<std::size_t>(L.n[axis]) + 1, 0.0);
  double running = 0.0;
  for (int i = 0; i < L.n[axis]; ++i) {
    running += diff[static_cast<std::size_t>(i)];
    cum[static_cast<std::size_t>(i) + 1] = cum[static_cast<std::size_t>(i)] + running + 1e-9;
  }
  const double total = cum.back();
  std::vector<Slab> slabs;
  int start = 0;
  for (int t = 1; t <= parts; ++t) {
    int end = L.n[axis];
    if (t < parts) {
      const double target = total * t / parts;
      end = static_cast<int>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
      end = std::clamp(end, start + 1, L.n[axis] - (parts - t));
    }
    Slab s;
    s.axis = axis;
    s.s0 = start;
    s.s1 = end;
    slabs.push_back(s);
    start = end;
  }
  return slabs;
}

/// Multilinear interpolation of the CG velocity (momentum and density interpolated separately,
/// so empty neighbours do not pull it to zero) at r; v_self when no grid point sees any mass.
Eigen::Vector3d velocity_at(const Layout& L,
                            const Accum& acc,
                            const Eigen::Vector3d& r,
                            const Eigen::Vector3d& v_self) {
  std::array<int, 3> i0{};
  std::array<double, 3> t{};
  std::array<int, 3> two{1, 1, 1};
  for (std::size_t a = 0; a < 3; ++a) {
    if (!L.grid[a] || L.n[a] == 1) continue;
    const double f = (r[static_cast<Eigen::Index>(a)] - L.lo[a]) / L.h[a] - 0.5;
    const double fl = std::clamp(std::floor(f), 0.0, static_cast<double>(L.n[a] - 2));
    i0[a] = static_cast<int>(fl);
    t[a] = std::clamp(f - fl, 0.0, 1.0);
    two[a] = 2;
  }
  double rho = 0.0;
  Eigen::Vector3d j = Eigen::Vector3d::Zero();
  for (int cz = 0; cz < two[2]; ++cz)
    for (int cy = 0; cy < two[1]; ++cy)
      for (int cx = 0; cx < two[0]; ++cx) {
        const double w =
            (cx ? t[0] : 1.0 - t[0]) * (cy ? t[1] : 1.0 - t[1]) * (cz ? t[2] : 1.0 - t[2]);
        if (w == 0.0) continue;
        const std::size_t idx = L.g->index(i0[0] + cx, i0[1] + cy, i0[2] + cz);
        rho += w * acc.density[static_cast<Eigen::Index>(idx)];
        for (Eigen::Index a = 0; a < 3; ++a)
          j[a] += w * acc.momentum(static_cast<Eigen::Index>(idx), a);
      }
  if (!(rho > 0.0)) return v_self;
  return j / rho;
}

template <KernelType K, int D>
void accumulate_on(const Prepared& P,
                   const std::vector<Slab>& slabs,
                   KineticReference reference,
                   Accum& acc) {
  const KernelParams& k = P.k;
  const Layout& L = P.layout;
  const bool with_velocity = P.with_velocity;
  const bool field_point = reference == KineticReference::kFieldPoint;
  // Pass 1: density, solid fractions, momentum (and sum m v v psi for the field-point reference).
  run_slabs(slabs, [&](const Slab& slab) {
    Worker<K, D> worker(k, L, slab);
    for (const Particle& p : P.parts) {
      double* dens = acc.density.data();
      double* phi = acc.phi.data();
      double* phit = acc.phi_type[static_cast<std::size_t>(p.type_index)].data();
      worker.for_points(p.r, [&](std::size_t i, double psi) {
        dens[i] += p.m * psi;
        phi[i] += p.volume * psi;
        phit[i] += p.volume * psi;
        if (with_velocity) {
          const auto ii = static_cast<Eigen::Index>(i);
          for (Eigen::Index a = 0; a < 3; ++a) acc.momentum(ii, a) += p.m * p.v[a] * psi;
          if (field_point)
            for (Eigen::Index c = 0; c < 6; ++c)
              acc.vv(ii, c) += p.m * p.v[kSym[static_cast<std::size_t>(c)][0]] *
                               p.v[kSym[static_cast<std::size_t>(c)][1]] * psi;
        }
      });
    }
  });
  // Pass 2: kinetic stress about the CG velocity at the particle (needs pass 1 complete), and the
  // contact stress along each branch vector.
  run_slabs(slabs, [&](const Slab& slab) {
    Worker<K, D> worker(k, L, slab);
    if (with_velocity && !field_point) {
      for (const Particle& p : P.parts) {
        const Eigen::Vector3d vp = p.v - velocity_at(L, acc, p.r, p.v);
        std::array<double, 6> mvv{};
        for (std::size_t c = 0; c < 6; ++c) mvv[c] = p.m * vp[kSym[c][0]] * vp[kSym[c][1]];
        worker.for_points(p.r, [&](std::size_t i, double psi) {
          const auto ii = static_cast<Eigen::Index>(i);
          for (Eigen::Index c = 0; c < 6; ++c)
            acc.vv(ii, c) += mvv[static_cast<std::size_t>(c)] * psi;
        });
      }
    }
    for (const ContactItem& c : P.items) {
      // sigma_c = - f ⊗ b int psi (compression positive: a repulsive f is antiparallel to b).
      std::array<double, 9> t{};
      for (Eigen::Index a = 0; a < 3; ++a)
        for (Eigen::Index b = 0; b < 3; ++b)
          t[static_cast<std::size_t>(3 * a + b)] = -c.f[a] * c.b[b];
      worker.for_segment(c.r0, c.b, [&](std::size_t i, double s) {
        const auto ii = static_cast<Eigen::Index>(i);
        for (Eigen::Index e = 0; e < 9; ++e)
          acc.contact(ii, e) += t[static_cast<std::size_t>(e)] * s;
      });
    }
  });
}

// The one kernel x dimension dispatch: row = KernelType, column = kept dimensions 0..3. A new
// kernel adds its row here (and its formulas to kernel_impl.hpp).
using AccumulateFn = void (*)(const Prepared&, const std::vector<Slab>&, KineticReference, Accum&);
template <KernelType K>
constexpr std::array<AccumulateFn, 4> kByDims = {
    &accumulate_on<K, 0>, &accumulate_on<K, 1>, &accumulate_on<K, 2>, &accumulate_on<K, 3>};
constexpr std::array<std::array<AccumulateFn, 4>, 3> kAccumulate = {
    kByDims<KernelType::kHeaviside>, kByDims<KernelType::kGaussian>, kByDims<KernelType::kLucy>};
static_assert(static_cast<int>(KernelType::kHeaviside) == 0 &&
                  static_cast<int>(KernelType::kGaussian) == 1 &&
                  static_cast<int>(KernelType::kLucy) == 2,
              "kAccumulate's rows follow KernelType");

}  // namespace

Accum accumulate(const Prepared& P, const Options& options) {
  const std::size_t n = P.fields.grid.size();
  const auto ni = static_cast<Eigen::Index>(n);
  Accum acc;
  acc.n = n;
  acc.density = ScalarField::Zero(ni);
  acc.phi = ScalarField::Zero(ni);
  acc.phi_type.assign(P.types.size(), ScalarField::Zero(ni));
  acc.momentum = VectorField::Zero(ni, 3);
  acc.vv = Eigen::Array<double, Eigen::Dynamic, 6>::Zero(ni, 6);
  acc.contact = TensorField::Zero(ni, 9);

  const std::vector<Slab> slabs = make_slabs(P.layout, options.threads, P.parts, P.items, P.k.R);
  const auto kernel = static_cast<std::size_t>(options.kernel);
  const auto dims = static_cast<std::size_t>(P.fields.grid.dims());
  kAccumulate[kernel][dims](P, slabs, options.kinetic_reference, acc);
  return acc;
}

}  // namespace fingering::coarsegrain::detail
