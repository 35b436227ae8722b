// fingering dumps: particle dumps of a DEM / CFD-DEM run -> the interface and its growth analysis
// (the same lib/growth as images), coarse-grained fields (Appendix B), pressure profiles
// (Appendix D), void-fraction maps (Fig. C1, 9e) and the yield parameter Y(t) (Eq. 18, Fig. 12).
//
//   fingering dumps data_samples/liggghts/dump.vibrated.txt --dt 1e-5
//       --contacts data_samples/liggghts/pair.vibrated.local --contact-layout "pos id force"
//       --heavy-type 2 --light-type 1 --out d.h5 --summary d.json
//
// Steps: 1. flags -> options (SI); 2. the snapshot source (lib/particles) and the analysis
// (lib/dumps); 3. results.h5 and summary.json (lib/results); 4. a short account on stdout.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "analysis_flags.hpp"
#include "commands.hpp"
#include "dumps_print.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/core/units.hpp"
#include "fingering/dumps/dumps.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "fingering/results/dumps_io.hpp"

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
  dumps::InterfaceMethod interface = dumps::InterfaceMethod::kRender;
  double render_px_per_mm = 4;
  int wall_px = 10;
  double column_mm = 2, bin_mm = 1;
  coarsegrain::KernelType cg_kernel = coarsegrain::KernelType::kHeaviside;
  double cg_width_mm = 2, cg_dz_mm = 1, cg_cell_mm = 4;
  bool cg_average = false;
  unsigned threads = 0;
  double mu_s = 0.38, lambda_c_mm = 0, yc = 15.7, yc_error = 1.98;
  bool dt_given = false, radius_given = false, density_given = false;
  AnalysisFlags analysis;
  OutputFlags output;
  std::vector<std::string> argv;
};

// Bounds with their reasons (docs/reliability.md); flags whose 0 means "not given" are checked
// only when given.
void check_ranges(const DumpsFlags& f) {
  if (f.dt_given)
    require_in_range(f.dt, Range::above(0, 1), "--dt", "DEM time steps are 1e-7 to 1e-3 s", "s");
  if (f.radius_given) {
    require_in_range(f.radius_threshold_mm,
                     Range::above(0, 1e3),
                     "--radius-threshold-mm",
                     "a particle radius",
                     "mm");
  }
  if (f.density_given) {
    require_in_range(f.density_threshold,
                     Range::above(0, 1e5),
                     "--density-threshold",
                     "a particle density",
                     "kg/m^3");
  }
  for (int t : f.heavy_types)
    require_count_in_range(t, 1, 1000000000, "--heavy-type", "LIGGGHTS types start at 1");
  for (int t : f.light_types)
    require_count_in_range(t, 1, 1000000000, "--light-type", "LIGGGHTS types start at 1");
  require_in_range(
      f.render_px_per_mm, 0.01, 1e3, "--render-px-per-mm", "rendering resolution", "px/mm");
  require_count_in_range(f.wall_px, 0, 10000, "--wall-px", "rendered columns at each wall");
  require_in_range(
      f.column_mm, 1e-3, 1e4, "--column-mm", "a column of the particle interface", "mm");
  require_in_range(f.bin_mm, 1e-3, 1e4, "--bin-mm", "a bin of the particle interface", "mm");
  require_in_range(f.cg_width_mm, Range::above(0, 1e3), "--cg-width-mm", "a kernel width", "mm");
  require_in_range(f.cg_dz_mm, 1e-3, 1e3, "--cg-dz-mm", "the profile spacing", "mm");
  require_in_range(f.cg_cell_mm, 1e-3, 1e3, "--cg-cell-mm", "the map cell size", "mm");
  require_count_in_range(f.threads, 0, 1024, "--threads", "0 = one per core");
  require_in_range(f.mu_s, Range::above(0, 10), "--mu-s", "a friction coefficient");
  if (f.lambda_c_mm != 0) {
    require_in_range(f.lambda_c_mm, 1e-3, 1e6, "--lambda-c-mm", "0 = from the spectra", "mm");
  }
  require_in_range(f.yc, Range::above(0, 1e9), "--yc", "a yield parameter");
  require_in_range(f.yc_error, 0, 1e9, "--yc-error", "the uncertainty of Y_c");
}

