#include "fingering/results/fluidisation_io.hpp"

#include <cmath>
#include <vector>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/units.hpp"

namespace fingering::results {
namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

}  // namespace

nlohmann::json fluidisation_summary(const coupling::FluidisationCurve& c) {
  nlohmann::json points = nlohmann::json::array();
  for (const coupling::FluidisationPoint& p : c.points) {
    points.push_back({{"u_m_per_s", p.u_m_per_s},
                      {"fixed_bed", p.fixed_bed},
                      {"pressure_drop_pa", p.pressure_drop_pa},
                      {"pressure_drop_per_weight", p.pressure_drop_pa / c.weight_per_area_pa},
                      {"distributor_pa", p.distributor_pa},
                      {"momentum_rate_pa", p.momentum_rate_pa}});
  }
  return {{"kind", "fluidisation"},
          {"particles", c.particles},
          {"diameter_mm", units::m_to_mm(c.diameter_m)},
          {"density_kg_m3", c.density_kg_per_m3},
          {"weight_per_area_pa", c.weight_per_area_pa},
          {"bed_void_fraction_top", c.bed_void_fraction_top},
          {"bed_void_fraction_grid", c.bed_void_fraction_grid},
          {"u_mf_sweep_m_per_s", number_or_null(c.u_mf_sweep_m_per_s)},
          {"u_mf_koch_hill_m_per_s", number_or_null(c.u_mf_koch_hill_m_per_s)},
          {"u_mf_koch_hill_04_m_per_s", number_or_null(c.u_mf_koch_hill_04_m_per_s)},
          {"u_mf_wen_yu_m_per_s", number_or_null(c.u_mf_wen_yu_m_per_s)},
          {"points", points}};
}

void write_fluidisation(const OutputPaths& paths,
                        const Provenance& provenance,
                        const coupling::FluidisationCurve& c) {
  const Provenance stamped = stamped_provenance(provenance);
  nlohmann::json summary = fluidisation_summary(c);
  summary["provenance"] = provenance_json(stamped);
  std::vector<double> u, dp, per_weight, bottom, rate;
  std::vector<std::int64_t> fixed;
  for (const coupling::FluidisationPoint& p : c.points) {
    u.push_back(p.u_m_per_s);
    dp.push_back(p.pressure_drop_pa);
    per_weight.push_back(p.pressure_drop_pa / c.weight_per_area_pa);
    bottom.push_back(p.distributor_pa);
    rate.push_back(p.momentum_rate_pa);
    fixed.push_back(p.fixed_bed ? 1 : 0);
  }
  {
    H5Writer writer(paths.results);
    const Group root = writer.root();
    write_provenance(root, stamped);
    const Group g = root.group("fluidisation");
    g.write("u_m_per_s", u, "m/s", "superficial inlet velocity of each hold");
    g.write("pressure_drop_pa",
            dp,
            "Pa",
            "bed pressure drop: inlet (Eq. G10 of docs/gas.md) - outlet - gas column, mean over "
            "the hold");
    g.write("pressure_drop_per_weight", per_weight, "1", "pressure drop / buoyant weight per area");
    g.write("distributor_pa", bottom, "Pa", "force of the bed on the bottom wall / area");
    g.write("momentum_rate_pa",
            rate,
            "Pa",
            "change of the bed's vertical momentum over the hold / area (a bubbling bed's swing)");
    g.write("fixed_bed", fixed, "1: U below Koch-Hill's U_mf at void fraction 0.4 (short hold)");
    g.attr("particles", static_cast<std::int64_t>(c.particles));
    g.attr("diameter_mm", units::m_to_mm(c.diameter_m));
    g.attr("density_kg_m3", c.density_kg_per_m3);
    g.attr("weight_per_area_pa", c.weight_per_area_pa);
    g.attr("bed_void_fraction_top", c.bed_void_fraction_top);
    g.attr("bed_void_fraction_grid", c.bed_void_fraction_grid);
    // NaN attributes are left out: the summary says null, the report "not found".
    for (const auto& [name, v] : {std::pair{"u_mf_sweep_m_per_s", c.u_mf_sweep_m_per_s},
                                  {"u_mf_koch_hill_m_per_s", c.u_mf_koch_hill_m_per_s},
                                  {"u_mf_koch_hill_04_m_per_s", c.u_mf_koch_hill_04_m_per_s},
                                  {"u_mf_wen_yu_m_per_s", c.u_mf_wen_yu_m_per_s}})
      if (std::isfinite(v)) g.attr(name, v);
    root.attr("summary_json", summary.dump());
    writer.commit();
  }
  if (!paths.summary.empty()) write_text_atomically(paths.summary, summary.dump(2) + "\n");
}

}  // namespace fingering::results
