// fingering render: particle snapshots -> the frames a camera would take of the bed (the slab
// behind the front wall, heavy bright, light dark), with their timestamps, for `fingering
// images`. The cross-check of the two front ends (docs/generator.md, "images vs dumps").
//
//   fingering render runs/small/particles.h5 --heavy-type 2 --light-type 1 --px-per-mm 4
//       --out frames/
//   fingering images frames/ --px-per-mm 4 --timestamps frames/times.csv --out i.h5
//
// Steps: 1. flags -> options (SI), checked; 2. the snapshot source (lib/particles) and the
// rendering (phases::render_frames, which writes the folder whole or not at all); 3. a short
// account with the images command that analyses the frames.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "choice_flags.hpp"
#include "commands.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/core/units.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "fingering/phases/frames.hpp"
#include "particle_flags.hpp"

namespace fingering::app {
namespace {

struct RenderFlags {
  ParticleFlags particles;  // inputs, format, dt, the heavy/light rule
  double px_per_mm = 4;
  double slab_depth_mm = 0;
  std::filesystem::path out;
  bool force = false, quiet = false;
  ProgressMode progress = ProgressMode::kAuto;
  std::string command_line;
};

phases::FrameRenderOptions render_options(const RenderFlags& f) {
  require_in_range(f.px_per_mm, 0.01, 1e3, "--px-per-mm", "frame resolution", "px/mm");
  require_in_range(
      f.slab_depth_mm, 0, 1e4, "--slab-depth-mm", "0 = the whole depth of the bed", "mm");
  phases::FrameRenderOptions o;
  o.rule = phase_rule(f.particles);
  o.px_per_m = units::per_mm_to_per_m(f.px_per_mm);
  o.slab_depth_m = units::mm_to_m(f.slab_depth_mm);
  o.force = f.force;
  o.command_line = f.command_line;
  o.names = {.out = "--out",
             .force = "--force",
             .px_per_m = "--px-per-mm",
             .slab_depth = "--slab-depth-mm"};
  return o;
}

int run_render(const RenderFlags& f) {
  // 1. Every flag before any file is read or written.
  const phases::FrameRenderOptions options = render_options(f);
  for (const auto& in : f.particles.inputs) {
    std::error_code ec;
    if (std::filesystem::equivalent(in, f.out, ec))
      throw InputError("--out " + f.out.string() + ": is an input file");
  }
  // 2. The frames.
  const auto source = particles::open_snapshots(f.particles.inputs, source_options(f.particles));
  Progress progress("snapshots", 0, Progress::resolve(f.progress, f.quiet));
  const phases::FrameRenderSummary s = phases::render_frames(*source, f.out, options, &progress);
  // 3. The account.
  if (f.quiet) return 0;
  const double mm = 1e3;
  std::printf("render: %zu frames of %dx%d px at %g px/mm -> %s (and %s)\n",
              s.frames,
              s.width_px,
              s.height_px,
              f.px_per_mm,
              f.out.c_str(),
              (f.out / "times.csv").c_str());
  std::printf(
      "  region x %.4g..%.4g mm (box width %.4g mm), z %.4g..%.4g mm; slab %.4g mm "
      "behind the front wall (y = %.4g mm)\n",
      s.region.lo.x() * mm,
      s.region.hi.x() * mm,
      (s.region.hi.x() - s.region.lo.x()) * mm,
      s.region.lo.z() * mm,
      s.region.hi.z() * mm,
      s.slab_depth_m * mm,
      s.region.lo.y() * mm);
  std::printf("  t = %.6g..%.6g s, %.6g frames/s (%s intervals; times.csv has each frame's time)\n",
              s.t_first_s,
              s.t_last_s,
              s.fps,
              s.uniform ? "equal" : "unequal");
  std::printf("analyse with: fingering images %s --px-per-mm %g --timestamps %s --out images.h5\n",
              f.out.c_str(),
              f.px_per_mm,
              (f.out / "times.csv").c_str());
  return 0;
}

}  // namespace

void register_render(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<RenderFlags>();
  CLI::App* cmd = app.add_subcommand(
      "render", "particle snapshots -> camera-like frames + times.csv for `fingering images`");
  add_particle_flags(
      *cmd, f->particles, "fingering HDF5 snapshot files or LIGGGHTS dump custom files");
  cmd->add_option("--px-per-mm", f->px_per_mm, "frame resolution")->capture_default_str();
  cmd->add_option("--slab-depth-mm",
                  f->slab_depth_mm,
                  "depth seen behind the front wall (y_lo), mm; 0 = the whole depth")
      ->capture_default_str();
  cmd->add_option("--out", f->out, "frame folder to write (frame_*.png, times.csv, render.json)")
      ->required();
  cmd->add_flag("--force", f->force, "write into a non-empty folder (replaces our files there)");
  cmd->add_flag("--quiet", f->quiet, "no progress or account");
  add_progress_flag(*cmd, f->progress);
  cmd->callback([f, &run, argv, cmd] {
    for (const auto& a : argv) f->command_line += (f->command_line.empty() ? "" : " ") + a;
    note_given(*cmd, f->particles);
    run = [f] { return run_render(*f); };
  });
}

}  // namespace fingering::app
