// fingering images: a folder of frames (or one video) of the pseudo-2D bed -> interface z(x,t),
// spectra, growth rates with errors, onset, k_c and the theory comparison (paper Sec. 2D, 3).
//
//   fingering images frames/ --px-per-mm 4 --fps 25 --out results.h5 --summary summary.json
//
// Steps: 1. parse and check flags and outputs (nothing is written before the work is done);
// 2. decode and extract the interface of every selected frame in parallel, results in frame
// order, at most one frame per thread in memory; 3. the shared analysis (lib/growth);
// 4. results.h5 and summary.json, each written to a temporary file and renamed.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "analysis_flags.hpp"
#include "commands.hpp"
#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/interface.hpp"

namespace fingering::app {
namespace {

struct ImagesFlags {
  std::filesystem::path input;
  double px_per_mm = 0;
  double width_mm = 0;
  double fps = 0;
  std::filesystem::path timestamps;
  std::size_t start = 0, step = 1;
  long stop = -1;
  std::string roi;
  int wall_px = 10;
  std::string heavy = "bright";
  std::string threshold = "otsu";
  double level = 128;
  int adaptive_block = 301;
  double adaptive_offset = 0;
  std::string prefilter = "none";
  int prefilter_px = 5;
  int open_px = 0, close_px = 0;
  std::string rule = "attached";
  unsigned threads = 0;
  bool skip_bad = false;
  std::filesystem::path csv_dir;
  AnalysisFlags analysis;
  OutputFlags output;
  std::vector<std::string> argv;
};

// What one frame contributes; heavy images never leave the worker.
struct FrameResult {
  bool ok = false;
  std::string error;  // InputError text when !ok
  imaging::Interface interface;
};

imaging::ExtractOptions extract_options(const ImagesFlags& f, cv::Size frame) {
  imaging::ExtractOptions o;
  if (!f.roi.empty()) {
    const auto v = parse_int_list(f.roi, 4, "--roi");
    o.roi = {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
             static_cast<int>(v[3])};
  }
  const int roi_width = o.roi.width > 0 ? o.roi.width : frame.width;
  if (f.px_per_mm > 0 && f.width_mm > 0) {
    throw InputError("--px-per-mm and --width-mm: give one calibration, not both");
  }
  if (f.px_per_mm > 0) {
    o.px_per_m = f.px_per_mm * 1e3;
  } else if (f.width_mm > 0) {
    o.px_per_m = roi_width / (f.width_mm * 1e-3);
  } else {
    throw InputError("--px-per-mm: required (or --width-mm, the physical wall-to-wall width)");
  }
  o.wall_px = f.wall_px;
  o.heavy = f.heavy == "dark" ? imaging::HeavyPhase::kDark : imaging::HeavyPhase::kBright;
  o.threshold = f.threshold == "fixed"      ? imaging::ThresholdMethod::kFixed
                : f.threshold == "adaptive" ? imaging::ThresholdMethod::kAdaptive
                                            : imaging::ThresholdMethod::kOtsu;
  o.fixed_level = f.level;
  o.adaptive_block_px = f.adaptive_block;
  o.adaptive_offset = f.adaptive_offset;
  o.prefilter = f.prefilter == "median"     ? imaging::PreFilter::kMedian
                : f.prefilter == "gaussian" ? imaging::PreFilter::kGaussian
                                            : imaging::PreFilter::kNone;
  o.prefilter_px = f.prefilter_px;
  o.open_px = f.open_px;
  o.close_px = f.close_px;
  o.rule = f.rule == "column" ? imaging::InterfaceRule::kColumn : imaging::InterfaceRule::kAttached;
  return o;
}

FrameResult process(imaging::InterfaceExtractor& extract, const cv::Mat& grey,
                    const std::string& name, bool first) {
  FrameResult r;
  try {
    r.interface = extract(grey);
    const auto columns = r.interface.state.size();
    if (r.interface.status == imaging::FrameStatus::kNoInterface) {
      r.error = name + ": no interface found (the frame is all one phase; check --heavy, --roi "
                       "and the threshold)";
    } else if (first && 10 * r.interface.valid_columns < columns) {
      // A wrong --heavy or a bad ROI leaves a few columns where highlights touch the top row.
      // Checked on the first frame only, where the interface still spans the bed: late frames
      // whose fingers leave the ROI lose columns legitimately (they are flagged and filled).
      r.error = name + ": an interface in only " + std::to_string(r.interface.valid_columns) +
                " of " + std::to_string(columns) +
                " columns of the first frame (check --heavy, --roi and the threshold)";
    } else {
      r.ok = true;
    }
  } catch (const InputError& e) {
    r.error = name + ": " + e.what();
  }
  return r;
}

void write_csv(const std::filesystem::path& dir, const InterfaceHistory& h,
               const growth::InterfaceAnalysis& a) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--csv-dir: cannot create '" + dir.string() + "'");
  std::string z = "time_s";
  for (double x : h.x_m) z += "," + std::to_string(x * 1e3);
  z += "\n";
  char buf[64];
  for (std::size_t t = 0; t < h.frames(); ++t) {
    std::snprintf(buf, sizeof buf, "%.9g", h.time_s[t]);
    z += buf;
    for (std::size_t i = 0; i < h.columns(); ++i) {
      std::snprintf(buf, sizeof buf, ",%.6f", h.row(t)[i] * 1e3);
      z += buf;
    }
    z += "\n";
  }
  write_text_atomically(dir / "interface_z_mm.csv", z);
  std::string s = "time_s";
  for (double k : a.spectra.k_per_m) {
    std::snprintf(buf, sizeof buf, ",k=%.6g/mm", k * 1e-3);
    s += buf;
  }
  s += "\n";
  for (std::size_t t = 0; t < a.spectra.time_s.size(); ++t) {
    std::snprintf(buf, sizeof buf, "%.9g", a.spectra.time_s[t]);
    s += buf;
    for (const auto& mode : a.spectra.amplitude_m) {
      std::snprintf(buf, sizeof buf, ",%.6g", mode[t] * 1e3);
      s += buf;
    }
    s += "\n";
  }
  write_text_atomically(dir / "spectra_amplitude_mm.csv", s);
}

int run_images(const ImagesFlags& f) {
  // 1. Flags and outputs first.
  check_outputs(f.output);
  if (!f.csv_dir.empty() && std::filesystem::exists(f.csv_dir / "interface_z_mm.csv") &&
      !f.output.force) {
    throw InputError("--csv-dir: '" + f.csv_dir.string() +
                     "' already holds CSV exports; pass --force to overwrite them");
  }
  const growth::AnalysisOptions analysis = analysis_options(f.analysis);
  if (f.fps > 0 && !f.timestamps.empty()) {
    throw InputError("--fps and --timestamps: give one time base, not both");
  }
  if (f.step == 0) throw InputError("--step: expected a positive integer");
  imaging::FrameSelection sel;
  sel.start = f.start;
  sel.step = f.step;
  if (f.stop >= 0) sel.stop = static_cast<std::size_t>(f.stop);

  const auto kind = imaging::classify_source(f.input);
  std::optional<imaging::FolderSource> folder;
  std::optional<imaging::VideoReader> video;
  if (kind == imaging::SourceKind::kFolder) {
    folder.emplace(f.input, sel);
  } else {
    video.emplace(f.input, sel);
  }
  std::optional<imaging::FrameClock> clock;
  if (!f.timestamps.empty()) {
    clock = imaging::FrameClock::from_csv(f.timestamps);
    if (folder) clock->require_frames(folder->total());
  } else if (f.fps > 0) {
    clock = imaging::FrameClock::from_fps(f.fps);
  } else if (video && video->fps() > 0) {
    clock = imaging::FrameClock::from_fps(video->fps());
  } else {
    throw InputError("--fps: required (or --timestamps CSV)");
  }

  const unsigned threads =
      f.threads > 0 ? f.threads : std::max(1u, std::thread::hardware_concurrency());
  // Frames are processed in parallel here; OpenCV's own pool would only oversubscribe the cores.
  cv::setNumThreads(1);
  std::vector<FrameResult> frames;
  std::vector<std::string> names;
  std::vector<double> times;

  // 2. Decode and extract in parallel.
  if (folder) {
    const std::size_t n = folder->size();
    // The source has decoded its reference frame already: take size and depth from it.
    const imaging::ExtractOptions eo = extract_options(f, folder->frame_size());
    imaging::validate(eo, folder->frame_size(), folder->depth());
    frames.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Absolute, so a report made elsewhere can still find the frames.
      names.push_back(std::filesystem::absolute(folder->path(i)).lexically_normal().string());
      times.push_back(clock->time_s(folder->index(i)));
    }
    Progress progress("frames", n, Progress::terminal_enabled(f.output.quiet));
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      imaging::InterfaceExtractor extract(eo);
      for (std::size_t i = next++; i < n; i = next++) {
        try {
          frames[i] = process(extract, folder->read(i), names[i], i == 0);
        } catch (const InputError& e) {
          frames[i].error = e.what();
        }
        progress.advance();
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < std::min<std::size_t>(threads, n); ++t) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    progress.finish();
  } else {
    // Video: one reader, frames handed to the pool in batches (memory: one batch of frames).
    const std::size_t batch = 4 * threads;
    std::optional<imaging::ExtractOptions> eo;
    Progress progress("frames", video->frame_count_hint(),
                      Progress::terminal_enabled(f.output.quiet));
    std::vector<imaging::InterfaceExtractor> extractors;
    while (true) {
      std::vector<cv::Mat> mats;
      cv::Mat grey;
      std::size_t index = 0;
      while (mats.size() < batch && video->next(grey, index)) {
        if (!eo) {
          eo = extract_options(f, grey.size());
          imaging::validate(*eo, grey.size(), grey.depth());
          for (unsigned t = 0; t < threads; ++t) extractors.emplace_back(*eo);
        }
        mats.push_back(grey.clone());
        names.push_back(f.input.string() + " frame " + std::to_string(index));
        times.push_back(clock->time_s(index));
      }
      if (mats.empty()) break;
      const std::size_t base = frames.size();
      frames.resize(base + mats.size());
      std::atomic<std::size_t> next{0};
      auto worker = [&](unsigned t) {
        for (std::size_t i = next++; i < mats.size(); i = next++) {
          frames[base + i] = process(extractors[t], mats[i], names[base + i], base + i == 0);
          progress.advance();
        }
      };
      std::vector<std::thread> pool;
      for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker, t);
      worker(0);
      for (auto& th : pool) th.join();
    }
    progress.finish();
    if (frames.empty()) throw InputError(f.input.string() + ": no frames in the selection");
  }

  // Bad frames: an error, or with --skip-bad a warning and the frame is left out.
  InterfaceHistory h;
  std::vector<std::string> used;
  std::vector<double> thresholds, overhang_columns;
  std::vector<std::uint8_t> overhang;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    auto& fr = frames[i];
    if (!fr.ok) {
      if (!f.skip_bad) throw InputError(fr.error + " (pass --skip-bad to leave such frames out)");
      std::fprintf(stderr, "fingering: warning: %s; frame skipped\n", fr.error.c_str());
      ++skipped;
      continue;
    }
    const auto& in = fr.interface;
    if (h.x_m.empty()) {
      h.x_m = in.x_m;
      h.box_width_m = in.box_width_m;
    }
    h.time_s.push_back(times[i]);
    h.z_m.insert(h.z_m.end(), in.z_m.begin(), in.z_m.end());
    for (auto s : in.state) h.valid.push_back(s == imaging::ColumnState::kOk ? 1 : 0);
    overhang.insert(overhang.end(), in.overhang.begin(), in.overhang.end());
    thresholds.push_back(in.threshold);
    overhang_columns.push_back(static_cast<double>(in.overhang_columns));
    used.push_back(names[i]);
    fr = FrameResult{};  // release per-frame memory as we go
  }
  if (h.frames() < 2) {
    throw InputError(f.input.string() + ": " + std::to_string(h.frames()) +
                     " usable frame(s); the growth analysis needs a time series");
  }

  // 3. The shared analysis.
  const growth::InterfaceAnalysis a = growth::analyse_interfaces(h, analysis);

  // 4. Outputs.
  results::Provenance prov;
  prov.kind = "images";
  prov.command_line = f.argv;
  prov.inputs = used;
  prov.parameters = to_json(f.analysis);
  prov.parameters.update({{"px_per_mm", f.px_per_mm},
                          {"width_mm", f.width_mm},
                          {"fps", f.fps},
                          {"timestamps", f.timestamps.string()},
                          {"roi", f.roi},
                          {"wall_px", f.wall_px},
                          {"heavy", f.heavy},
                          {"threshold", f.threshold},
                          {"level", f.level},
                          {"prefilter", f.prefilter},
                          {"open_px", f.open_px},
                          {"close_px", f.close_px},
                          {"rule", f.rule},
                          {"skipped_frames", skipped}});
  std::size_t overhang_frames = 0;
  for (double c : overhang_columns) overhang_frames += c > 0;
  const nlohmann::json extra_summary = {{"input", f.input.string()},
                                        {"skipped_frames", skipped},
                                        {"frames_with_overhangs", overhang_frames}};
  write_outputs(
      f.output, prov, h, a, analysis,
      [&](const results::Group&, const results::Group& interface) {
        interface.write("threshold", thresholds, "grey level",
                        "threshold used per frame (Otsu, fixed, or mean adaptive level)");
        interface.write("overhang_columns", overhang_columns, "columns",
                        "columns with a multi-valued interface, per frame");
        interface.write("overhang", overhang, h.frames(), h.columns(),
                        "1 where the interface is multi-valued (overhang), [time, x]");
        interface.write_strings("frame_files", used, "the frame behind each time");
      },
      extra_summary);
  if (!f.csv_dir.empty()) write_csv(f.csv_dir, h, a);
  if (skipped && !f.output.quiet) std::printf("frames skipped         %zu\n", skipped);
  if (overhang_frames && !f.output.quiet) {
    std::printf("frames with overhangs  %zu (multi-valued interface; see /interface/overhang)\n",
                overhang_frames);
  }
  print_analysis(a, f.output);
  if (!f.output.quiet) std::printf("wrote                  %s\n", f.output.out.c_str());
  return 0;
}

}  // namespace