dumps::Options dumps_options(const DumpsFlags& f) {
  check_ranges(f);
  dumps::Options o;
  o.analysis = analysis_options(f.analysis);
  auto& so = o.snapshot;
  so.rule.heavy_types = f.heavy_types;
  so.rule.light_types = f.light_types;
  so.rule.radius_threshold_m = units::mm_to_m(f.radius_threshold_mm);
  so.rule.density_threshold_kg_m3 = f.density_threshold;
  so.rule.names = {"--heavy-type", "--light-type", "--radius-threshold-mm", "--density-threshold"};
  if (so.rule.heavy_types.empty() && so.rule.light_types.empty() &&
      so.rule.radius_threshold_m <= 0 && so.rule.density_threshold_kg_m3 <= 0) {
    throw InputError(
        "--heavy-type/--light-type: required (or --radius-threshold-mm or "
        "--density-threshold) to tell heavy from light particles");
  }
  so.interface = f.interface;
  so.render_px_per_m = units::per_mm_to_per_m(f.render_px_per_mm);
  so.render_px_per_m_name = "--render-px-per-mm";
  so.wall_px = f.wall_px;
  so.column_m = units::mm_to_m(f.column_mm);
  so.bin_m = units::mm_to_m(f.bin_mm);
  so.kernel = f.cg_kernel;
  so.cg_width_m = units::mm_to_m(f.cg_width_mm);
  so.cg_dz_m = units::mm_to_m(f.cg_dz_mm);
  so.cg_cell_m = units::mm_to_m(f.cg_cell_mm);
  so.threads = static_cast<int>(resolve_threads(f.threads));
  so.keep_render = true;
  o.yield.mu_s = f.mu_s;
  o.yield.Y_c = f.yc;
  o.yield.Y_c_error = f.yc_error;
  o.lambda_c_m = units::mm_to_m(f.lambda_c_mm);
  o.time_average = f.cg_average;
  return o;
}

particles::SnapshotSourceOptions source_options(const DumpsFlags& f) {
  particles::SnapshotSourceOptions o;
  if (f.format != "auto") o.format = particles::parse_particle_format(f.format, "--format");
  o.timestep_s = f.dt;
  o.contact_files = f.contacts;
  o.wall_contact_files = f.wall_contacts;
  o.contact_layout = f.contact_layout;
  o.wall_contact_layout = f.wall_contact_layout;
  o.names = {.contacts = "--contacts", .wall_contacts = "--wall-contacts"};
  return o;
}

nlohmann::json parameters(const DumpsFlags& f) {
  nlohmann::json p = to_json(f.analysis);
  p.update(
      {{"dt_s", f.dt},
       {"format", f.format},
       {"heavy_types", f.heavy_types},
       {"light_types", f.light_types},
       {"radius_threshold_mm", f.radius_threshold_mm},
       {"density_threshold_kg_m3", f.density_threshold},
       {"interface", f.interface == dumps::InterfaceMethod::kParticles ? "particles" : "render"},
       {"render_px_per_mm", f.render_px_per_mm},
       {"wall_px", f.wall_px},
       {"cg_kernel", std::string(coarsegrain::to_string(f.cg_kernel))},
       {"cg_width_mm", f.cg_width_mm},
       {"cg_dz_mm", f.cg_dz_mm},
       {"cg_cell_mm", f.cg_cell_mm},
       {"cg_average", f.cg_average},
       {"mu_s", f.mu_s},
       {"Y_c", f.yc},
       {"Y_c_error", f.yc_error}});
  return p;
}

int run_dumps(const DumpsFlags& f) {
  // 1. Flags and outputs first: nothing is read before they are known to be right.
  std::vector<std::filesystem::path> inputs = f.inputs;
  inputs.insert(inputs.end(), f.contacts.begin(), f.contacts.end());
  inputs.insert(inputs.end(), f.wall_contacts.begin(), f.wall_contacts.end());
  check_outputs(f.output, inputs);
  const dumps::Options options = dumps_options(f);
  // 2. The analysis, streaming the snapshots.
  const auto source = particles::open_snapshots(f.inputs, source_options(f));
  Progress progress("snapshots", 0, Progress::terminal_enabled(f.output.quiet));
  const dumps::Analysis a = dumps::analyse(*source, options, &progress);
  warn_dumps(a, f.contacts.empty() ? f.wall_contacts : f.contacts);
  // 3. Outputs.
  results::Provenance prov;
  prov.kind = "dumps";
  prov.command_line = f.argv;
  prov.inputs = source->inputs();
  prov.parameters = parameters(f);
  results::write_dumps({f.output.out, f.output.summary}, prov, a, options);
  // 4. The account.
  print_dumps(a, options, f.output);
  return 0;
}

}  // namespace

