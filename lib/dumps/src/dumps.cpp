#include "fingering/dumps/dumps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fingering/coarsegrain/analysis.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/imaging/interface.hpp"
#include "fingering/particles/checks.hpp"

namespace fingering::dumps {
namespace {

int cells_along(double extent_m, double cell_m, int at_least) {
  return std::max(at_least, static_cast<int>(std::lround(extent_m / cell_m)));
}

}  // namespace

GasVoidMap gas_void_map(const particles::GasFields& gas, const std::string& what) {
  GasVoidMap m;
  if (gas.empty()) return m;
  const auto [nx, ny, nz] = gas.cells;
  if (nx < 1 || ny < 1 || nz < 1 ||
      gas.void_fraction.size() != static_cast<std::size_t>(nx) * ny * nz) {
    throw InputError(what + ": gas void fraction has " + std::to_string(gas.void_fraction.size()) +
                     " values; expected nx*ny*nz = " + std::to_string(nx) + "*" +
                     std::to_string(ny) + "*" + std::to_string(nz));
  }
  m.nx = nx;
  m.nz = nz;
  m.x0_m = gas.origin_m.x();
  m.z0_m = gas.origin_m.z();
  m.dx_m = gas.spacing_m.x();
  m.dz_m = gas.spacing_m.z();
  m.void_fraction.assign(static_cast<std::size_t>(nx) * nz, 0.0);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        m.void_fraction[i + static_cast<std::size_t>(nx) * k] +=
            gas.void_fraction[i + static_cast<std::size_t>(nx) * (j + ny * k)];
      }
    }
  }
  for (double& v : m.void_fraction) v /= ny;
  return m;
}

SnapshotAnalysis analyse_snapshot(const particles::Frame& frame,
                                  const particles::Box& region,
                                  const SnapshotOptions& o) {
  const particles::Snapshot& s = frame.snapshot;
  particles::require_columns(s, {"x", "y", "z", "radius"}, "phases and coarse-graining");
  SnapshotAnalysis r;
  r.time_s = s.time_s;
  r.step = s.step;
  r.source = s.source;
  const auto heavy = phases::classify(s, o.rule);
  const auto& box = region;
  if (o.interface == InterfaceMethod::kParticles) {
    const auto pi = phases::particle_interface(
        s, heavy, o.column_m, o.bin_m, box.lo.x(), box.hi.x(), box.lo.z(), box.hi.z());
    r.x_m = pi.x_m;
    r.z_m = pi.z_m;
    r.valid = pi.valid;
    r.box_width_m = box.hi.x() - box.lo.x();
  } else {
    phases::RenderOptions ro;
    ro.px_per_m = o.render_px_per_m;
    ro.px_per_m_name = o.render_px_per_m_name;
    ro.x_lo = box.lo.x();
    ro.x_hi = box.hi.x();
    ro.z_lo = box.lo.z();
    ro.z_hi = box.hi.z();
    // One rendering serves the mask and, for figures, the grey image.
    const cv::Mat grey = phases::render_grey(s, heavy, ro);
    const cv::Mat mask = phases::heavy_mask_from_grey(grey);
    imaging::ExtractOptions eo;
    eo.px_per_m = ro.px_per_m;
    eo.wall_px = o.wall_px;
    eo.rule = o.interface_rule;
    const auto in = imaging::interface_from_mask(mask, eo);
    r.x_m = in.x_m;
    r.z_m = in.z_m;
    for (auto st : in.state) r.valid.push_back(st == imaging::ColumnState::kOk ? 1 : 0);
    r.box_width_m = in.box_width_m;
    if (o.keep_render) r.grey = grey;
  }
  double zsum = 0;
  std::size_t zn = 0;
  for (std::size_t i = 0; i < r.z_m.size(); ++i) {
    if (r.valid[i]) {
      zsum += r.z_m[i];
      ++zn;
    }
  }
  if (zn == 0) {
    throw InputError(s.source +
                     ": no interface between heavy and light particles (check which "
                     "types are heavy and which light)");
  }
  r.interface_height_m = zsum / static_cast<double>(zn);

  // Coarse-graining: 1D profile over z and 2D x-z map.
  r.with_contacts = !frame.contacts.empty();
  coarsegrain::Options co;
  co.kernel = o.kernel;
  co.width_m = o.cg_width_m;
  co.periodic = s.box.periodic;
  co.grid.region = box;
  co.threads = o.threads;
  const double wx = box.hi.x() - box.lo.x(), wz = box.hi.z() - box.lo.z();
  co.grid.axes = {false, false, true};
  co.grid.cells = {1, 1, cells_along(wz, o.cg_dz_m, 4)};
  r.profile = coarsegrain::coarse_grain(frame, co);
  co.grid.axes = {true, false, true};
  co.grid.cells = {cells_along(wx, o.cg_cell_m, 2), 1, cells_along(wz, o.cg_cell_m, 2)};
  r.map = coarsegrain::coarse_grain(frame, co);
  r.pressure_interface_pa = coarsegrain::pressure_at_interface(r.map, r.x_m, r.z_m);
  r.solid_fraction_bulk = coarsegrain::solid_fraction_bulk(r.profile).mean;
  r.gas = gas_void_map(frame.gas, s.source);
  return r;
}

