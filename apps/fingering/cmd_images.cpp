// fingering images: a folder of frames (or one video) of the pseudo-2D bed -> interface z(x,t),
// spectra, growth rates with errors, onset, k_c and the theory comparison (paper Sec. 2D, 3).
//
//   fingering images frames/ --px-per-mm 4 --fps 25 --out results.h5 --summary summary.json
//
// Steps: 1. flags -> options (SI) and the outputs checked (nothing is written before the work
// is done); 2. the frame loop (lib/imaging: extract_history, frames decoded and extracted in
// parallel, results in frame order); 3. the shared analysis (lib/growth); 4. results.h5 and
// summary.json (lib/results), each written to a temporary file and renamed; 5. the account.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "analysis_flags.hpp"
#include "basis_warning.hpp"
#include "choice_flags.hpp"
#include "commands.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/core/units.hpp"
#include "fingering/imaging/history.hpp"
#include "fingering/results/images_io.hpp"
#include "source_commit.hpp"

namespace fingering::app {
namespace {

// The choice flags' words, for CLI11 and for the provenance (choice_flags.hpp).
const Choices<imaging::HeavyPhase> kHeavyNames{{"bright", imaging::HeavyPhase::kBright},
                                               {"dark", imaging::HeavyPhase::kDark}};
const Choices<imaging::ThresholdMethod> kThresholdNames{
    {"otsu", imaging::ThresholdMethod::kOtsu},
    {"fixed", imaging::ThresholdMethod::kFixed},
    {"adaptive", imaging::ThresholdMethod::kAdaptive}};
const Choices<imaging::PreFilter> kPrefilterNames{{"none", imaging::PreFilter::kNone},
                                                  {"median", imaging::PreFilter::kMedian},
                                                  {"gaussian", imaging::PreFilter::kGaussian}};

struct ImagesFlags {
  std::filesystem::path input;
  double px_per_mm = 0;
  double width_mm = 0;
  double fps = 0;
  std::filesystem::path timestamps;
  std::string time_column;
  std::size_t start = 0, step = 1;
  long stop = -1;
  std::string roi;
  imaging::ExtractOptions x;  // bound to the flags directly; calibration and ROI set below
  unsigned threads = 0;
  bool skip_bad = false;
  bool px_given = false, width_given = false, fps_given = false;
  std::filesystem::path csv_dir;
  AnalysisFlags analysis;
  OutputFlags output;
  std::vector<std::string> argv;
};

// Bounds with their reasons (docs/reliability.md); the calibration flags, whose 0 means "not
// given", only when given (so that "--px-per-mm 0" is out of range, not "required").
void check_ranges(const ImagesFlags& f) {
  if (f.px_given)
    require_in_range(f.px_per_mm, 0.01, 1e4, "--px-per-mm", "100 mm to 0.1 um per pixel", "px/mm");
  if (f.width_given)
    require_in_range(
        f.width_mm, Range::above(0, 1e5), "--width-mm", "a bed up to 100 m wide", "mm");
  if (f.fps_given)
    require_in_range(
        f.fps, Range::above(0, 1e6), "--fps", "high-speed cameras reach ~1e6", "frames/s");
  require_count_in_range(
      static_cast<long long>(f.step), 1, 1000000000, "--step", "every n-th frame");
  require_count_in_range(f.x.wall_px, 0, 10000, "--wall-px", "at most the frame width");
  require_in_range(f.x.fixed_level, 0, 65535, "--level", "a grey level of 8- or 16-bit frames");
  require_count_in_range(
      f.x.adaptive_block_px, 3, 2001, "--adaptive-block", "OpenCV's adaptive threshold");
  require_in_range(f.x.adaptive_offset, -65535, 65535, "--adaptive-offset", "grey levels");
  require_count_in_range(f.x.prefilter_px, 1, 255, "--prefilter-px", "a smoothing kernel");
  require_count_in_range(f.x.open_px, 0, 1000, "--open-px", "a morphology kernel");
  require_count_in_range(f.x.close_px, 0, 1000, "--close-px", "a morphology kernel");
  require_count_in_range(f.threads, 0, 1024, "--threads", "0 = one per core");
}

imaging::HistoryOptions history_options(const ImagesFlags& f) {
  check_ranges(f);
  imaging::HistoryOptions h;
  imaging::ExtractOptions& o = h.extract;
  o = f.x;
  if (!f.roi.empty()) {
    const auto v = parse_int_list(f.roi, 4, "--roi");
    o.roi = {static_cast<int>(v[0]),
             static_cast<int>(v[1]),
             static_cast<int>(v[2]),
             static_cast<int>(v[3])};
  }
  o.px_per_m = units::per_mm_to_per_m(f.px_per_mm);
  h.width_m = units::mm_to_m(f.width_mm);
  h.skip_bad = f.skip_bad;
  h.threads = resolve_threads(f.threads);
  h.names.px_per_m = "--px-per-mm";
  h.names.width = "--width-mm";
  h.names.skip_bad = "--skip-bad";
  h.names.heavy = "--heavy";
  h.names.roi = "--roi";
  return h;
}

nlohmann::json parameters(const ImagesFlags& f, std::size_t skipped) {
  nlohmann::json p = to_json(f.analysis);
  // The flags as given (flag text, for provenance); the calibration used is on /interface.
  p.update({{"px_per_mm", f.px_per_mm},
            {"width_mm", f.width_mm},
            {"fps", f.fps},
            {"timestamps", f.timestamps.string()},
            {"time_column", f.time_column},
            {"roi", f.roi},
            {"wall_px", f.x.wall_px},
            {"heavy", name_of(kHeavyNames, f.x.heavy)},
            {"threshold", name_of(kThresholdNames, f.x.threshold)},
            {"level", f.x.fixed_level},
            {"prefilter", name_of(kPrefilterNames, f.x.prefilter)},
            {"open_px", f.x.open_px},
            {"close_px", f.x.close_px},
            {"rule", rule_name(f.x.rule)},
            {"skipped_frames", skipped}});
  return p;
}

int run_images(const ImagesFlags& f) {
  // 1. Flags and outputs first.
  std::vector<OutputPath> more;
  if (!f.csv_dir.empty()) more.push_back({"--csv-dir", f.csv_dir, true});
  std::vector<std::filesystem::path> inputs = {f.input};
  if (!f.timestamps.empty()) inputs.push_back(f.timestamps);
  check_outputs(f.output, inputs, more);
  if (!f.csv_dir.empty() && std::filesystem::exists(f.csv_dir / "interface_z_mm.csv") &&
      !f.output.force) {
    throw InputError("--csv-dir: '" + f.csv_dir.string() +
                     "' already holds CSV exports; pass --force to overwrite them");
  }
  const growth::AnalysisOptions analysis = analysis_options(f.analysis);
  const imaging::HistoryOptions ho = history_options(f);
  imaging::FrameSelection sel;
  sel.start = f.start;
  sel.step = f.step;
  sel.names = {.start = "--start", .stop = "--stop", .step = "--step"};
  if (f.stop >= 0) sel.stop = static_cast<std::size_t>(f.stop);
  imaging::TimeBase time;
  time.timestamps = f.timestamps;
  time.timestamps_column = f.time_column;
  time.names = {.fps = "--fps", .timestamps = "--timestamps"};
  if (f.fps_given) time.fps = f.fps;

  // 2. The frame loop: a folder (random access) or a video (front to back; shorter than its
  // header says is an error, unless --skip-bad: then a warning).
  imaging::FrameInput frames = imaging::open_frames(
      f.input, sel, time, {.allow_short = f.skip_bad, .allow_short_name = "--skip-bad"});
  // Frames are processed in parallel here; OpenCV's own pool would only oversubscribe the cores.
  cv::setNumThreads(1);
  Progress progress(
      "frames", frames.expected_frames(), Progress::resolve(f.output.progress, f.output.quiet));
  imaging::ExtractedHistory e = imaging::extract_history(frames, ho, &progress);
  for (const auto& w : e.warnings) {
    std::fprintf(stderr, "fingering: warning: %s; frame skipped\n", w.c_str());
  }
  nlohmann::json extra = {{"input", f.input.string()}};
  if (const auto& video = frames.video; video && video->truncated_at() > 0) {
    std::fprintf(
        stderr,
        "fingering: warning: %s: decoding stopped at frame %zu (the header promised more); "
        "%zu frames analysed\n",
        f.input.c_str(),
        video->truncated_at(),
        video->frames_decoded());
    extra["video_truncated_at_frame"] = video->truncated_at();
    extra["video_frames_decoded"] = video->frames_decoded();
  }

  // 3. The shared analysis.
  const growth::InterfaceAnalysis a = growth::analyse_interfaces(e.history, analysis);

  // 4. Outputs.
  results::Provenance prov;
  prov.kind = "images";
  prov.command_line = f.argv;
  prov.source_commit = source_commit();
  prov.inputs = e.frame_files;
  prov.parameters = parameters(f, e.skipped);
  results::write_images({f.output.out, f.output.summary}, prov, e, a, analysis, extra);
  if (!f.csv_dir.empty()) results::write_csv_exports(f.csv_dir, e.history, a, "--csv-dir");
  // Warned once the results are written: a failed write is then the run's only line.
  warn_if_other_basis(e.history, a.basis, a.edge_end_s);

  // 5. The account.
  if (!f.output.quiet) {
    if (e.skipped) std::printf("frames skipped         %zu\n", e.skipped);
    if (const auto n = results::frames_with_overhangs(e)) {
      std::printf("frames with overhangs  %zu (multi-valued interface; see /interface/overhang)\n",
                  n);
    }
  }
  print_analysis(a, f.output);
  print_written(f.output,
                f.csv_dir.empty() ? std::vector<std::filesystem::path>{}
                                  : std::vector<std::filesystem::path>{f.csv_dir});
  return 0;
}

}  // namespace

void register_images(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<ImagesFlags>();
  CLI::App* cmd = app.add_subcommand(
      "images", "frames or a video of the bed -> interface, spectra, growth rates, theory");
  cmd->add_option(
         "input",
         f->input,
         "folder of frames (PNG, TIFF, JPEG, BMP), a multi-page TIFF stack or a video file")
      ->required();
  cmd->add_option("--px-per-mm", f->px_per_mm, "calibration, pixels per mm");
  cmd->add_option("--width-mm", f->width_mm, "or: physical wall-to-wall width of the region, mm");
  cmd->add_option("--fps", f->fps, "frame rate, frames per second");
  cmd->add_option("--timestamps",
                  f->timestamps,
                  "or: CSV with one time per frame: one column, or a header row such as "
                  "frame,time_s (unit suffix _s, _ms, _us or _ns)");
  cmd->add_option("--time-column",
                  f->time_column,
                  "the --timestamps column with the time (default: the one named time, t or "
                  "timestamp, with an optional unit suffix)");
  cmd->add_option("--start", f->start, "first frame index (natural order)");
  cmd->add_option("--stop", f->stop, "stop before this frame index");
  cmd->add_option("--step", f->step, "use every n-th frame");
  cmd->add_option("--roi", f->roi, "x,y,w,h in px: the bed between the side walls");
  cmd->add_option("--wall-px", f->x.wall_px, "columns disregarded next to each side wall")
      ->capture_default_str();
  add_choice(*cmd, "--heavy", f->x.heavy, kHeavyNames, "heavy (top) phase: bright or dark");
  add_choice(*cmd, "--threshold", f->x.threshold, kThresholdNames, "otsu, fixed or adaptive");
  cmd->add_option("--level", f->x.fixed_level, "grey level for --threshold fixed");
  cmd->add_option("--adaptive-block", f->x.adaptive_block_px, "odd block size for adaptive, px");
  cmd->add_option("--adaptive-offset", f->x.adaptive_offset, "offset C for adaptive");
  add_choice(*cmd, "--prefilter", f->x.prefilter, kPrefilterNames, "none, median or gaussian");
  cmd->add_option("--prefilter-px", f->x.prefilter_px, "odd pre-filter kernel size, px");
  cmd->add_option("--open-px", f->x.open_px, "morphological opening size, px (0 = off)");
  cmd->add_option("--close-px", f->x.close_px, "morphological closing size, px (0 = off)");
  add_rule_flag(*cmd, f->x.rule, "");
  cmd->add_option("--threads", f->threads, "worker threads (0 = all cores)");
  cmd->add_flag("--skip-bad", f->skip_bad, "warn about unusable frames and leave them out");
  cmd->add_option("--csv-dir", f->csv_dir, "also export z(x,t) and A(k,t) as CSV here");
  add_analysis_flags(*cmd, f->analysis);
  add_output_flags(*cmd, f->output);
  cmd->callback([f, &run, argv, cmd] {
    f->argv = argv;
    f->px_given = cmd->count("--px-per-mm") > 0;
    f->width_given = cmd->count("--width-mm") > 0;
    f->fps_given = cmd->count("--fps") > 0;
    run = [f] { return run_images(*f); };
  });
}

}  // namespace fingering::app
