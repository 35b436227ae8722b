#include "fingering/results/dumps_io.hpp"

#include <cmath>

#include "fingering/core/units.hpp"

namespace fingering::results {
namespace {

using coarsegrain::Fields;

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// One field of every snapshot, flattened snapshot after snapshot.
std::vector<double> stacked(const dumps::Analysis& a,
                            const coarsegrain::ScalarField Fields::*field,
                            bool use_map) {
  std::vector<double> out;
  for (const auto& r : a.snapshots) {
    const auto& v = (use_map ? r.map : r.profile).*field;
    out.insert(out.end(), v.data(), v.data() + v.size());
  }
  return out;
}

std::vector<double> values(const coarsegrain::ScalarField& f) {
  return {f.data(), f.data() + f.size()};
}

// The run's own gas void fraction (coupled runs): [snapshot, z, x] on the gas grid, averaged
// over y. The grid rides on the vibrating container, so its bottom is given per snapshot.
void write_gas(const Group& fields, const dumps::Analysis& a) {
  const auto& rs = a.snapshots;
  if (rs.empty() || rs[0].gas.empty()) return;
  const auto& g0 = rs[0].gas;
  Group gas = fields.group("gas");
  gas.attr("meaning",
           std::string("gas void fraction epsilon_f of the coupled run (particles.h5 gas/), on "
                       "the CFD grid, averaged over y"));
  gas.attr("cell_x_mm", units::m_to_mm(g0.dx_m));
  gas.attr("cell_z_mm", units::m_to_mm(g0.dz_m));
  std::vector<double> x, z, z0, eps;
  for (int i = 0; i < g0.nx; ++i) x.push_back(units::m_to_mm(g0.x0_m + (i + 0.5) * g0.dx_m));
  for (int k = 0; k < g0.nz; ++k) z.push_back(units::m_to_mm((k + 0.5) * g0.dz_m));
  for (const auto& r : rs) {
    z0.push_back(units::m_to_mm(r.gas.z0_m));
    eps.insert(eps.end(), r.gas.void_fraction.begin(), r.gas.void_fraction.end());
  }
  gas.write("x_mm", x, "mm", "cell centres, dump coordinates");
  gas.write("z_mm", z, "mm", "cell centres above the grid's bottom");
  gas.write(
      "grid_bottom_z_mm", z0, "mm", "per snapshot, dump coordinates (moves with the container)");
  gas.write_array("void_fraction",
                  eps,
                  {rs.size(), static_cast<std::size_t>(g0.nz), static_cast<std::size_t>(g0.nx)},
                  "1",
                  "[snapshot, z, x]; times in fields/time_s");
}

void write_fields(const Group& root, const dumps::Analysis& a, const dumps::Options& o) {
  const auto& rs = a.snapshots;
  const std::size_t S = rs.size();
  Group fields = root.group("fields");
  fields.attr("kernel", std::string(coarsegrain::to_string(o.snapshot.kernel)));
  fields.attr("width_mm", units::m_to_mm(o.snapshot.cg_width_m));
  fields.attr("meaning",
              std::string("coarse-grained fields (Weinhart et al.; Appendix B); "
                          "profile = average over x and y, map = average over y"));
  fields.write("time_s", a.history.time_s, "s");
  // /interface is measured from this corner (left wall, bottom); fields use the dump's
  // coordinates.
  const auto& region = rs[0].map.grid.region;
  fields.attr("region_lo_x_mm", units::m_to_mm(region.lo.x()));
  fields.attr("region_lo_z_mm", units::m_to_mm(region.lo.z()));
  fields.attr("region_hi_x_mm", units::m_to_mm(region.hi.x()));
  fields.attr("region_hi_z_mm", units::m_to_mm(region.hi.z()));
  const auto zmm = units::m_to_mm(rs[0].profile.grid.coordinate_m[2]);
  const std::size_t Z = zmm.size();
  {
    Group prof = fields.group("profile");
    prof.write("z_mm", zmm, "mm");
    prof.write_array("solid_fraction", stacked(a, &Fields::solid_fraction, false), {S, Z}, "1");
    prof.write_array(
        "density_kg_m3", stacked(a, &Fields::density_kg_per_m3, false), {S, Z}, "kg/m^3");
    prof.write_array("pressure_pa",
                     stacked(a, &Fields::pressure_pa, false),
                     {S, Z},
                     "Pa",
                     "P = tr(sigma)/3, kinetic + contact, [snapshot, z]");
    std::vector<double> szz, vz;
    for (const auto& r : rs) {
      const auto& pf = r.profile;
      for (Eigen::Index i = 0; i < pf.stress_pa.rows(); ++i) {
        szz.push_back(pf.stress_pa(i, coarsegrain::component(2, 2)));
        vz.push_back(pf.velocity_m_per_s(i, 2));
      }
    }
    prof.write_array("stress_zz_pa", szz, {S, Z}, "Pa", "compression positive");
    prof.write_array("velocity_z_m_s", vz, {S, Z}, "m/s");
    for (const auto& [type, _] : rs[0].profile.solid_fraction_by_type) {
      std::vector<double> v;
      for (const auto& r : rs) {
        const auto it = r.profile.solid_fraction_by_type.find(type);
        for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(Z); ++i) {
          v.push_back(it == r.profile.solid_fraction_by_type.end() ? 0.0 : it->second(i));
        }
      }
      prof.write_array("solid_fraction_type_" + std::to_string(type), v, {S, Z}, "1");
    }
  }
  const auto& g = rs[0].map.grid;
  const auto xm = units::m_to_mm(g.coordinate_m[0]);
  const auto zm = units::m_to_mm(g.coordinate_m[2]);
  {
    Group map = fields.group("map");
    map.write("x_mm", xm, "mm");
    map.write("z_mm", zm, "mm");
    // Fields are stored x fastest: [snapshot, z, x].
    const std::vector<std::size_t> dims = {S, zm.size(), xm.size()};
    map.write_array("solid_fraction",
                    stacked(a, &Fields::solid_fraction, true),
                    dims,
                    "1",
                    "[snapshot, z, x]; void fraction = 1 - this");
    map.write_array(
        "pressure_pa", stacked(a, &Fields::pressure_pa, true), dims, "Pa", "[snapshot, z, x]");
  }
  write_gas(fields, a);
  if (a.profile_average && a.map_average) {
    const Fields& pa = *a.profile_average;
    const Fields& ma = *a.map_average;
    Group avg = fields.group("average");
    avg.attr("snapshots", static_cast<std::int64_t>(S));
    avg.write("profile_solid_fraction",
              values(pa.solid_fraction),
              "1",
              "time-averaged phi(z) on profile/z_mm");
    avg.write(
        "profile_pressure_pa", values(pa.pressure_pa), "Pa", "time-averaged P(z) on profile/z_mm");
    const std::vector<std::size_t> dims2 = {static_cast<std::size_t>(g.n[2]),
                                            static_cast<std::size_t>(g.n[0])};
    avg.write_array("map_solid_fraction",
                    values(ma.solid_fraction),
                    dims2,
                    "1",
                    "[z, x] on map/z_mm, map/x_mm");
    avg.write_array("map_pressure_pa", values(ma.pressure_pa), dims2, "Pa", "[z, x]");
  }
}

void write_yield(const Group& root, const dumps::Analysis& a, const dumps::Options& o) {
  Group y = root.group("yield");
  y.attr("mu_s", o.yield.mu_s);
  y.attr("Y_c", o.yield.Y_c);
  y.attr("Y_c_error", o.yield.Y_c_error);
  y.attr("lambda_c_mm", units::m_to_mm(a.lambda_c_m));
  y.attr("lambda_c_source", a.lambda_c_source);
  y.attr("note", a.yield.note);
  if (a.yield.yield_at_onset) {
    y.attr("yield_at_onset", *a.yield.yield_at_onset);
    y.attr("onset_s", a.growth.growth.kc()->onset_s);
  }
  std::vector<double> zi, sfb;
  std::vector<std::int64_t> has_p;
  for (const auto& r : a.snapshots) {
    zi.push_back(units::m_to_mm(r.interface_height_m));
    sfb.push_back(r.solid_fraction_bulk);
    has_p.push_back(r.with_contacts ? 1 : 0);
  }
  y.write("time_s", a.history.time_s, "s");
  y.write("interface_height_mm", zi, "mm", "mean interface height");
  y.write("pressure_interface_pa",
          a.pressure_interface_pa,
          "Pa",
          "mean over x of P at the interface; NaN where the snapshot had no contacts");
  y.write("has_contacts", has_p, "1 where contact forces were given");
  y.write("tau_y_pa", a.yield.tau_y_pa, "Pa", "mu_s P (Eq. 17)");
  y.write("yield_parameter", a.yield.yield_parameter, "1", "Eq. (18); NaN where not available");
  y.write("solid_fraction_bulk", sfb, "1");
}

void write_render(const Group& root, const dumps::Analysis& a, const dumps::Options& o) {
  if (a.kept_renders.empty() || a.snapshots[a.kept_renders[0]].grey.empty()) return;
  Group rg = root.group("render");
  const cv::Mat& g0 = a.snapshots[a.kept_renders[0]].grey;
  std::vector<std::uint8_t> px;
  std::vector<double> t;
  for (auto i : a.kept_renders) {
    const cv::Mat& g = a.snapshots[i].grey;
    for (int row = 0; row < g.rows; ++row) {
      px.insert(px.end(), g.ptr<std::uint8_t>(row), g.ptr<std::uint8_t>(row) + g.cols);
    }
    t.push_back(a.snapshots[i].time_s);
  }
  rg.write_array("grey",
                 px,
                 std::vector<std::size_t>{a.kept_renders.size(),
                                          static_cast<std::size_t>(g0.rows),
                                          static_cast<std::size_t>(g0.cols)},
                 "slab seen along y: heavy 200, light 50, empty 0; row 0 = top");
  rg.write("time_s", t, "s");
  rg.attr("px_per_mm", units::per_m_to_per_mm(o.snapshot.render_px_per_m));
}

}  // namespace

