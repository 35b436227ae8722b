// fingering dumps: particle dumps of a DEM / CFD-DEM run -> the interface and its growth analysis
// (the same lib/growth as images), coarse-grained fields (Appendix B), pressure profiles
// (Appendix D), void-fraction maps (Fig. C1, 9e) and the yield parameter Y(t) (Eq. 18, Fig. 12).
//
//   fingering dumps data_samples/liggghts/dump.vibrated.txt --dt 1e-5
//       --contacts data_samples/liggghts/pair.vibrated.local --contact-layout "pos id force"
//       --heavy-type 2 --light-type 1 --out d.h5 --summary d.json
//
// Steps: 1. flags and outputs; 2. contacts indexed by step; 3. snapshots streamed one at a time:
// phases, interface, coarse-grained 1D profile and 2D map, pressure at the interface; 4. the
// shared analysis of z(x,t); 5. Y(t) with lambda_c and the onset test against Y_c; 6. outputs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

#include "analysis_flags.hpp"
#include "commands.hpp"
#include "fingering/coarsegrain/analysis.hpp"
#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/imaging/interface.hpp"
#include "fingering/particles/checks.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/dump_local.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/phases/phases.hpp"
#include "fingering/theory/rheology.hpp"

namespace fingering::app {
namespace {

struct DumpsFlags {
  std::vector<std::filesystem::path> inputs;
  std::string format = "auto";
  double dt = 0;
  std::vector<std::filesystem::path> contacts, wall_contacts;
  std::string contact_layout, wall_contact_layout;
  std::vector<int> heavy_types, light_types;
  double radius_threshold_mm = 0, density_threshold = 0;
  std::string interface = "render";
  double render_px_per_mm = 4;
  int wall_px = 10;
  double column_mm = 2, bin_mm = 1;
  std::string cg_kernel = "heaviside";
  double cg_width_mm = 2, cg_dz_mm = 1, cg_cell_mm = 4;
  bool cg_average = false;
  double mu_s = 0.38, lambda_c_mm = 0, yc = 15.7, yc_error = 1.98;
  std::size_t render_keep = 3;
  AnalysisFlags analysis;
  OutputFlags output;
  std::vector<std::string> argv;
};

// Per snapshot results kept until the end (small: profiles, maps, one row of z).
struct SnapshotResult {
  double time_s = 0;
  std::int64_t step = 0;
  std::string source;
  std::vector<double> z_m;
  std::vector<std::uint8_t> valid;
  std::vector<double> x_m;
  double box_width_m = 0;
  coarsegrain::Fields profile;  // 1D in z
  coarsegrain::Fields map;      // 2D in x-z
  double pressure_interface_pa = 0;
  double interface_height_m = 0;
  double solid_fraction_bulk = 0;
  bool with_contacts = false;
  cv::Mat grey;  // rendered slab, kept for a few snapshots only
};

coarsegrain::KernelType kernel_of(const std::string& name) {
  if (name == "gaussian") return coarsegrain::KernelType::Gaussian;
  if (name == "lucy") return coarsegrain::KernelType::Lucy;
  return coarsegrain::KernelType::Heaviside;
}

std::map<std::int64_t, particles::Contacts> read_contacts(
    const std::vector<std::filesystem::path>& files, const std::string& layout,
    particles::ContactKind kind) {
  std::map<std::int64_t, particles::Contacts> by_step;
  particles::DumpLocalOptions o;
  o.layout = particles::ContactLayout::from_keywords(layout, kind);
  for (const auto& f : files) {
    particles::DumpLocalReader reader(f, o);
    particles::Contacts c;
    while (reader.next(c)) {
      if (by_step.count(c.step)) {
        throw InputError(c.source + ": a second contact block for step " +
                         std::to_string(c.step));
      }
      by_step.emplace(c.step, std::move(c));
      c = particles::Contacts{};
    }
  }
  return by_step;
}

// Mean over the interface columns of the 2D pressure map at z(x) (bilinear in the map cells).
double pressure_at_interface(const coarsegrain::Fields& map, const std::vector<double>& x,
                             const std::vector<double>& z_above_lo, double z_lo) {
  const auto& g = map.grid;
  const auto& xc = g.coordinate_m[0];
  const auto& zc = g.coordinate_m[2];
  if (xc.size() < 2 || zc.size() < 2) return 0.0;
  auto locate = [](const Eigen::VectorXd& c, double v, Eigen::Index& i, double& w) {
    const Eigen::Index n = c.size();
    if (v <= c(0)) {
      i = 0;
      w = 0;
      return;
    }
    if (v >= c(n - 1)) {
      i = n - 2;
      w = 1;
      return;
    }
    i = 0;
    while (i + 1 < n - 1 && c(i + 1) < v) ++i;
    w = (v - c(i)) / (c(i + 1) - c(i));
  };
  double sum = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    Eigen::Index ix, iz;
    double wx, wz;
    locate(xc, x[j] + g.region.lo.x(), ix, wx);
    locate(zc, z_above_lo[j] + z_lo, iz, wz);
    auto P = [&](Eigen::Index a, Eigen::Index b) {
      return map.pressure_pa(static_cast<Eigen::Index>(
          g.index(static_cast<int>(a), 0, static_cast<int>(b))));
    };
    sum += (1 - wx) * (1 - wz) * P(ix, iz) + wx * (1 - wz) * P(ix + 1, iz) +
           (1 - wx) * wz * P(ix, iz + 1) + wx * wz * P(ix + 1, iz + 1);
  }
  return x.empty() ? 0.0 : sum / static_cast<double>(x.size());
}

// The region analysed: the simulation box, with x (and y unless periodic) narrowed to where the
// particles are. LIGGGHTS boxes are usually a little larger than the container (mesh walls must
// stay inside), and averaging over the empty margins would dilute phi and sigma and shift the
// box modes. Fixed from the first snapshot, so every snapshot uses the same grids.
particles::Box analysis_region(const particles::Snapshot& s) {
  particles::Box r = s.box;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double rad = s.has_radius() ? s.radius_m[i] : 0.0;
    lo = lo.cwiseMin(s.position_m[i] - Eigen::Vector3d::Constant(rad));
    hi = hi.cwiseMax(s.position_m[i] + Eigen::Vector3d::Constant(rad));
  }
  for (int a = 0; a < 2; ++a) {
    if (s.box.periodic[static_cast<std::size_t>(a)] || s.size() == 0) continue;
    r.lo[a] = std::max(s.box.lo[a], lo[a]);
    r.hi[a] = std::min(s.box.hi[a], hi[a]);
  }
  return r;
}