void register_images(CLI::App& app, Runner& run, const std::vector<std::string>& argv) {
  auto f = std::make_shared<ImagesFlags>();
  CLI::App* cmd = app.add_subcommand(
      "images", "frames or a video of the bed -> interface, spectra, growth rates, theory");
  cmd->add_option("input", f->input, "folder of frames (PNG, TIFF, JPEG, BMP) or a video file")
      ->required();
  cmd->add_option("--px-per-mm", f->px_per_mm, "calibration, pixels per mm");
  cmd->add_option("--width-mm", f->width_mm,
                  "or: physical wall-to-wall width of the region, mm");
  cmd->add_option("--fps", f->fps, "frame rate, frames per second");
  cmd->add_option("--timestamps", f->timestamps,
                  "or: CSV with one time in s per frame of the folder");
  cmd->add_option("--start", f->start, "first frame index (natural order)");
  cmd->add_option("--stop", f->stop, "stop before this frame index");
  cmd->add_option("--step", f->step, "use every n-th frame");
  cmd->add_option("--roi", f->roi, "x,y,w,h in px: the bed between the side walls");
  cmd->add_option("--wall-px", f->wall_px, "columns disregarded next to each side wall")
      ->capture_default_str();
  cmd->add_option("--heavy", f->heavy, "heavy (top) phase: bright or dark")
      ->check(CLI::IsMember({"bright", "dark"}))
      ->capture_default_str();
  cmd->add_option("--threshold", f->threshold, "otsu, fixed or adaptive")
      ->check(CLI::IsMember({"otsu", "fixed", "adaptive"}))
      ->capture_default_str();
  cmd->add_option("--level", f->level, "grey level for --threshold fixed");
  cmd->add_option("--adaptive-block", f->adaptive_block, "odd block size for adaptive, px");
  cmd->add_option("--adaptive-offset", f->adaptive_offset, "offset C for adaptive");
  cmd->add_option("--prefilter", f->prefilter, "none, median or gaussian")
      ->check(CLI::IsMember({"none", "median", "gaussian"}))
      ->capture_default_str();
  cmd->add_option("--prefilter-px", f->prefilter_px, "odd pre-filter kernel size, px");
  cmd->add_option("--open-px", f->open_px, "morphological opening size, px (0 = off)");
  cmd->add_option("--close-px", f->close_px, "morphological closing size, px (0 = off)");
  cmd->add_option("--rule", f->rule,
                  "interface rule: attached (boundary of the heavy region attached to the top; "
                  "ignores specks) or column (the paper's first heavy->light change)")
      ->check(CLI::IsMember({"attached", "column"}))
      ->capture_default_str();
  cmd->add_option("--threads", f->threads, "worker threads (0 = all cores)");
  cmd->add_flag("--skip-bad", f->skip_bad, "warn about unusable frames and leave them out");
  cmd->add_option("--csv-dir", f->csv_dir, "also export z(x,t) and A(k,t) as CSV here");
  add_analysis_flags(*cmd, f->analysis);
  add_output_flags(*cmd, f->output);
  cmd->callback([f, &run, argv] {
    f->argv = argv;
    run = [f] { return run_images(*f); };
  });
}

}  // namespace fingering::app
