#include "fingering/coarsegrain/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"
#include "fingering/particles/id_index.hpp"
#include "kernel_impl.hpp"

namespace fingering::coarsegrain {

namespace {

constexpr char kAxisName[3] = {'x', 'y', 'z'};
constexpr double kFieldBytesPerPoint = 48.0 * sizeof(double);  // see make_grid

std::string mm(double v_m) { return number_text(units::m_to_mm(v_m)) + " mm"; }

std::string where(const std::string& source, const char* fallback) {
  return source.empty() ? std::string(fallback) : source;
}

}  // namespace

AxisMask parse_axes(std::string_view text, std::string_view what) {
  if (text == "o") return {false, false, false};
  AxisMask axes{false, false, false};
  int last = -1;
  for (char ch : text) {
    const int a = ch == 'x' ? 0 : ch == 'y' ? 1 : ch == 'z' ? 2 : -1;
    if (a < 0 || a <= last)
      throw InputError(
          std::string(what) +
          ": expected grid axes as x, y, z in that order (z, xz, xyz, ...) or o, got '" +
          std::string(text) + "'");
    axes[static_cast<std::size_t>(a)] = true;
    last = a;
  }
  if (last < 0)
    throw InputError(std::string(what) + ": expected grid axes (z, xz, xyz, ...) or o, got ''");
  return axes;
}

std::string to_string(const AxisMask& axes) {
  std::string s;
  for (std::size_t a = 0; a < 3; ++a)
    if (axes[a]) s += kAxisName[a];
  return s.empty() ? "o" : s;
}

bool Grid::operator==(const Grid& o) const {
  if (axes != o.axes || n != o.n || region.lo != o.region.lo || region.hi != o.region.hi)
    return false;
  return spacing_m == o.spacing_m;
}

Grid make_grid(const GridOptions& options, const particles::Box& box) {
  Grid g;
  g.axes = options.axes;
  g.region = options.region.value_or(box);
  for (std::size_t a = 0; a < 3; ++a) {
    const double lo = g.region.lo[static_cast<Eigen::Index>(a)];
    const double hi = g.region.hi[static_cast<Eigen::Index>(a)];
    const double extent = hi - lo;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(extent > 0.0))
      throw InputError(std::string("coarse-graining region: expected lo < hi along ") +
                       kAxisName[a] + ", got [" + number_text(lo) + ", " + number_text(hi) +
                       "] m (an empty box? set GridOptions::region)");
    if (!g.axes[a]) {
      g.n[a] = 1;
      g.spacing_m[a] = extent;
      continue;
    }
    int cells = options.cells[a];
    const double spacing = options.spacing_m[a];
    if (spacing != 0.0) {
      if (!std::isfinite(spacing) || spacing < 0.0)
        throw InputError(std::string("coarse-graining grid spacing along ") + kAxisName[a] +
                         ": expected a spacing > 0 m (or 0 to use the cell count), got " +
                         number_text(spacing));
      const double count = std::round(extent / spacing);
      if (count > 1e7)
        throw InputError(std::string("coarse-graining grid spacing along ") + kAxisName[a] + " " +
                         mm(spacing) + " gives more than 1e7 cells over " + mm(extent));
      cells = std::max(1, static_cast<int>(count));
    }
    if (cells < 1 || cells > 10000000)
      throw InputError(std::string("coarse-graining grid cells along ") + kAxisName[a] +
                       ": expected 1 to 1e7, got " + std::to_string(cells));
    g.n[a] = cells;
    g.spacing_m[a] = extent / cells;
    g.coordinate_m[a].resize(cells);
    for (int i = 0; i < cells; ++i) g.coordinate_m[a][i] = lo + (i + 0.5) * g.spacing_m[a];
  }
  const double points = static_cast<double>(g.n[0]) * g.n[1] * g.n[2];
  const std::string shape =
      std::to_string(g.n[0]) + " x " + std::to_string(g.n[1]) + " x " + std::to_string(g.n[2]);
  if (points > 2e8)
    throw InputError("coarse-graining grid: " + shape +
                     " points is more than 2e8; use a coarser spacing");
  // Fields holds ~48 doubles per point (scalars, per-type fractions, 2 vectors, 4 tensors);
  // the threads own disjoint slabs of it, so that is all a grid costs.
  require_memory_budget(points * kFieldBytesPerPoint,
                        default_memory_limit_bytes(),
                        "coarse-graining grid of " + shape + " points",
                        "use a coarser grid spacing");
  return g;
}

