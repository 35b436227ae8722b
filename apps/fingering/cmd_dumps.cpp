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
#include <filesystem>

#include "analysis_flags.hpp"
#include "basis_warning.hpp"
#include "choice_flags.hpp"
#include "commands.hpp"
#include "dumps_print.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/core/units.hpp"
#include "fingering/dumps/dumps.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "fingering/results/dumps_io.hpp"
#include "particle_flags.hpp"
#include "source_commit.hpp"

namespace fingering::app {
namespace {

// The choice flags' words, for CLI11 and for the provenance (choice_flags.hpp).
const Choices<dumps::InterfaceMethod> kInterfaceNames{
    {"render", dumps::InterfaceMethod::kRender}, {"particles", dumps::InterfaceMethod::kParticles}};
const Choices<coarsegrain::KernelType> kKernelNames{
    {"heaviside", coarsegrain::KernelType::kHeaviside},
    {"gaussian", coarsegrain::KernelType::kGaussian},
    {"lucy", coarsegrain::KernelType::kLucy}};

struct DumpsFlags {
  ParticleFlags particles;               // inputs, format, dt, the heavy/light rule
  particles::SnapshotSourceOptions src;  // the contact files and layouts bound directly
  dumps::Options o;  // the unitless flags bound directly; lengths in mm converted below
  double render_px_per_mm = 4;
  double column_mm = 2, bin_mm = 1;
  double cg_width_mm = 2, cg_dz_mm = 1, cg_cell_mm = 4;
  unsigned threads = 0;
  double lambda_c_mm = 0;
  bool rule_given = false;
  AnalysisFlags analysis;
  OutputFlags output;
  std::vector<std::string> argv;
};

// Bounds with their reasons (docs/reliability.md); flags whose 0 means "not given" are checked
// only when given.
void check_ranges(const DumpsFlags& f) {
  require_in_range(
      f.render_px_per_mm, 0.01, 1e3, "--render-px-per-mm", "rendering resolution", "px/mm");
  require_count_in_range(
      f.o.snapshot.wall_px, 0, 10000, "--wall-px", "rendered columns at each wall");
  require_in_range(
      f.column_mm, 1e-3, 1e4, "--column-mm", "a column of the particle interface", "mm");
  require_in_range(f.bin_mm, 1e-3, 1e4, "--bin-mm", "a bin of the particle interface", "mm");
  require_in_range(f.cg_width_mm, Range::above(0, 1e3), "--cg-width-mm", "a kernel width", "mm");
  require_in_range(f.cg_dz_mm, 1e-3, 1e3, "--cg-dz-mm", "the profile spacing", "mm");
  require_in_range(f.cg_cell_mm, 1e-3, 1e3, "--cg-cell-mm", "the map cell size", "mm");
  require_count_in_range(f.threads, 0, 1024, "--threads", "0 = one per core");
  require_in_range(f.o.yield.mu_s, Range::above(0, 10), "--mu-s", "a friction coefficient");
  if (f.lambda_c_mm != 0) {
    require_in_range(f.lambda_c_mm, 1e-3, 1e6, "--lambda-c-mm", "0 = from the spectra", "mm");
  }
  require_in_range(f.o.yield.Y_c, Range::above(0, 1e9), "--yc", "a yield parameter");
  require_in_range(f.o.yield.Y_c_error, 0, 1e9, "--yc-error", "the uncertainty of Y_c");
}

dumps::Options dumps_options(const DumpsFlags& f) {
  check_ranges(f);
  if (f.rule_given && f.o.snapshot.interface != dumps::InterfaceMethod::kRender) {
    throw InputError(
        "--rule: applies to --interface render (the particle interface has no image rule)");
  }
  dumps::Options o = f.o;
  o.analysis = analysis_options(f.analysis);
  auto& so = o.snapshot;
  so.rule = phase_rule(f.particles);
  so.render_px_per_m = units::per_mm_to_per_m(f.render_px_per_mm);
  so.render_px_per_m_name = "--render-px-per-mm";
  so.column_m = units::mm_to_m(f.column_mm);
  so.bin_m = units::mm_to_m(f.bin_mm);
  so.cg_width_m = units::mm_to_m(f.cg_width_mm);
  so.cg_dz_m = units::mm_to_m(f.cg_dz_mm);
  so.cg_cell_m = units::mm_to_m(f.cg_cell_mm);
  so.threads = static_cast<int>(resolve_threads(f.threads));
  so.keep_render = true;
  o.lambda_c_m = units::mm_to_m(f.lambda_c_mm);
  return o;
}

particles::SnapshotSourceOptions source_options(const DumpsFlags& f) {
  particles::SnapshotSourceOptions o = app::source_options(f.particles);
  o.contact_files = f.src.contact_files;
  o.wall_contact_files = f.src.wall_contact_files;
  o.contact_layout = f.src.contact_layout;
  o.wall_contact_layout = f.src.wall_contact_layout;
  o.names.contacts = "--contacts";
  o.names.wall_contacts = "--wall-contacts";  // names.units: --units, set above
  return o;
}

nlohmann::json parameters(const DumpsFlags& f) {
  nlohmann::json p = to_json(f.analysis);
  p.update(to_json(f.particles));
  p.update({{"interface", name_of(kInterfaceNames, f.o.snapshot.interface)},
            {"rule", rule_name(f.o.snapshot.interface_rule)},
            {"render_px_per_mm", f.render_px_per_mm},
            {"wall_px", f.o.snapshot.wall_px},
            {"cg_kernel", name_of(kKernelNames, f.o.snapshot.kernel)},
            {"cg_width_mm", f.cg_width_mm},
            {"cg_dz_mm", f.cg_dz_mm},
            {"cg_cell_mm", f.cg_cell_mm},
            {"cg_average", f.o.time_average},
            {"mu_s", f.o.yield.mu_s},
            {"Y_c", f.o.yield.Y_c},
            {"Y_c_error", f.o.yield.Y_c_error}});
  return p;
}

int run_dumps(const DumpsFlags& f) {
  // 1. Flags and outputs first: nothing is read before they are known to be right.
  std::vector<std::filesystem::path> inputs = f.particles.inputs;
  inputs.insert(inputs.end(), f.src.contact_files.begin(), f.src.contact_files.end());
  inputs.insert(inputs.end(), f.src.wall_contact_files.begin(), f.src.wall_contact_files.end());
  check_outputs(f.output, inputs);
  const dumps::Options options = dumps_options(f);
  // 2. The analysis, streaming the snapshots.
  const auto source = particles::open_snapshots(f.particles.inputs, source_options(f));
  Progress progress("snapshots", 0, Progress::resolve(f.output.progress, f.output.quiet));
  const dumps::Analysis a = dumps::analyse(*source, options, &progress);
  warn_dumps(a, f.src.contact_files.empty() ? f.src.wall_contact_files : f.src.contact_files);
  // 3. Outputs.
  results::Provenance prov;
  prov.kind = "dumps";
  prov.command_line = f.argv;
  prov.source_commit = source_commit();
  prov.inputs = source->inputs();
  prov.parameters = parameters(f);
  results::write_dumps({f.output.out, f.output.summary}, prov, a, options);
  // Warned once the results are written: a failed write is then the run's only line.
  warn_if_other_basis(a.history, a.growth.basis, a.growth.edge_end_s);
  // 4. The account.
  print_dumps(a, options, f.output);
  return 0;
}

}  // namespace

void register_dumps(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<DumpsFlags>();
  CLI::App* cmd = app.add_subcommand(
      "dumps", "particle dumps -> interface, growth, coarse-grained fields, pressure, Y(t)");
  add_particle_flags(*cmd,
                     f->particles,
                     "LIGGGHTS/LAMMPS dump custom text files or fingering HDF5 snapshot files");
  cmd->add_option("--contacts", f->src.contact_files, "dump local files of compute pair/gran/local")
      ->check(CLI::ExistingFile);
  cmd->add_option("--contact-layout",
                  f->src.contact_layout,
                  "keywords given to compute pair/gran/local, e.g. \"pos id force\" (empty: "
                  "the compute's defaults)");
  cmd->add_option("--wall-contacts",
                  f->src.wall_contact_files,
                  "dump local files of compute wall/gran/local")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wall-contact-layout",
                  f->src.wall_contact_layout,
                  "keywords given to compute wall/gran/local (empty: defaults)");
  add_choice(*cmd,
             "--interface",
             f->o.snapshot.interface,
             kInterfaceNames,
             "render (slab rendered to an image, then the image rules) or particles (heavy "
             "fraction crossing 0.5 per column)");
  add_rule_flag(*cmd, f->o.snapshot.interface_rule, " of --interface render");
  cmd->add_option("--render-px-per-mm", f->render_px_per_mm, "rendering resolution")
      ->capture_default_str();
  cmd->add_option(
         "--wall-px", f->o.snapshot.wall_px, "rendered columns disregarded at each side wall")
      ->capture_default_str();
  cmd->add_option("--column-mm", f->column_mm, "column width of --interface particles, mm")
      ->capture_default_str();
  cmd->add_option("--bin-mm", f->bin_mm, "bin height of --interface particles, mm")
      ->capture_default_str();
  add_choice(
      *cmd, "--cg-kernel", f->o.snapshot.kernel, kKernelNames, "heaviside, gaussian or lucy");
  cmd->add_option("--cg-width-mm", f->cg_width_mm, "coarse-graining width w, mm")
      ->capture_default_str();
  cmd->add_option("--cg-dz-mm", f->cg_dz_mm, "spacing of the z profile, mm")->capture_default_str();
  cmd->add_option("--cg-cell-mm", f->cg_cell_mm, "cell size of the x-z map, mm")
      ->capture_default_str();
  cmd->add_flag("--cg-average",
                f->o.time_average,
                "also store the time average of the fields over all snapshots");
  cmd->add_option("--threads", f->threads, "coarse-graining threads (0 = all cores)");
  cmd->add_option(
         "--mu-s", f->o.yield.mu_s, "static bulk friction mu_s for tau_y = mu_s P (Eq. 17)")
      ->capture_default_str();
  cmd->add_option("--lambda-c-mm",
                  f->lambda_c_mm,
                  "characteristic wavelength for Y, mm (default: from the spectra)");
  cmd->add_option("--yc", f->o.yield.Y_c, "critical yield parameter Y_c")->capture_default_str();
  cmd->add_option("--yc-error", f->o.yield.Y_c_error, "uncertainty of Y_c")->capture_default_str();
  add_analysis_flags(*cmd, f->analysis);
  add_output_flags(*cmd, f->output);
  cmd->callback([f, &run, argv, cmd] {
    f->argv = argv;
    f->rule_given = cmd->count("--rule") > 0;
    note_given(*cmd, f->particles);
    run = [f] { return run_dumps(*f); };
  });
}

}  // namespace fingering::app
