// fingering simulate fluidisation: the fluidisation curve of one species in the coupled
// generator (lib/simulate fluidisation, docs/gas.md "Minimum fluidisation"): a settled bed, the
// inlet velocity stepped up, the pressure drop against the bed's weight, and U_mf beside the
// drag law's and Wen-Yu's. `fingering report` draws the curve.
//
//   fingering simulate fluidisation --species light --out fl.h5 --summary fl.json
//   fingering simulate fluidisation --species heavy --velocities 0.3,0.6,1.5,1.8 --out fh.h5
//   fingering simulate fluidisation --config my_particles.toml --set light.diameter_m=2e-3 ...
//   fingering simulate fluidisation --species heavy --print-config > column.toml
//
// Steps: 1. the config: the fluidisation column, then --config, then each --set, then the
// species; the outputs checked; 2. the sweep (lib/simulate); 3. results.h5 + summary.json
// (lib/results); 4. one line per point.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis_flags.hpp"
#include "choice_flags.hpp"
#include "commands.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/results/fluidisation_io.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/fluidisation.hpp"
#include "source_commit.hpp"

namespace fingering::app {
namespace {

const Choices<simulate::Species> kSpeciesNames{{"light", simulate::Species::kLight},
                                               {"heavy", simulate::Species::kHeavy}};

struct FluidisationFlags {
  simulate::Species species = simulate::Species::kLight;
  std::string velocities = "0.3,0.6,1.3,1.6";
  std::filesystem::path config;
  std::vector<std::string> sets;
  OutputFlags output;
  bool print_config = false;
  std::vector<std::string> argv;
};

int run_fluidisation(const FluidisationFlags& f) {
  simulate::Config c = simulate::fluidisation_column();
  if (!f.config.empty()) simulate::load_toml_file(c, f.config);
  for (const std::string& s : f.sets) simulate::apply_set(c, s, "--set");
  c = simulate::single_species(c, f.species);
  simulate::validate(c);
  simulate::FluidisationOptions o;
  o.velocities_m_per_s = parse_double_list(f.velocities, "--velocities");
  o.velocities_name = "--velocities";
  if (f.print_config) {
    // The curve's checks (gas, gravity, time step, memory), nothing run (issue 23 #12).
    (void)simulate::checked_fluidisation_dt(c, o);
    std::fputs(simulate::to_flat_toml(c).c_str(), stdout);
    return 0;
  }
  if (f.output.out.empty())
    throw InputError("--out: a results file is required (or --print-config)");
  std::vector<std::filesystem::path> inputs;
  if (!f.config.empty()) inputs.push_back(f.config);
  check_outputs(f.output, inputs);

  const simulate::FluidisationCurve r = simulate::fluidisation_curve(c, o, f.output.quiet);

  results::Provenance prov;
  prov.kind = "fluidisation";
  prov.command_line = f.argv;
  prov.source_commit = source_commit();
  if (!f.config.empty()) prov.inputs = {f.config.string()};
  prov.parameters = {{"species", name_of(kSpeciesNames, f.species)},
                     {"velocities_m_per_s", o.velocities_m_per_s},
                     {"config_toml", simulate::to_toml(c)}};
  results::write_fluidisation({f.output.out, f.output.summary}, prov, r);
  if (f.output.quiet) return 0;
  const double W = r.weight_per_area_pa;
  std::printf("bed                    %zu particles of %.4g mm, %.5g kg/m^3; weight/area %.5g Pa\n",
              r.particles,
              1e3 * r.diameter_m,
              r.density_kg_per_m3,
              W);
  for (const simulate::FluidisationPoint& p : r.points)
    std::printf(
        "U = %-6.3g m/s %-9s  dp = %8.2f Pa = %.3f W/A  (distributor %.3f, momentum %.3f)\n",
        p.u_m_per_s,
        p.fixed_bed ? "fixed" : "fluidised",
        p.pressure_drop_pa,
        p.pressure_drop_pa / W,
        p.distributor_pa / W,
        p.momentum_rate_pa / W);
  std::printf(
      "U_mf                   %.4g m/s (sweep), %.4g (Koch-Hill at eps %.3f), %.4g (at 0.4), "
      "%.4g (Wen-Yu)\n",
      r.u_mf_sweep_m_per_s,
      r.u_mf_koch_hill_m_per_s,
      r.bed_void_fraction_grid,
      r.u_mf_koch_hill_04_m_per_s,
      r.u_mf_wen_yu_m_per_s);
  print_written(f.output);
  return 0;
}

}  // namespace

void register_fluidisation(CLI::App& simulate, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<FluidisationFlags>();
  CLI::App* cmd = simulate.add_subcommand(
      "fluidisation", "pressure drop vs inlet velocity of a one-species bed, and U_mf");
  add_choice(*cmd, "--species", f->species, kSpeciesNames, "the bed: light or heavy species");
  cmd->add_option("--velocities", f->velocities, "inlet velocities U1,U2,... in m/s, increasing")
      ->capture_default_str();
  cmd->add_option("--config", f->config, "TOML over the fluidisation column (docs/gas.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", f->sets, "key=value override (repeatable), e.g. light.diameter_m=2e-3");
  add_output_flags(*cmd, f->output);
  // --print-config needs no results file; run_fluidisation asks for --out otherwise.
  cmd->get_option("--out")->required(false);
  cmd->add_flag("--print-config",
                f->print_config,
                "print the column's config (after --species) as TOML, loadable with --config");
  cmd->callback([f, &run, argv] {
    f->argv = argv;
    run = [f] { return run_fluidisation(*f); };
  });
}

}  // namespace fingering::app