void register_dumps(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<DumpsFlags>();
  CLI::App* cmd = app.add_subcommand(
      "dumps", "particle dumps -> interface, growth, coarse-grained fields, pressure, Y(t)");
  cmd->add_option("inputs",
                  f->inputs,
                  "LIGGGHTS/LAMMPS dump custom text files or fingering HDF5 snapshot files")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "--format", f->format, "auto, custom (LIGGGHTS dump custom; also dump_custom) or hdf5")
      ->check(CLI::IsMember({"auto", "custom", "dump_custom", "hdf5"}))
      ->capture_default_str();
  cmd->add_option("--dt", f->dt, "DEM time step, s: time = step * dt (unless a time column)");
  cmd->add_option("--contacts", f->contacts, "dump local files of compute pair/gran/local")
      ->check(CLI::ExistingFile);
  cmd->add_option("--contact-layout",
                  f->contact_layout,
                  "keywords given to compute pair/gran/local, e.g. \"pos id force\" (empty: "
                  "the compute's defaults)");
  cmd->add_option(
         "--wall-contacts", f->wall_contacts, "dump local files of compute wall/gran/local")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wall-contact-layout",
                  f->wall_contact_layout,
                  "keywords given to compute wall/gran/local (empty: defaults)");
  cmd->add_option("--heavy-type", f->heavy_types, "particle types of the heavy phase");
  cmd->add_option("--light-type", f->light_types, "particle types of the light phase");
  cmd->add_option(
      "--radius-threshold-mm", f->radius_threshold_mm, "or: heavy if radius below this, mm");
  cmd->add_option(
      "--density-threshold", f->density_threshold, "or: heavy if density above this, kg/m^3");
  cmd->add_option("--interface",
                  f->interface,
                  "render (slab rendered to an image, then the image rules) or particles "
                  "(heavy fraction crossing 0.5 per column)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, dumps::InterfaceMethod>{
              {"render", dumps::InterfaceMethod::kRender},
              {"particles", dumps::InterfaceMethod::kParticles}},
          CLI::ignore_case))
      ->default_str("render");
  cmd->add_option("--render-px-per-mm", f->render_px_per_mm, "rendering resolution")
      ->capture_default_str();
  cmd->add_option("--wall-px", f->wall_px, "rendered columns disregarded at each side wall")
      ->capture_default_str();
  cmd->add_option("--column-mm", f->column_mm, "column width of --interface particles, mm")
      ->capture_default_str();
  cmd->add_option("--bin-mm", f->bin_mm, "bin height of --interface particles, mm")
      ->capture_default_str();
  cmd->add_option("--cg-kernel", f->cg_kernel, "heaviside, gaussian or lucy")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, coarsegrain::KernelType>{
              {"heaviside", coarsegrain::KernelType::kHeaviside},
              {"gaussian", coarsegrain::KernelType::kGaussian},
              {"lucy", coarsegrain::KernelType::kLucy}},
          CLI::ignore_case))
      ->default_str("heaviside");
  cmd->add_option("--cg-width-mm", f->cg_width_mm, "coarse-graining width w, mm")
      ->capture_default_str();
  cmd->add_option("--cg-dz-mm", f->cg_dz_mm, "spacing of the z profile, mm")->capture_default_str();
  cmd->add_option("--cg-cell-mm", f->cg_cell_mm, "cell size of the x-z map, mm")
      ->capture_default_str();
  cmd->add_flag("--cg-average",
                f->cg_average,
                "also store the time average of the fields over all snapshots");
  cmd->add_option("--threads", f->threads, "coarse-graining threads (0 = all cores)");
  cmd->add_option("--mu-s", f->mu_s, "static bulk friction mu_s for tau_y = mu_s P (Eq. 17)")
      ->capture_default_str();
  cmd->add_option("--lambda-c-mm",
                  f->lambda_c_mm,
                  "characteristic wavelength for Y, mm (default: from the spectra)");
  cmd->add_option("--yc", f->yc, "critical yield parameter Y_c")->capture_default_str();
  cmd->add_option("--yc-error", f->yc_error, "uncertainty of Y_c")->capture_default_str();
  add_analysis_flags(*cmd, f->analysis);
  add_output_flags(*cmd, f->output);
  cmd->callback([f, &run, argv, cmd] {
    f->argv = argv;
    f->dt_given = cmd->count("--dt") > 0;
    f->radius_given = cmd->count("--radius-threshold-mm") > 0;
    f->density_given = cmd->count("--density-threshold") > 0;
    run = [f] { return run_dumps(*f); };
  });
}

}  // namespace fingering::app