SnapshotResult process(const particles::Snapshot& s, const particles::Contacts* pair,
                       const particles::Contacts* wall, const DumpsFlags& f,
                       const phases::PhaseRule& rule, const particles::Box& region,
                       bool keep_render) {
  particles::validate_snapshot(s);
  particles::require_columns(s, {"x", "y", "z", "radius"}, "phases and coarse-graining");
  std::vector<particles::Contacts> cs;
  if (pair) cs.push_back(*pair);
  if (wall) cs.push_back(*wall);
  for (const auto& c : cs) particles::check_contacts(c, s);
  SnapshotResult r;
  r.time_s = s.time_s;
  r.step = s.step;
  r.source = s.source;
  const auto heavy = phases::classify(s, rule);
  const auto& box = region;
  // Interface.
  if (f.interface == "particles") {
    const auto pi = phases::particle_interface(s, heavy, f.column_mm * 1e-3, f.bin_mm * 1e-3,
                                               box.lo.x(), box.hi.x(), box.lo.z(), box.hi.z());
    r.x_m = pi.x_m;
    r.z_m = pi.z_m;
    r.valid = pi.valid;
    r.box_width_m = box.hi.x() - box.lo.x();
  } else {
    phases::RenderOptions ro;
    ro.px_per_m = f.render_px_per_mm * 1e3;
    ro.x_lo = box.lo.x();
    ro.x_hi = box.hi.x();
    ro.z_lo = box.lo.z();
    ro.z_hi = box.hi.z();
    // One rendering serves the mask and, for figures, the grey image.
    const cv::Mat grey = phases::render_grey(s, heavy, ro);
    const cv::Mat mask = phases::heavy_mask_from_grey(grey);
    imaging::ExtractOptions eo;
    eo.px_per_m = ro.px_per_m;
    eo.wall_px = f.wall_px;
    const auto in = imaging::interface_from_mask(mask, eo);
    r.x_m = in.x_m;
    r.z_m = in.z_m;
    for (auto st : in.state) r.valid.push_back(st == imaging::ColumnState::kOk ? 1 : 0);
    r.box_width_m = in.box_width_m;
    if (keep_render) r.grey = grey;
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
    throw InputError(s.source + ": no interface between heavy and light particles (check "
                                "--heavy-type/--light-type)");
  }
  r.interface_height_m = zsum / static_cast<double>(zn);

  // Coarse-graining: 1D profile over z and 2D x-z map.
  r.with_contacts = !cs.empty();
  coarsegrain::Options co;
  co.kernel = kernel_of(f.cg_kernel);
  co.width_m = f.cg_width_mm * 1e-3;
  co.periodic = s.box.periodic;
  co.grid.region = box;
  co.threads = 2;
  co.grid.axes = {false, false, true};
  co.grid.cells = {1, 1, std::max(4, static_cast<int>(std::lround((box.hi.z() - box.lo.z()) /
                                                                   (f.cg_dz_mm * 1e-3))))};
  r.profile = coarsegrain::coarse_grain(s, cs, co);
  co.grid.axes = {true, false, true};
  co.grid.cells = {std::max(2, static_cast<int>(std::lround((box.hi.x() - box.lo.x()) /
                                                             (f.cg_cell_mm * 1e-3)))),
                   1,
                   std::max(2, static_cast<int>(std::lround((box.hi.z() - box.lo.z()) /
                                                             (f.cg_cell_mm * 1e-3))))};
  r.map = coarsegrain::coarse_grain(s, cs, co);
  r.pressure_interface_pa = pressure_at_interface(r.map, r.x_m, r.z_m, box.lo.z());
  r.solid_fraction_bulk = coarsegrain::solid_fraction_bulk(r.profile).mean;
  return r;
}