Analysis analyse(particles::SnapshotSource& source, const Options& options, Progress* progress) {
  Analysis a;
  std::optional<particles::Box> region;
  SnapshotOptions so = options.snapshot;
  particles::Frame frame;
  double first_time = std::numeric_limits<double>::infinity();
  while (source.next(frame)) {
    if (!region) region = phases::analysis_region(frame.snapshot);
    if (frame.snapshot.time_s < first_time) {
      // The phases at the start, for the swapped-types check.
      first_time = frame.snapshot.time_s;
      const auto heavy = phases::classify(frame.snapshot, so.rule);
      double zh = 0, zl = 0;
      std::size_t nh = 0, nl = 0;
      for (std::size_t i = 0; i < heavy.size(); ++i) {
        (heavy[i] ? zh : zl) += frame.snapshot.position_m[i].z();
        ++(heavy[i] ? nh : nl);
      }
      a.heavy_mean_z_at_start_m = nh ? zh / static_cast<double>(nh) : 0;
      a.light_mean_z_at_start_m = nl ? zl / static_cast<double>(nl) : 0;
      a.heavy_below_light_at_start =
          nh && nl && a.heavy_mean_z_at_start_m < a.light_mean_z_at_start_m;
    }
    a.snapshots.push_back(analyse_snapshot(frame, *region, so));
    if (progress) progress->advance();
  }
  if (progress) progress->finish();
  a.unmatched_contact_steps = source.unmatched_contact_steps();
  auto& rs = a.snapshots;
  if (rs.size() < 2) {
    throw InputError("dumps: " + std::to_string(rs.size()) +
                     " snapshot(s); the growth analysis needs a time series");
  }
  // Shells sort dump.10000 before dump.2000: order by time.
  std::stable_sort(
      rs.begin(), rs.end(), [](const auto& x, const auto& y) { return x.time_s < y.time_s; });
  for (std::size_t i = 1; i < rs.size(); ++i) {
    if (!(rs[i].time_s > rs[i - 1].time_s)) {
      throw InputError(rs[i].source + ": snapshot time " + number_text(rs[i].time_s) +
                       " s repeats an earlier one (give the time step, or one copy of each step)");
    }
    if (rs[i].x_m.size() != rs[0].x_m.size() || !(rs[i].map.grid == rs[0].map.grid) ||
        !(rs[i].profile.grid == rs[0].profile.grid)) {
      throw InputError(rs[i].source + ": the box differs from " + rs[0].source +
                       "; analyse one run at a time");
    }
    if (rs[i].gas.empty() != rs[0].gas.empty() ||
        (!rs[0].gas.empty() && !rs[i].gas.same_grid(rs[0].gas))) {
      throw InputError(rs[i].source + (rs[i].gas.empty() ? ": has no gas" : ": has a gas grid") +
                       " unlike " + rs[0].source + "; analyse one run at a time");
    }
  }
  // Renders for figures: first, middle, last.
  const std::size_t S = rs.size();
  if (options.renders_kept > 0) a.kept_renders = {0, S / 2, S - 1};
  a.kept_renders.erase(std::unique(a.kept_renders.begin(), a.kept_renders.end()),
                       a.kept_renders.end());
  for (std::size_t i = 0; i < S; ++i) {
    if (std::find(a.kept_renders.begin(), a.kept_renders.end(), i) == a.kept_renders.end()) {
      rs[i].grey.release();
    }
  }

  // The shared analysis of z(x, t).
  InterfaceHistory& h = a.history;
  h.x_m = rs[0].x_m;
  h.box_width_m = rs[0].box_width_m;
  // Periodic in x: the box modes; between side walls: the wall modes (growth's automatic basis).
  h.periodic_x = region->periodic[0];
  for (const auto& r : rs) {
    h.time_s.push_back(r.time_s);
    h.z_m.insert(h.z_m.end(), r.z_m.begin(), r.z_m.end());
    h.valid.insert(h.valid.end(), r.valid.begin(), r.valid.end());
  }
  a.growth = growth::analyse_interfaces(h, options.analysis);

  // Y(t) = (rho_H - rho_L) phi g lambda_c / (mu_s P) (Eq. 18). Contact stresses exist only for
  // snapshots with contacts: P is NaN for the others.
  a.lambda_c_m = options.lambda_c_m;
  a.lambda_c_source = "given";
  if (!(a.lambda_c_m > 0) && a.growth.growth.kc()) {
    a.lambda_c_m = 1.0 / a.growth.growth.kc()->k_per_m;
    a.lambda_c_source = "spectra (fastest-growing mode)";
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double sf = 0;
  for (const auto& r : rs) {
    a.pressure_interface_pa.push_back(r.with_contacts ? r.pressure_interface_pa : nan);
    sf += r.solid_fraction_bulk;
  }
  a.solid_fraction_mean = sf / static_cast<double>(S);
  std::optional<double> onset;
  if (const auto* kc = a.growth.growth.kc()) onset = kc->onset_s;
  a.yield = theory::yield_series(
      options.analysis.bed, h.time_s, a.pressure_interface_pa, a.lambda_c_m, onset, options.yield);

  if (options.time_average) {
    // Mass-weighted velocity, pressure from the mean stress: for steady or statistically
    // stationary states.
    coarsegrain::TimeAverage prof_avg, map_avg;
    for (const auto& r : rs) {
      prof_avg.add(r.profile);
      map_avg.add(r.map);
    }
    a.profile_average = prof_avg.result();
    a.map_average = map_avg.result();
  }
  return a;
}

}  // namespace fingering::dumps
