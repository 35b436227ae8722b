// fingering synth frames: a synthetic image sequence of a growing multi-mode interface with known
// n(k) (lib/imaging/synth.hpp, docs/imaging.md), plus truth.json, so users can validate their
// imaging set-up and the analysis end to end.
//
//   fingering synth frames --out synth/ --frames 150 --fps 25 --width-px 808 --height-px 640
//                          --px-per-mm 4
//   fingering synth frames --out s2/ --modes "3:1.7:0.0009:0.15,4.5:1.2:0.002:0.15" --bit-depth 16
//   fingering images synth/ --px-per-mm 4 --fps 25 --roi 4,0,800,640 --out r.h5 --summary s.json
//
// Steps: 1. parse the flags into SI options (mm and px converted here), check them all;
// 2. render and write the frames in parallel, then truth.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "choice_flags.hpp"
#include "commands.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/core/units.hpp"
#include "fingering/imaging/synth.hpp"

namespace fingering::app {
namespace {

struct SynthFlags {
  std::filesystem::path out;
  std::size_t frames = 150;
  double fps = 25.0;
  int width_px = 808;
  int height_px = 640;
  double px_per_mm = 4.0;
  int wall_px = 4;
  double z0_mm = -1.0;
  std::string modes;
  std::string basis = "wall";
  bool basis_given = false;
  std::uint64_t seed = 1;
  int bit_depth = 8;
  bool overhang = false;
  std::string format = "png";
  std::string heavy = "bright";
  double d_heavy_mm = 1.16;
  double d_light_mm = 1.70;
  double noise = 6.0;
  double fluct_mm = 0.0;
  double fluct_tau_s = 0.0;
  int fluct_modes = 20;
  unsigned threads = 0;
  bool force = false;
  bool quiet = false;
  ProgressMode progress = ProgressMode::kAuto;  // --progress
};

// The command with every value spelled out (recorded in truth.json), so a frame set can be
// made again even if a default changes.
std::string command_line(const SynthFlags& f) {
  std::string s = "fingering synth frames --out " + f.out.string() + " --frames " +
                  std::to_string(f.frames) + " --fps " + number_text(f.fps) + " --width-px " +
                  std::to_string(f.width_px) + " --height-px " + std::to_string(f.height_px) +
                  " --px-per-mm " + number_text(f.px_per_mm) + " --wall-px " +
                  std::to_string(f.wall_px) + " --seed " + std::to_string(f.seed) +
                  " --bit-depth " + std::to_string(f.bit_depth) + " --format " + f.format +
                  " --heavy " + f.heavy;
  if (!f.modes.empty()) {
    s += " --modes \"" + f.modes + "\"";
  } else {
    s += " --basis " + f.basis;
  }
  if (f.overhang) s += " --overhang";
  if (f.z0_mm >= 0) s += " --z0-mm " + std::to_string(f.z0_mm);
  if (f.fluct_mm > 0) {
    s += " --fluct-mm " + std::to_string(f.fluct_mm) + " --fluct-tau-s " +
         std::to_string(f.fluct_tau_s) + " --fluct-modes " + std::to_string(f.fluct_modes);
  }
  return s;
}

// Bounds of the numeric flags (docs/reliability.md lists them with the other commands'):
// wide enough for any camera and bed, narrow enough to keep out typos that would make frames
// of 1e-300 px per mm or a million threads.
void check_ranges(const SynthFlags& f) {
  require_count_in_range(
      static_cast<long long>(f.frames), 1, 1000000, "--frames", "frames of one sequence");
  require_in_range(f.fps, Range::above(0.0, 1e6), "--fps", "a camera frame rate", "frames/s");
  require_count_in_range(f.width_px, 16, 20000, "--width-px", "a camera image width");
  require_count_in_range(f.height_px, 16, 20000, "--height-px", "a camera image height");
  require_in_range(
      f.px_per_mm, 0.01, 1e4, "--px-per-mm", "image scale: 100 mm to 0.1 um per pixel", "px/mm");
  require_count_in_range(f.wall_px, 0, 10000, "--wall-px", "side-wall strip width");
  if (f.z0_mm != -1.0) {
    require_in_range(f.z0_mm, 0.0, 1e6, "--z0-mm", "height above the frame bottom", "mm");
  }
  require_count_in_range(f.bit_depth, 8, 16, "--bit-depth", "8 or 16");
  require_in_range(
      f.d_heavy_mm, Range::above(0.0, 1e3), "--d-heavy-mm", "a particle diameter", "mm");
  require_in_range(
      f.d_light_mm, Range::above(0.0, 1e3), "--d-light-mm", "a particle diameter", "mm");
  require_in_range(f.noise, 0.0, 1e3, "--noise", "a standard deviation in grey levels of 255");
  require_count_in_range(f.threads, 0, 4096, "--threads", "0 means one per core");
}

int run_synth(const SynthFlags& f) {
  // 1. Flags -> SI options, all checked before anything is written.
  check_ranges(f);
  check_distinct_outputs({{"--out", f.out, true}});
  imaging::SynthOptions o;
  o.frames = f.frames;
  o.fps = f.fps;
  o.width_px = f.width_px;
  o.height_px = f.height_px;
  o.px_per_m = units::per_mm_to_per_m(f.px_per_mm);
  o.wall_px = f.wall_px;
  o.z0_m = f.z0_mm >= 0.0 ? units::mm_to_m(f.z0_mm) : -1.0;
  // --basis picks the default modes' family; --modes spells each mode's own (the w prefix).
  if (f.basis_given && !f.modes.empty()) {
    throw InputError(
        "--basis: chooses the default modes; with --modes, prefix w marks a wall mode");
  }
  const imaging::ModeBasis basis =
      f.basis == "box" ? imaging::ModeBasis::kBox : imaging::ModeBasis::kWall;
  o.modes = f.modes.empty() ? imaging::paper_like_modes(f.seed, 1.7, 3.0, 3.0, 1.5e-4, basis)
                            : imaging::parse_modes(f.modes, f.seed, "--modes");
  o.seed = f.seed;
  o.bit_depth = f.bit_depth;
  o.overhang = f.overhang;
  o.heavy = f.heavy == "dark" ? imaging::HeavyPhase::kDark : imaging::HeavyPhase::kBright;
  o.d_heavy_m = units::mm_to_m(f.d_heavy_mm);
  o.d_light_m = units::mm_to_m(f.d_light_mm);
  o.noise_sd = f.noise;
  o.fluct_rms_m = units::mm_to_m(f.fluct_mm);
  o.fluct_tau_s = f.fluct_tau_s;
  o.fluct_modes = f.fluct_modes;
  o.names = {.width_px = "--width-px",
             .height_px = "--height-px",
             .px_per_m = "--px-per-mm",
             .wall_px = "--wall-px",
             .z0 = "--z0-mm",
             .modes = "--modes",
             .frames = "--frames",
             .fps = "--fps",
             .fluct_rms = "--fluct-mm",
             .fluct_tau = "--fluct-tau-s",
             .fluct_modes = "--fluct-modes",
             .bit_depth = "--bit-depth"};
  imaging::validate(o);

  imaging::SynthWriteOptions w;
  w.format = f.format;
  w.force = f.force;
  w.threads = f.threads;
  w.command_line = command_line(f);
  w.names = {.out = "--out",
             .force = "--force",
             .format = "--format",
             .bit_depth = "--bit-depth",
             .threads = "--threads"};

  // 2. Frames in parallel (each from its own seeded stream), then truth.json.
  Progress progress("frames", o.frames, Progress::resolve(f.progress, f.quiet));
  imaging::write_synth_frames(o, f.out, w, &progress);
  progress.finish();

  if (!f.quiet) {
    std::size_t dominant = 0;
    for (std::size_t i = 0; i < o.modes.size(); ++i) {
      if (o.modes[i].n_per_s > o.modes[dominant].n_per_s) dominant = i;
    }
    const imaging::SynthMode& d = o.modes[dominant];
    const double L = imaging::box_width_m(o);
    const imaging::Roi roi = imaging::interior_roi(o);
    std::printf("wrote %zu frames (%dx%d px, %d-bit %s) and truth.json to %s\n",
                o.frames,
                o.width_px,
                o.height_px,
                o.bit_depth,
                f.format.c_str(),
                f.out.string().c_str());
    std::printf(
        "box %.6g mm wall to wall; fastest mode m = %g: k = %.6g mm^-1, n = %.6g s^-1, "
        "onset %.4g s\n",
        units::m_to_mm(L),
        d.m,
        units::per_m_to_per_mm(d.k_per_m(L)),
        d.n_per_s,
        d.onset_s());
    // The basis the modes live in: the images default (wall) needs no flag.
    const std::string family = imaging::modes_basis_name(o.modes);
    std::printf("analyse with: fingering images %s --px-per-mm %g --fps %g --roi %d,%d,%d,%d%s\n",
                f.out.string().c_str(),
                f.px_per_mm,
                f.fps,
                roi.x,
                roi.y,
                roi.width,
                roi.height,
                family == "box" ? " --basis box" : "");
  }
  return 0;
}

}  // namespace

void register_synth(CLI::App& app, Runner& run) {
  CLI::App* synth = app.add_subcommand("synth", "synthetic data with a known answer");
  synth->require_subcommand(1);
  CLI::App* cmd = synth->add_subcommand(
      "frames", "image sequence of a growing multi-mode interface with known n(k), + truth.json");
  auto f = std::make_shared<SynthFlags>();
  cmd->add_option("--out", f->out, "output folder (created; must be empty unless --force)")
      ->required();
  cmd->add_option("--frames", f->frames, "number of frames")->capture_default_str();
  cmd->add_option("--fps", f->fps, "frame rate, 1/s (frame i is at t = i/fps)")
      ->capture_default_str();
  cmd->add_option("--width-px", f->width_px, "frame width, walls included")->capture_default_str();
  cmd->add_option("--height-px", f->height_px, "frame height")->capture_default_str();
  cmd->add_option("--px-per-mm", f->px_per_mm, "pixels per mm")->capture_default_str();
  cmd->add_option("--wall-px", f->wall_px, "dark side-wall strip at each side, px")
      ->capture_default_str();
  cmd->add_option("--z0-mm",
                  f->z0_mm,
                  "mean interface height above the frame bottom, mm "
                  "(default: mid-height)");
  cmd->add_option("--modes",
                  f->modes,
                  "m:n:A0_mm:plateau_mm[:phase_rad],... (m may be non-integer; prefix w for a "
                  "side-wall mode cos(m pi x/L), e.g. w5:1.5:0.004:0.5; default: see --basis)");
  cmd->add_option("--basis",
                  f->basis,
                  "family of the default modes: wall (side-wall modes w3,w4,w6,...,w12, the "
                  "bed between walls that images analyses by default) or box (periodic modes "
                  "2..6, analyse with --basis box); Eq. (10)-shaped n(k), k_c = 3/L with "
                  "n = 1.7/s, onsets 3.0-3.6 s")
      ->check(CLI::IsMember({"wall", "box"}))
      ->capture_default_str();
  cmd->add_option("--fluct-mm",
                  f->fluct_mm,
                  "rms of AR(1) interface fluctuations in wall modes 1..J, mm (0: none)")
      ->capture_default_str();
  cmd->add_option("--fluct-tau-s",
                  f->fluct_tau_s,
                  "correlation time of the fluctuations, s (0: white in time)")
      ->capture_default_str();
  cmd->add_option("--fluct-modes", f->fluct_modes, "J: wall modes carrying the fluctuations")
      ->capture_default_str();
  cmd->add_option("--seed", f->seed, "random seed (grains, noise, phases)")->capture_default_str();
  cmd->add_option("--bit-depth", f->bit_depth, "8 or 16")->capture_default_str();
  cmd->add_flag("--overhang", f->overhang, "mushroom cap on the deepest heavy finger");
  cmd->add_option("--format", f->format, "png | tiff | jpg | bmp")->capture_default_str();
  cmd->add_option("--heavy", f->heavy, "heavy particles bright | dark")
      ->check(CLI::IsMember({"bright", "dark"}))
      ->capture_default_str();
  cmd->add_option("--d-heavy-mm", f->d_heavy_mm, "heavy particle diameter, mm")
      ->capture_default_str();
  cmd->add_option("--d-light-mm", f->d_light_mm, "light particle diameter, mm")
      ->capture_default_str();
  cmd->add_option("--noise", f->noise, "Gaussian pixel noise, grey levels of 255")
      ->capture_default_str();
  cmd->add_option("--threads", f->threads, "worker threads (0: all cores)")->capture_default_str();
  cmd->add_flag(
      "--force", f->force, "write into a non-empty folder (replaces frame_* and truth.json)");
  cmd->add_flag("--quiet", f->quiet, "no progress bar, no summary");
  add_progress_flag(*cmd, f->progress);
  cmd->callback([f, &run, cmd]() {
    f->basis_given = cmd->count("--basis") > 0;
    run = [f]() { return run_synth(*f); };
  });
}

}  // namespace fingering::app