nlohmann::json dumps_summary(const dumps::Analysis& a, const dumps::Options& o) {
  nlohmann::json P = nlohmann::json::array(), Y = nlohmann::json::array(),
                 zi = nlohmann::json::array();
  for (std::size_t i = 0; i < a.snapshots.size(); ++i) {
    P.push_back(finite_or_null(a.pressure_interface_pa[i]));
    Y.push_back(finite_or_null(a.yield.yield_parameter[i]));
    zi.push_back(units::m_to_mm(a.snapshots[i].interface_height_m));
  }
  return {
      {"snapshots", a.snapshots.size()},
      {"solid_fraction_bulk", a.solid_fraction_mean},
      {"pressure_interface_pa", P},
      {"interface_height_mm", zi},
      {"yield_parameter", Y},
      {"yield_at_onset",
       a.yield.yield_at_onset ? nlohmann::json(*a.yield.yield_at_onset) : nlohmann::json(nullptr)},
      {"Y_c", o.yield.Y_c},
      {"Y_c_error", o.yield.Y_c_error},
      {"lambda_c_for_yield_mm",
       a.lambda_c_m > 0 ? nlohmann::json(units::m_to_mm(a.lambda_c_m)) : nlohmann::json(nullptr)},
      {"yield_note", a.yield.note},
      {"unmatched_contact_steps", a.unmatched_contact_steps},
      {"heavy_below_light_at_start", a.heavy_below_light_at_start}};
}

void write_dumps(const OutputPaths& paths,
                 const Provenance& provenance,
                 const dumps::Analysis& a,
                 const dumps::Options& o) {
  write_results(
      paths,
      provenance,
      a.history,
      a.growth,
      o.analysis,
      [&](const Group& root, const Group&) {
        write_fields(root, a, o);
        write_yield(root, a, o);
        write_render(root, a, o);
      },
      dumps_summary(a, o));
}

}  // namespace fingering::results
