// Preparation of coarse-graining: a checked frame (particles::check_frame) -> the grid, its
// layout, the particles counted on it and the contacts' branch items. The frame's own
// invariants (column lengths, finite values, mass and radius > 0, unique ids, every contact
// row's particles found, the contacts' step) are particles' checks and are not repeated here;
// what is checked here is what coarse-graining needs beyond them.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "kernel_impl.hpp"
#include "prepared.hpp"

namespace fingering::coarsegrain::detail {

namespace {

std::string where(const std::string& source, const char* fallback) {
  return source.empty() ? std::string(fallback) : source;
}

void validate_options(const Options& o) {
  if (o.threads < 1 || o.threads > 1024)
    throw InputError("coarse-graining threads: expected 1 to 1024, got " +
                     std::to_string(o.threads));
  if (!std::isfinite(o.width_m) || o.width_m <= 0.0)
    throw InputError("coarse-graining width: expected a finite width > 0 m, got " +
                     number_text(o.width_m));
}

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

/// Kernel, grid and the layout the loops use; the fields' metadata.
void prepare_grid(const particles::Snapshot& snap, const Options& options, Prepared& P) {
  const std::string src = where(snap.source, "snapshot");
  P.k = make_params(options.kernel, options.width_m);
  Fields& out = P.fields;
  out.grid = make_grid(options.grid, snap.box);
  const Grid& g = out.grid;
  // On 2D grids the Gaussian's and Lucy's psi_2 (erf, log) and their line integrals (quadrature)
  // come from tables built here (~20 ms): several times faster, agreeing with the closed forms
  // and the quadrature to ~3e-8 of psi_2(0) (tested).
  if (g.dims() == 2) attach_tables(options.kernel, P.k, P.tables);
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
}

/// The particles counted on the grid: centre inside the window along averaged, non-periodic
/// axes. Types in increasing order.
void prepare_particles(const particles::Snapshot& snap, Prepared& P) {
  const std::size_t np = snap.size();
  const Grid& g = P.fields.grid;
  const Layout& L = P.layout;
  P.types.assign(snap.type.begin(), snap.type.end());
  if (snap.type.empty() && np > 0) P.types.push_back(0);
  std::sort(P.types.begin(), P.types.end());
  P.types.erase(std::unique(P.types.begin(), P.types.end()), P.types.end());

  P.parts.reserve(np);
  for (std::size_t i = 0; i < np; ++i) {
    const Eigen::Vector3d& r = snap.position_m[i];
    bool inside = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const auto ai = static_cast<Eigen::Index>(a);
      if (!g.axes[a] && L.period[a] == 0.0 && (r[ai] < g.region.lo[ai] || r[ai] > g.region.hi[ai]))
        inside = false;
    }
    if (!inside) continue;
    const double rad = snap.radius_m[i];
    Particle p;
    p.r = r;
    p.v = P.with_velocity ? snap.velocity_m_per_s[i] : Eigen::Vector3d::Zero();
    p.m = snap.mass_kg[i];
    p.volume = 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
    p.type_index =
        snap.type.empty()
            ? 0
            : static_cast<int>(std::lower_bound(P.types.begin(), P.types.end(), snap.type[i]) -
                               P.types.begin());
    P.parts.push_back(p);
  }
}

/// Contact rows -> branch items, the rows' particles found by check_frame (frame.matches).
void prepare_contacts(const particles::Frame& frame, Prepared& P) {
  const particles::Snapshot& snap = frame.snapshot;
  const Layout& L = P.layout;
  const Grid& g = P.fields.grid;
  const Eigen::Vector3d box_size = snap.box.size();
  P.fields.with_contacts = !frame.contacts.empty();
  for (std::size_t set = 0; set < frame.contacts.size(); ++set) {
    const particles::Contacts& contacts = frame.contacts[set];
    const particles::ContactMatch& match = frame.matches[set];
    const std::string csrc = where(contacts.source, "contacts");
    const std::size_t nc = contacts.size();
    const bool flagged = contacts.periodic.size() == nc;
    P.items.reserve(P.items.size() + nc);
    for (std::size_t c = 0; c < nc; ++c) {
      // "file:line" of the row where the reader recorded it, else "source: contact N".
      auto row = [&] {
        if (contacts.first_row_line > 0 && !contacts.path.empty())
          return contacts.path + ":" +
                 std::to_string(contacts.first_row_line + static_cast<std::int64_t>(c));
        return csrc + ": contact " + std::to_string(c + 1);
      };
      const std::size_t i = match.i[c];
      ContactItem item;
      item.r0 = snap.position_m[i];
      double limit = 0.0;
      if (contacts.id_j[c] == particles::Contacts::kWallId) {
        if (contacts.contact_point_m.empty())
          throw InputError(row() + " is a wall contact but the contacts have no contact points");
        item.b = contacts.contact_point_m[c] - item.r0;
        limit = 1.5 * snap.radius_m[i];
      } else {
        const auto j = static_cast<std::size_t>(match.j[c]);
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
      item.f = contacts.force_on_i_n[c] * frac;
      P.items.push_back(item);
    }
  }
}

}  // namespace

void prepare(const particles::Frame& frame, const Options& options, Prepared& P) {
  validate_options(options);
  const particles::Snapshot& snap = frame.snapshot;
  // Radius and mass are optional columns of a snapshot, but the solid fraction and the density
  // need them.
  const std::string src = where(snap.source, "snapshot");
  if (snap.size() > 0 && !snap.has_radius())
    throw InputError(
        src + ": the snapshot has no radius (or diameter) column, needed for the solid fraction");
  if (snap.size() > 0 && !snap.has_mass())
    throw InputError(src +
                     ": the snapshot has no mass (or density) column, needed for the density");
  P.with_velocity = snap.has_velocity();
  prepare_grid(snap, options, P);
  prepare_particles(snap, P);
  prepare_contacts(frame, P);
}

}  // namespace fingering::coarsegrain::detail