std::vector<double> flatten(const std::vector<SnapshotResult>& rs,
                            const coarsegrain::ScalarField coarsegrain::Fields::*field,
                            bool use_map) {
  std::vector<double> out;
  for (const auto& r : rs) {
    const auto& v = (use_map ? r.map : r.profile).*field;
    out.insert(out.end(), v.data(), v.data() + v.size());
  }
  return out;
}

int run_dumps(const DumpsFlags& f) {
  // 1. Flags and outputs.
  check_outputs(f.output);
  const growth::AnalysisOptions analysis = analysis_options(f.analysis);
  phases::PhaseRule rule;
  rule.heavy_types = f.heavy_types;
  rule.light_types = f.light_types;
  rule.radius_threshold_m = f.radius_threshold_mm * 1e-3;
  rule.density_threshold_kg_m3 = f.density_threshold;
  if (rule.heavy_types.empty() && rule.light_types.empty() && rule.radius_threshold_m <= 0 &&
      rule.density_threshold_kg_m3 <= 0) {
    throw InputError("--heavy-type/--light-type: required (or --radius-threshold-mm or "
                     "--density-threshold) to tell heavy from light particles");
  }
  if (!(f.cg_width_mm > 0) || !(f.cg_dz_mm > 0) || !(f.cg_cell_mm > 0)) {
    throw InputError("--cg-width-mm/--cg-dz-mm/--cg-cell-mm: expected positive lengths");
  }
  if (!(f.mu_s > 0)) throw InputError("--mu-s: expected a positive friction coefficient");
  if (f.lambda_c_mm < 0) throw InputError("--lambda-c-mm: expected a positive wavelength");

  // 2. Contacts by step.
  const auto pairs = read_contacts(f.contacts, f.contact_layout, particles::ContactKind::pair);
  const auto walls =
      read_contacts(f.wall_contacts, f.wall_contact_layout, particles::ContactKind::wall);

  // 3. Snapshots, streamed.
  std::vector<SnapshotResult> results;
  std::vector<std::string> inputs;
  Progress progress("snapshots", 0, Progress::terminal_enabled(f.output.quiet));
  std::optional<particles::Box> region;
  auto handle = [&](const particles::Snapshot& s, const particles::Contacts* pair) {
    if (!region) region = analysis_region(s);
    const auto w = walls.find(s.step);
    results.push_back(process(s, pair, w == walls.end() ? nullptr : &w->second, f, rule, *region,
                              true));
    progress.advance();
  };
  for (const auto& path : f.inputs) {
    const auto fmt = f.format == "auto" ? particles::detect_format(path)
                                        : particles::parse_particle_format(f.format, "--format");
    inputs.push_back(path.string());
    if (fmt == particles::ParticleFormat::dump_local) {
      throw InputError(path.string() + ": a dump local (contacts) file; pass it with --contacts "
                                       "or --wall-contacts");
    }
    if (fmt == particles::ParticleFormat::hdf5) {
      particles::Hdf5SnapshotReader reader(path);
      particles::Snapshot s;
      particles::Contacts c;
      while (reader.next(s, &c)) {
        handle(s, c.size() ? &c : nullptr);
        c = particles::Contacts{};
      }
    } else {
      particles::DumpCustomOptions o;
      o.timestep_s = f.dt;
      particles::DumpCustomReader reader(path, o);
      particles::Snapshot s;
      while (reader.next(s)) {
        const auto p = pairs.find(s.step);
        handle(s, p == pairs.end() ? nullptr : &p->second);
      }
    }
  }
  progress.finish();
  for (const auto& c : f.contacts) inputs.push_back(c.string());
  for (const auto& c : f.wall_contacts) inputs.push_back(c.string());
  if (results.size() < 2) {
    throw InputError("dumps: " + std::to_string(results.size()) +
                     " snapshot(s); the growth analysis needs a time series");
  }
  // Shells sort dump.10000 before dump.2000: order by time.
  std::stable_sort(results.begin(), results.end(),
                   [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  for (std::size_t i = 1; i < results.size(); ++i) {
    if (!(results[i].time_s > results[i - 1].time_s)) {
      throw InputError(results[i].source + ": snapshot time " +
                       std::to_string(results[i].time_s) +
                       " s repeats an earlier one (pass --dt, or one copy of each step)");
    }
    if (results[i].x_m.size() != results[0].x_m.size() ||
        !(results[i].map.grid == results[0].map.grid) ||
        !(results[i].profile.grid == results[0].profile.grid)) {
      throw InputError(results[i].source + ": the box differs from " + results[0].source +
                       "; analyse one run at a time");
    }
  }

  // 4. The shared analysis of z(x, t).
  InterfaceHistory h;
  h.x_m = results[0].x_m;
  h.box_width_m = results[0].box_width_m;
  for (const auto& r : results) {
    h.time_s.push_back(r.time_s);
    h.z_m.insert(h.z_m.end(), r.z_m.begin(), r.z_m.end());
    h.valid.insert(h.valid.end(), r.valid.begin(), r.valid.end());
  }
  const growth::InterfaceAnalysis a = growth::analyse_interfaces(h, analysis);

  // 5. Yield parameter Y(t) = (rho_H - rho_L) phi g lambda_c / (mu_s P) (Eq. 18).
  double lambda_c = f.lambda_c_mm * 1e-3;
  std::string lambda_source = "--lambda-c-mm";
  if (lambda_c <= 0 && a.growth.kc()) {
    lambda_c = 1.0 / a.growth.kc()->k_per_m;
    lambda_source = "spectra (fastest-growing mode)";
  }
  // Contact stresses exist only for snapshots with contact dumps: P, tau_y and Y are reported
  // for those, and as missing (null in JSON, NaN beside a flag in results.h5) for the others.
  std::vector<double> P, Y, tau, zi, sfb, tY;
  std::vector<std::uint8_t> has_p;
  bool any_contacts = false;
  for (const auto& r : results) {
    zi.push_back(r.interface_height_m * 1e3);
    sfb.push_back(r.solid_fraction_bulk);
    has_p.push_back(r.with_contacts ? 1 : 0);
    any_contacts = any_contacts || r.with_contacts;
  }
  std::string yield_note;
  if (!any_contacts) {
    yield_note = "no contact forces for any snapshot (--contacts): no contact stress, no yield "
                 "parameter";
  } else if (!(lambda_c > 0)) {
    yield_note = "no characteristic wavelength (no mode grew; give --lambda-c-mm)";
  }
  const bool yield_ok = any_contacts && lambda_c > 0;
  nlohmann::json P_json = nlohmann::json::array(), Y_json = nlohmann::json::array();
  for (const auto& r : results) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double p = r.with_contacts ? r.pressure_interface_pa : nan;
    const double t = r.with_contacts ? theory::yield_stress(p, f.mu_s) : nan;
    const double y = (r.with_contacts && yield_ok && t > 0)
                         ? theory::yield_parameter(analysis.bed, lambda_c, t)
                         : nan;
    P.push_back(p);
    tau.push_back(t);
    Y.push_back(y);
    P_json.push_back(std::isfinite(p) ? nlohmann::json(p) : nlohmann::json(nullptr));
    Y_json.push_back(std::isfinite(y) ? nlohmann::json(y) : nlohmann::json(nullptr));
  }
  // Y at the onset: linear interpolation in time between the snapshots that have Y.
  nlohmann::json yield_at_onset = nullptr;
  std::string onset_verdict;
  std::vector<double> ty, yy;
  for (std::size_t i = 0; i < Y.size(); ++i) {
    if (std::isfinite(Y[i])) {
      ty.push_back(h.time_s[i]);
      yy.push_back(Y[i]);
    }
  }
  if (yield_ok && a.growth.kc() && !yy.empty()) {
    const double ton = a.growth.kc()->onset_s;
    double y = yy.front();
    if (ton >= ty.back()) {
      y = yy.back();
    } else if (ton > ty.front()) {
      std::size_t i = 1;
      while (ty[i] < ton) ++i;
      const double w = (ton - ty[i - 1]) / (ty[i] - ty[i - 1]);
      y = (1 - w) * yy[i - 1] + w * yy[i];
    }
    yield_at_onset = y;
    onset_verdict = y >= f.yc - f.yc_error ? "consistent with Y_c (fingers grow once Y > Y_c)"
                                           : "below Y_c - error: growth below the critical value";
  } else if (yield_ok) {
    onset_verdict = "no onset (no mode grew); Y(t) reported against Y_c";
  }
  double sf_mean = std::accumulate(sfb.begin(), sfb.end(), 0.0) / static_cast<double>(sfb.size());

  // 6. Outputs.
  results::Provenance prov;
  prov.kind = "dumps";
  prov.command_line = f.argv;
  prov.inputs = inputs;
  prov.parameters = to_json(f.analysis);
  prov.parameters.update({{"dt_s", f.dt},
                          {"format", f.format},
                          {"heavy_types", f.heavy_types},
                          {"light_types", f.light_types},
                          {"radius_threshold_mm", f.radius_threshold_mm},
                          {"density_threshold_kg_m3", f.density_threshold},
                          {"interface", f.interface},
                          {"render_px_per_mm", f.render_px_per_mm},
                          {"wall_px", f.wall_px},
                          {"cg_kernel", f.cg_kernel},
                          {"cg_width_mm", f.cg_width_mm},
                          {"cg_dz_mm", f.cg_dz_mm},
                          {"cg_cell_mm", f.cg_cell_mm},
                          {"cg_average", f.cg_average},
                          {"mu_s", f.mu_s},
                          {"Y_c", f.yc},
                          {"Y_c_error", f.yc_error}});
  nlohmann::json extra = {{"snapshots", results.size()},
                          {"solid_fraction_bulk", sf_mean},
                          {"pressure_interface_pa", P_json},
                          {"interface_height_mm", zi},
                          {"yield_parameter", Y_json},
                          {"yield_at_onset", yield_at_onset},
                          {"Y_c", f.yc},
                          {"Y_c_error", f.yc_error},
                          {"lambda_c_for_yield_mm", lambda_c > 0 ? nlohmann::json(lambda_c * 1e3)
                                                                 : nlohmann::json(nullptr)},
                          {"yield_note", yield_ok ? onset_verdict : yield_note}};
  const std::size_t S = results.size();
  write_outputs(
      f.output, prov, h, a, analysis,
      [&](const results::Group& root, const results::Group&) {
        results::Group fields = root.group("fields");
        fields.attr("kernel", f.cg_kernel);
        fields.attr("width_mm", f.cg_width_mm);
        fields.attr("meaning", std::string("coarse-grained fields (Weinhart et al.; Appendix B); "
                                           "profile = average over x and y, map = average over y"));
        fields.write("time_s", h.time_s, "s");
        // /interface is measured from this corner (left wall, bottom); fields use the dump's
        // coordinates.
        fields.attr("region_lo_x_mm", results[0].map.grid.region.lo.x() * 1e3);
        fields.attr("region_lo_z_mm", results[0].map.grid.region.lo.z() * 1e3);
        fields.attr("region_hi_x_mm", results[0].map.grid.region.hi.x() * 1e3);
        fields.attr("region_hi_z_mm", results[0].map.grid.region.hi.z() * 1e3);
        const auto& pz = results[0].profile.grid.coordinate_m[2];
        std::vector<double> zmm(pz.data(), pz.data() + pz.size());
        for (double& v : zmm) v *= 1e3;
        const std::size_t Z = zmm.size();
        {
          results::Group prof = fields.group("profile");
          prof.write("z_mm", zmm, "mm");
          using F = coarsegrain::Fields;
          prof.write_array("solid_fraction", flatten(results, &F::solid_fraction, false), {S, Z}, "1");
          prof.write_array("density_kg_m3", flatten(results, &F::density_kg_per_m3, false), {S, Z},
                     "kg/m^3");
          prof.write_array("pressure_pa", flatten(results, &F::pressure_pa, false), {S, Z}, "Pa",
                     "P = tr(sigma)/3, kinetic + contact, [snapshot, z]");
          std::vector<double> szz, vz, phi_h, phi_l;
          for (const auto& r : results) {
            const auto& pf = r.profile;
            for (Eigen::Index i = 0; i < pf.stress_pa.rows(); ++i) {
              szz.push_back(pf.stress_pa(i, coarsegrain::component(2, 2)));
              vz.push_back(pf.velocity_m_per_s(i, 2));
            }
          }
          prof.write_array("stress_zz_pa", szz, {S, Z}, "Pa", "compression positive");
          prof.write_array("velocity_z_m_s", vz, {S, Z}, "m/s");
          for (const auto& [type, _] : results[0].profile.solid_fraction_by_type) {
            std::vector<double> v;
            for (const auto& r : results) {
              const auto it = r.profile.solid_fraction_by_type.find(type);
              for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(Z); ++i) {
                v.push_back(it == r.profile.solid_fraction_by_type.end() ? 0.0 : it->second(i));
              }
            }
            prof.write_array("solid_fraction_type_" + std::to_string(type), v, {S, Z}, "1");
          }
        }
        {
          results::Group map = fields.group("map");
          const auto& g = results[0].map.grid;
          std::vector<double> xm(g.coordinate_m[0].data(),
                                 g.coordinate_m[0].data() + g.coordinate_m[0].size());
          std::vector<double> zm(g.coordinate_m[2].data(),
                                 g.coordinate_m[2].data() + g.coordinate_m[2].size());
          for (double& v : xm) v *= 1e3;
          for (double& v : zm) v *= 1e3;
          map.write("x_mm", xm, "mm");
          map.write("z_mm", zm, "mm");
          // Fields are stored x fastest: [snapshot, z, x].
          using F = coarsegrain::Fields;
          const std::vector<std::size_t> dims = {S, zm.size(), xm.size()};
          map.write_array("solid_fraction", flatten(results, &F::solid_fraction, true), dims, "1",
                    "[snapshot, z, x]; void fraction = 1 - this");
          map.write_array("pressure_pa", flatten(results, &F::pressure_pa, true), dims, "Pa",
                    "[snapshot, z, x]");
        }
        if (f.cg_average) {
          // Time average over every snapshot (mass-weighted velocity, pressure from the mean
          // stress), for steady or statistically stationary states.
          coarsegrain::TimeAverage prof_avg, map_avg;
          for (const auto& r : results) {
            prof_avg.add(r.profile);
            map_avg.add(r.map);
          }
          const coarsegrain::Fields pa = prof_avg.result(), ma = map_avg.result();
          results::Group avg = fields.group("average");
          avg.attr("snapshots", static_cast<std::int64_t>(S));
          std::vector<double> phi(pa.solid_fraction.data(),
                                  pa.solid_fraction.data() + pa.solid_fraction.size());
          std::vector<double> pp(pa.pressure_pa.data(), pa.pressure_pa.data() + pa.pressure_pa.size());
          avg.write("profile_solid_fraction", phi, "1", "time-averaged phi(z) on profile/z_mm");
          avg.write("profile_pressure_pa", pp, "Pa", "time-averaged P(z) on profile/z_mm");
          std::vector<double> mphi(ma.solid_fraction.data(),
                                   ma.solid_fraction.data() + ma.solid_fraction.size());
          std::vector<double> mp(ma.pressure_pa.data(), ma.pressure_pa.data() + ma.pressure_pa.size());
          const auto& g = results[0].map.grid;
          const std::vector<std::size_t> dims2 = {static_cast<std::size_t>(g.n[2]),
                                                  static_cast<std::size_t>(g.n[0])};
          avg.write_array("map_solid_fraction", mphi, dims2, "1", "[z, x] on map/z_mm, map/x_mm");
          avg.write_array("map_pressure_pa", mp, dims2, "Pa", "[z, x]");
        }
        results::Group y = root.group("yield");
        y.attr("mu_s", f.mu_s);
        y.attr("Y_c", f.yc);
        y.attr("Y_c_error", f.yc_error);
        y.attr("lambda_c_mm", lambda_c * 1e3);
        y.attr("lambda_c_source", lambda_source);
        y.attr("note", yield_ok ? onset_verdict : yield_note);
        if (yield_at_onset.is_number()) {
          y.attr("yield_at_onset", yield_at_onset.get<double>());
          y.attr("onset_s", a.growth.kc()->onset_s);
        }
        y.write("time_s", h.time_s, "s");
        y.write("interface_height_mm", zi, "mm", "mean interface height");
        y.write("pressure_interface_pa", P, "Pa",
                "mean over x of P at the interface; NaN where the snapshot had no contacts");
        const std::vector<std::int64_t> has_p64(has_p.begin(), has_p.end());
        y.write("has_contacts", has_p64, "1 where contact forces were given");
        y.write("tau_y_pa", tau, "Pa", "mu_s P (Eq. 17)");
        y.write("yield_parameter", Y, "1", "Eq. (18); NaN where not available");
        y.write("solid_fraction_bulk", sfb, "1");
        // A few rendered snapshots (first, middle, last) for figures (Fig. 2).
        std::vector<std::size_t> keep = {0, S / 2, S - 1};
        keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
        if (!results[0].grey.empty()) {
          results::Group rg = root.group("render");
          const cv::Mat& g0 = results[0].grey;
          std::vector<std::uint8_t> px;
          std::vector<double> t;
          for (auto i : keep) {
            const cv::Mat& g = results[i].grey;
            for (int row = 0; row < g.rows; ++row) {
              px.insert(px.end(), g.ptr<std::uint8_t>(row), g.ptr<std::uint8_t>(row) + g.cols);
            }
            t.push_back(results[i].time_s);
          }
          rg.write_array("grey", px,
                   std::vector<std::size_t>{keep.size(), static_cast<std::size_t>(g0.rows),
                                            static_cast<std::size_t>(g0.cols)},
                   "slab seen along y: heavy 200, light 50, empty 0; row 0 = top");
          rg.write("time_s", t, "s");
          rg.attr("px_per_mm", f.render_px_per_mm);
        }
      },
      extra);
  print_analysis(a, f.output);
  if (!f.output.quiet) {
    std::printf("snapshots              %zu\n", S);
    std::printf("bulk solid fraction    %.3f\n", sf_mean);
    if (!yy.empty()) {
      std::printf("Y(t)                   %.3g ... %.3g at %zu snapshots (lambda_c %.4g mm from %s)\n",
                  *std::min_element(yy.begin(), yy.end()), *std::max_element(yy.begin(), yy.end()),
                  yy.size(), lambda_c * 1e3, lambda_source.c_str());
    }
    if (yield_at_onset.is_number()) {
      std::printf("Y at onset             %.3g vs Y_c %.3g +- %.3g: %s\n",
                  yield_at_onset.get<double>(), f.yc, f.yc_error, onset_verdict.c_str());
    } else if (!yield_ok) {
      std::printf("yield parameter        %s\n", yield_note.c_str());
    }
    std::printf("wrote                  %s\n", f.output.out.c_str());
  }
  return 0;
}

}  // namespace