namespace {

using detail::KernelParams;

/// Grid geometry as the loops use it.
struct Layout {
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> lo{};
  std::array<double, 3> h{};
  std::array<bool, 3> grid{};
  std::array<bool, 3> wrap{};  ///< periodic grid axis: kernels wrap around
  bool any_wrap = false;
  std::array<double, 3> period{};  ///< box size
  const Grid* g = nullptr;

  /// Points along axis a whose coordinate lies within [xmin - R, xmax + R]; i0 > i1 if none.
  void range(std::size_t a, double xmin, double xmax, double R, int& i0, int& i1) const {
    if (!grid[a]) {
      i0 = i1 = 0;
      return;
    }
    const double f0 = std::ceil((xmin - R - lo[a]) / h[a] - 0.5);
    const double f1 = std::floor((xmax + R - lo[a]) / h[a] - 0.5);
    i0 = static_cast<int>(std::clamp(f0, 0.0, static_cast<double>(n[a])));
    i1 = static_cast<int>(std::clamp(f1, -1.0, static_cast<double>(n[a] - 1)));
  }
  double coord(std::size_t a, int i) const { return lo[a] + (i + 0.5) * h[a]; }
};

struct Particle {
  Eigen::Vector3d r;
  Eigen::Vector3d v;
  double m = 0.0;
  double volume = 0.0;
  int type_index = 0;
};

struct ContactItem {
  Eigen::Vector3d r0;  ///< start of the branch (particle i), m
  Eigen::Vector3d b;   ///< branch vector, m
  Eigen::Vector3d f;   ///< force on i, N, times the part of the branch inside the window
};

/// Shared output buffers (unscaled sums); threads write disjoint grid slabs.
struct Accum {
  std::size_t n = 0;
  ScalarField density;
  ScalarField phi;
  std::vector<ScalarField> phi_type;
  VectorField momentum;
  Eigen::Array<double, Eigen::Dynamic, 6> vv;  ///< sum m v v psi (FieldPoint) or m v'v' psi
  TensorField contact;
};

constexpr std::array<std::array<int, 2>, 6> kSym = {
    {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};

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

/// Runs fn(slab) for every slab, on threads when there are several; rethrows the first error.
template <class Fn>
void run_slabs(const std::vector<Slab>& slabs, Fn&& fn) {
  if (slabs.size() == 1) {
    fn(slabs[0]);
    return;
  }
  std::vector<std::exception_ptr> errors(slabs.size());
  std::vector<std::thread> threads;
  threads.reserve(slabs.size() - 1);
  for (std::size_t t = 1; t < slabs.size(); ++t)
    threads.emplace_back([&, t] {
      try {
        fn(slabs[t]);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  try {
    fn(slabs[0]);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : threads) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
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
void accumulate(const KernelParams& k,
                const Layout& L,
                const std::vector<Slab>& slabs,
                const std::vector<Particle>& particles,
                const std::vector<ContactItem>& contacts,
                bool with_velocity,
                KineticReference reference,
                Accum& acc) {
  const bool field_point = reference == KineticReference::kFieldPoint;
  // Pass 1: density, solid fractions, momentum (and sum m v v psi for the field-point reference).
  run_slabs(slabs, [&](const Slab& slab) {
    Worker<K, D> worker(k, L, slab);
    for (const Particle& p : particles) {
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
      for (const Particle& p : particles) {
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
    for (const ContactItem& c : contacts) {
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

template <KernelType K>
void accumulate_dims(int dims,
                     const KernelParams& k,
                     const Layout& L,
                     const std::vector<Slab>& slabs,
                     const std::vector<Particle>& particles,
                     const std::vector<ContactItem>& contacts,
                     bool with_velocity,
                     KineticReference reference,
                     Accum& acc) {
  switch (dims) {
    case 0:
      return accumulate<K, 0>(k, L, slabs, particles, contacts, with_velocity, reference, acc);
    case 1:
      return accumulate<K, 1>(k, L, slabs, particles, contacts, with_velocity, reference, acc);
    case 2:
      return accumulate<K, 2>(k, L, slabs, particles, contacts, with_velocity, reference, acc);
    default:
      return accumulate<K, 3>(k, L, slabs, particles, contacts, with_velocity, reference, acc);
  }
}

void validate_options(const Options& o) {
  if (o.threads < 1 || o.threads > 1024)
    throw InputError("coarse-graining threads: expected 1 to 1024, got " +
                     std::to_string(o.threads));
  if (!std::isfinite(o.width_m) || o.width_m <= 0.0)
    throw InputError("coarse-graining width: expected a finite width > 0 m, got " +
                     number_text(o.width_m));
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

/// Fraction of the segment r0 + s b, s in [0, 1], inside the region along the averaged,
/// non-periodic axes (the window a reduced grid averages over).
double window_fraction(const Layout& L,
                       const Grid& g,
                       const Eigen::Vector3d& r0,
                       const Eigen::Vector3d& b) {
  double s_lo = 0.0, s_hi = 1.0;
  for (std::size_t a = 0; a < 3; ++a) {
    if (L.grid[a] || L.period[a] != 0.0) continue;  // grid axis, or periodic: all of it counts
    const auto ai = static_cast<Eigen::Index>(a);
    const double lo = g.region.lo[ai], hi = g.region.hi[ai];
    if (b[ai] == 0.0) {
      if (r0[ai] < lo || r0[ai] > hi) return 0.0;
      continue;
    }
    double t0 = (lo - r0[ai]) / b[ai];
    double t1 = (hi - r0[ai]) / b[ai];
    if (t0 > t1) std::swap(t0, t1);
    s_lo = std::max(s_lo, t0);
    s_hi = std::min(s_hi, t1);
  }
  return std::max(0.0, s_hi - s_lo);
}

/// Everything the accumulation needs, built and checked from one snapshot and its contacts.
/// Not movable once filled: layout.g points at fields.grid.
struct Prepared {
  KernelParams k;
  detail::KernelTables tables;
  Fields fields;  ///< metadata set; arrays filled by finish()
  Layout layout;
  double inv_avg = 1.0;  ///< 1 / extent of the averaged axes
  std::vector<int> types;
  std::vector<Particle> parts;
  std::vector<ContactItem> items;
  bool with_velocity = false;
};

/// Options, grid, layout, particles. `checked`: the snapshot passed particles::validate_snapshot
/// (equal lengths, finite values, mass and radius > 0), so only what coarse-graining needs beyond
/// that is checked here.
void prepare_particles(const particles::Snapshot& snap,
                       const Options& options,
                       bool checked,
                       Prepared& P) {
  validate_options(options);
  const std::string src = where(snap.source, "snapshot");
  const std::size_t np = snap.size();
  auto mismatch = [&](const char* name, std::size_t got) {
    throw InputError(src + ": snapshot column " + name + " has " + std::to_string(got) +
                     " entries for " + std::to_string(np) + " particles");
  };
  // Types are optional (all particles then count as type 0); radius and mass are required.
  if (!snap.type.empty() && snap.type.size() != np) mismatch("type", snap.type.size());
  if (snap.position_m.size() != np) mismatch("position", snap.position_m.size());
  if (np > 0 && snap.radius_m.empty())
    throw InputError(
        src + ": the snapshot has no radius (or diameter) column, needed for the solid fraction");
  if (np > 0 && snap.mass_kg.empty())
    throw InputError(src +
                     ": the snapshot has no mass (or density) column, needed for the density");
  if (snap.radius_m.size() != np) mismatch("radius", snap.radius_m.size());
  if (snap.mass_kg.size() != np) mismatch("mass", snap.mass_kg.size());
  if (!snap.velocity_m_per_s.empty() && snap.velocity_m_per_s.size() != np)
    mismatch("velocity", snap.velocity_m_per_s.size());
  P.with_velocity = snap.has_velocity();

  P.k = detail::make_params(options.kernel, options.width_m);
  Fields& out = P.fields;
  out.grid = make_grid(options.grid, snap.box);
  const Grid& g = out.grid;
  // On 2D grids the Gaussian's and Lucy's psi_2 (erf, log) and their line integrals (quadrature)
  // come from tables built here (~20 ms): several times faster, agreeing with the closed forms
  // and the quadrature to ~3e-8 of psi_2(0) (tested).
  if (g.dims() == 2) detail::attach_tables(options.kernel, P.k, P.tables);
  out.kernel = options.kernel;
  out.width_m = options.width_m;
  out.snapshots = 1;
  out.time_s = snap.time_s;
  out.source = snap.source;
  out.with_velocity = P.with_velocity;

  Layout& L = P.layout;
  L.g = &g;
  const Eigen::Vector3d box_size = snap.box.size();
  for (std::size_t a = 0; a < 3; ++a) {
    const auto ai = static_cast<Eigen::Index>(a);
    const bool periodic = options.periodic[a] || snap.box.periodic[a];
    L.n[a] = g.n[a];
    L.lo[a] = g.region.lo[ai];
    L.h[a] = g.spacing_m[a];
    L.grid[a] = g.axes[a];
    L.period[a] = periodic ? box_size[ai] : 0.0;
    if (periodic && !(box_size[ai] > 0.0))
      throw InputError(src + ": periodic along " + kAxisName[a] + " but the box is empty along it");
    L.wrap[a] = periodic && g.axes[a];
    L.any_wrap = L.any_wrap || L.wrap[a];
    if (L.wrap[a] && 2.0 * P.k.R > box_size[ai])
      throw InputError("coarse-graining width: kernel support " + mm(P.k.R) +
                       " exceeds half the periodic box along " + kAxisName[a] + " (" +
                       mm(box_size[ai]) + ")");
  }
  double avg_extent = 1.0;
  for (std::size_t a = 0; a < 3; ++a)
    if (!g.axes[a]) avg_extent *= g.spacing_m[a];
  P.inv_avg = 1.0 / avg_extent;

  // Types, in increasing order.
  P.types.assign(snap.type.begin(), snap.type.end());
  if (snap.type.empty() && np > 0) P.types.push_back(0);
  std::sort(P.types.begin(), P.types.end());
  P.types.erase(std::unique(P.types.begin(), P.types.end()), P.types.end());

  // Particles counted on this grid: centre inside the window along averaged, non-periodic axes.
  P.parts.reserve(np);
  for (std::size_t i = 0; i < np; ++i) {
    const Eigen::Vector3d& r = snap.position_m[i];
    const double m = snap.mass_kg[i];
    const double rad = snap.radius_m[i];
    if (!checked && (!finite(r) || !std::isfinite(m) || !(m > 0.0) || !std::isfinite(rad) ||
                     !(rad > 0.0) || (P.with_velocity && !finite(snap.velocity_m_per_s[i]))))
      throw InputError(
          src + ": particle id " + std::to_string(snap.id[i]) +
          " has a non-finite position or velocity, or a mass or radius that is not > 0");
    bool inside = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const auto ai = static_cast<Eigen::Index>(a);
      if (!g.axes[a] && L.period[a] == 0.0 && (r[ai] < g.region.lo[ai] || r[ai] > g.region.hi[ai]))
        inside = false;
    }
    if (!inside) continue;
    Particle p;
    p.r = r;
    p.v = P.with_velocity ? snap.velocity_m_per_s[i] : Eigen::Vector3d::Zero();
    p.m = m;
    p.volume = 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
    p.type_index =
        snap.type.empty()
            ? 0
            : static_cast<int>(std::lower_bound(P.types.begin(), P.types.end(), snap.type[i]) -
                               P.types.begin());
    P.parts.push_back(p);
  }
}

/// Contact rows -> branch items. With `matches` (a checked frame: rows already matched to
/// particles, lengths and finiteness checked) the id look-up is skipped.
void prepare_contacts(const particles::Snapshot& snap,
                      std::span<const particles::Contacts> contact_sets,
                      std::span<const particles::ContactMatch> matches,
                      Prepared& P) {
  const std::string src = where(snap.source, "snapshot");
  const Layout& L = P.layout;
  const Grid& g = P.fields.grid;
  const Eigen::Vector3d box_size = snap.box.size();
  P.fields.with_contacts = !contact_sets.empty();
  const bool matched = !matches.empty();
  particles::IdIndex index;
  if (!contact_sets.empty() && !matched) {
    if (const auto dup = index.build(snap.id)) {
      throw InputError(src + ": particle id " + std::to_string(snap.id[dup->second]) +
                       " appears twice");
    }
  }
  for (std::size_t set = 0; set < contact_sets.size(); ++set) {
    const particles::Contacts& contacts = contact_sets[set];
    const std::string csrc = where(contacts.source, "contacts");
    const std::size_t nc = contacts.size();
    if (contacts.id_j.size() != nc || contacts.force_on_i_n.size() != nc)
      throw InputError(csrc + ": contact columns differ in length (id_i " + std::to_string(nc) +
                       ", id_j " + std::to_string(contacts.id_j.size()) + ", force " +
                       std::to_string(contacts.force_on_i_n.size()) + ")");
    if (!contacts.contact_point_m.empty() && contacts.contact_point_m.size() != nc)
      throw InputError(csrc + ": contact_point has " +
                       std::to_string(contacts.contact_point_m.size()) + " entries for " +
                       std::to_string(nc) + " contacts (expected one per row or none)");
    const bool flagged = contacts.periodic.size() == nc;
    if (nc > 0 && contacts.step != snap.step)
      throw InputError(csrc + ": contacts are for step " + std::to_string(contacts.step) +
                       " but the snapshot " + src + " is step " + std::to_string(snap.step));
    P.items.reserve(P.items.size() + nc);
    for (std::size_t c = 0; c < nc; ++c) {
      // "file:line" of the row where the reader recorded it, else "source: contact N".
      auto row = [&] {
        if (contacts.first_row_line > 0 && !contacts.path.empty())
          return contacts.path + ":" +
                 std::to_string(contacts.first_row_line + static_cast<std::int64_t>(c));
        return csrc + ": contact " + std::to_string(c + 1);
      };
      auto find = [&](std::int64_t id) {
        const std::int64_t i = index.find(id);
        if (i < 0)
          throw InputError(row() + " names particle id " + std::to_string(id) +
                           ", which is not in the snapshot " + src);
        return static_cast<std::size_t>(i);
      };
      if (contacts.id_i[c] == particles::Contacts::kWallId)
        throw InputError(row() +
                         ": id_i is the wall id; wall contacts must have the particle as id_i");
      const std::size_t i = matched ? matches[set].i[c] : find(contacts.id_i[c]);
      const Eigen::Vector3d& f = contacts.force_on_i_n[c];
      if (!finite(f)) throw InputError(row() + " has a non-finite force");
      ContactItem item;
      item.r0 = snap.position_m[i];
      double limit = 0.0;
      if (contacts.id_j[c] == particles::Contacts::kWallId) {
        if (contacts.contact_point_m.empty())
          throw InputError(row() + " is a wall contact but the contacts have no contact points");
        const Eigen::Vector3d& cp = contacts.contact_point_m[c];
        if (!finite(cp)) throw InputError(row() + " has a non-finite contact point");
        item.b = cp - item.r0;
        limit = 1.5 * snap.radius_m[i];
      } else {
        const std::size_t j =
            matched ? static_cast<std::size_t>(matches[set].j[c]) : find(contacts.id_j[c]);
        item.b = snap.position_m[j] - item.r0;
        limit = 1.5 * (snap.radius_m[i] + snap.radius_m[j]);
      }
      const bool row_periodic = flagged && contacts.periodic[c] != 0;
      for (std::size_t a = 0; a < 3; ++a) {
        const auto ai = static_cast<Eigen::Index>(a);
        if ((L.period[a] != 0.0 || row_periodic) && box_size[ai] > 0.0)
          item.b[ai] -= box_size[ai] * std::round(item.b[ai] / box_size[ai]);
      }
      if (item.b.norm() > limit)
        throw InputError(row() + " (ids " + std::to_string(contacts.id_i[c]) + ", " +
                         std::to_string(contacts.id_j[c]) + ") has a branch vector of " +
                         mm(item.b.norm()) + ", more than 1.5 x the radii (" + mm(limit) +
                         "); a contact across a periodic face? set Options::periodic");
      const double frac = window_fraction(L, g, item.r0, item.b);
      if (frac <= 0.0) continue;
      item.f = f * frac;
      P.items.push_back(item);
    }
  }
}

/// The kernel sums over particles and contacts, on the threads' grid slabs.
Accum accumulate_all(const Prepared& P, const Options& options) {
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
  const int dims = P.fields.grid.dims();
  switch (options.kernel) {
    case KernelType::kHeaviside:
      accumulate_dims<KernelType::kHeaviside>(dims,
                                              P.k,
                                              P.layout,
                                              slabs,
                                              P.parts,
                                              P.items,
                                              P.with_velocity,
                                              options.kinetic_reference,
                                              acc);
      break;
    case KernelType::kGaussian:
      accumulate_dims<KernelType::kGaussian>(dims,
                                             P.k,
                                             P.layout,
                                             slabs,
                                             P.parts,
                                             P.items,
                                             P.with_velocity,
                                             options.kinetic_reference,
                                             acc);
      break;
    case KernelType::kLucy:
      accumulate_dims<KernelType::kLucy>(dims,
                                         P.k,
                                         P.layout,
                                         slabs,
                                         P.parts,
                                         P.items,
                                         P.with_velocity,
                                         options.kinetic_reference,
                                         acc);
      break;
  }
  return acc;
}

/// Scales the sums by the averaged extent (in place, moving the buffers into the result) and
/// derives velocity, stresses and pressure.
Fields finish(Prepared& P, Accum& acc, const Options& options) {
  Fields out = std::move(P.fields);
  const double inv_avg = P.inv_avg;
  const auto ni = static_cast<Eigen::Index>(acc.n);
  out.density_kg_per_m3 = std::move(acc.density);
  out.density_kg_per_m3 *= inv_avg;
  out.solid_fraction = std::move(acc.phi);
  out.solid_fraction *= inv_avg;
  for (std::size_t t = 0; t < P.types.size(); ++t) {
    acc.phi_type[t] *= inv_avg;
    out.solid_fraction_by_type[P.types[t]] = std::move(acc.phi_type[t]);
  }
  out.momentum_kg_per_m2_s = std::move(acc.momentum);
  out.momentum_kg_per_m2_s *= inv_avg;
  out.has_mass = out.density_kg_per_m3 > 0.0;
  out.velocity_m_per_s = VectorField::Zero(ni, 3);
  out.kinetic_stress_pa = TensorField::Zero(ni, 9);
  for (Eigen::Index a = 0; a < 3; ++a) {
    for (Eigen::Index i = 0; i < ni; ++i)
      if (out.has_mass[i])
        out.velocity_m_per_s(i, a) = out.momentum_kg_per_m2_s(i, a) / out.density_kg_per_m3[i];
  }
  if (P.with_velocity) {
    const bool field_point = options.kinetic_reference == KineticReference::kFieldPoint;
    for (std::size_t c = 0; c < 6; ++c) {
      const int a = kSym[c][0], b = kSym[c][1];
      for (Eigen::Index i = 0; i < ni; ++i) {
        double v = acc.vv(i, static_cast<Eigen::Index>(c)) * inv_avg;
        if (field_point && out.has_mass[i])
          v -= out.momentum_kg_per_m2_s(i, a) * out.momentum_kg_per_m2_s(i, b) /
               out.density_kg_per_m3[i];
        out.kinetic_stress_pa(i, component(a, b)) = v;
        out.kinetic_stress_pa(i, component(b, a)) = v;
      }
    }
  }
  acc.vv.resize(0, 6);
  out.contact_stress_pa = std::move(acc.contact);
  out.contact_stress_pa *= inv_avg;
  out.stress_pa = out.kinetic_stress_pa + out.contact_stress_pa;
  out.pressure_pa = (out.stress_pa.col(0) + out.stress_pa.col(4) + out.stress_pa.col(8)) / 3.0;
  return out;
}

Fields run(const particles::Snapshot& snap,
           std::span<const particles::Contacts> contacts,
           std::span<const particles::ContactMatch> matches,
           bool checked,
           const Options& options) {
  Prepared P;
  prepare_particles(snap, options, checked, P);
  prepare_contacts(snap, contacts, matches, P);
  Accum acc = accumulate_all(P, options);
  return finish(P, acc, options);
}

}  // namespace

Fields coarse_grain(const particles::Snapshot& snap,
                    std::span<const particles::Contacts> contact_sets,
                    const Options& options) {
  return run(snap, contact_sets, {}, false, options);
}

Fields coarse_grain(const particles::Frame& frame, const Options& options) {
  FINGERING_ASSERT(frame.matches.size() == frame.contacts.size(),
                   "a frame's contacts are matched by particles::check_frame");
  return run(frame.snapshot, frame.contacts, frame.matches, true, options);
}

}  // namespace fingering::coarsegrain