void register_dumps(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<DumpsFlags>();
  CLI::App* cmd = app.add_subcommand(
      "dumps", "particle dumps -> interface, growth, coarse-grained fields, pressure, Y(t)");
  cmd->add_option("inputs", f->inputs,
                  "LIGGGHTS/LAMMPS dump custom text files or fingering HDF5 snapshot files")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--format", f->format, "auto, dump_custom or hdf5")
      ->check(CLI::IsMember({"auto", "dump_custom", "hdf5"}))
      ->capture_default_str();
  cmd->add_option("--dt", f->dt, "DEM time step, s: time = step * dt (unless a time column)");
  cmd->add_option("--contacts", f->contacts, "dump local files of compute pair/gran/local")
      ->check(CLI::ExistingFile);
  cmd->add_option("--contact-layout", f->contact_layout,
                  "keywords given to compute pair/gran/local, e.g. \"pos id force\" (empty: "
                  "the compute's defaults)");
  cmd->add_option("--wall-contacts", f->wall_contacts,
                  "dump local files of compute wall/gran/local")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wall-contact-layout", f->wall_contact_layout,
                  "keywords given to compute wall/gran/local (empty: defaults)");
  cmd->add_option("--heavy-type", f->heavy_types, "particle types of the heavy phase");
  cmd->add_option("--light-type", f->light_types, "particle types of the light phase");
  cmd->add_option("--radius-threshold-mm", f->radius_threshold_mm,
                  "or: heavy if radius below this, mm");
  cmd->add_option("--density-threshold", f->density_threshold,
                  "or: heavy if density above this, kg/m^3");
  cmd->add_option("--interface", f->interface,
                  "render (slab rendered to an image, then the image rules) or particles "
                  "(heavy fraction crossing 0.5 per column)")
      ->check(CLI::IsMember({"render", "particles"}))
      ->capture_default_str();
  cmd->add_option("--render-px-per-mm", f->render_px_per_mm, "rendering resolution")
      ->capture_default_str();
  cmd->add_option("--wall-px", f->wall_px, "rendered columns disregarded at each side wall")
      ->capture_default_str();
  cmd->add_option("--column-mm", f->column_mm, "column width of --interface particles, mm")
      ->capture_default_str();
  cmd->add_option("--bin-mm", f->bin_mm, "bin height of --interface particles, mm")
      ->capture_default_str();
  cmd->add_option("--cg-kernel", f->cg_kernel, "heaviside, gaussian or lucy")
      ->check(CLI::IsMember({"heaviside", "gaussian", "lucy"}))
      ->capture_default_str();
  cmd->add_option("--cg-width-mm", f->cg_width_mm, "coarse-graining width w, mm")
      ->capture_default_str();
  cmd->add_option("--cg-dz-mm", f->cg_dz_mm, "spacing of the z profile, mm")
      ->capture_default_str();
  cmd->add_option("--cg-cell-mm", f->cg_cell_mm, "cell size of the x-z map, mm")
      ->capture_default_str();
  cmd->add_flag("--cg-average", f->cg_average,
               "also store the time average of the fields over all snapshots");
  cmd->add_option("--mu-s", f->mu_s, "static bulk friction mu_s for tau_y = mu_s P (Eq. 17)")
      ->capture_default_str();
  cmd->add_option("--lambda-c-mm", f->lambda_c_mm,
                  "characteristic wavelength for Y, mm (default: from the spectra)");
  cmd->add_option("--yc", f->yc, "critical yield parameter Y_c")->capture_default_str();
  cmd->add_option("--yc-error", f->yc_error, "uncertainty of Y_c")->capture_default_str();
  add_analysis_flags(*cmd, f->analysis);
  add_output_flags(*cmd, f->output);
  cmd->callback([f, &run, argv] {
    f->argv = argv;
    run = [f] { return run_dumps(*f); };
  });
}

}  // namespace fingering::app
