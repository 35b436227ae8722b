// The particles as camera frames (frames.hpp): the slab rendering of phases.cpp per snapshot,
// written with imaging's frame-file writer into a staging folder that is moved into place whole.
#include "fingering/phases/frames.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/frame_writer.hpp"

namespace fingering::phases {
namespace fs = std::filesystem;
namespace {

// Files this command writes; with force these (and only these) are replaced in the target.
bool is_our_file(const fs::path& p) {
  const std::string name = p.filename().string();
  return name == "times.csv" || name == "render.json" ||
         (name.rfind("frame_", 0) == 0 && imaging::is_image_file(p));
}

void check_target(const fs::path& folder, const FrameRenderOptions& o) {
  const std::string out = o.names.out + " " + folder.string();
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec)) throw InputError(out + ": exists and is not a folder");
    if (!fs::is_empty(folder, ec) && !o.force) {
      throw InputError(out + ": folder is not empty (" + o.names.force + " writes into it)");
    }
    return;
  }
  const fs::path parent = folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) {
    throw InputError(out + ": parent folder '" + parent.string() + "' does not exist");
  }
}

// The shortest text that reads back as the same double (std::to_chars), so the image front end's
// clock holds exactly the snapshot times (number_text's %g keeps 6 digits).
std::string exact_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void rename_or_throw(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw InputError(to.string() + ": cannot write (" + ec.message() + ")");
}

// Moves the staged files into the target: one rename of the folder when the target is absent
// (or empty), else (force) our old files are removed and each new one renamed in.
void publish(const fs::path& staged, const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(target, ec) || fs::is_empty(target, ec)) {
    if (fs::exists(target, ec)) fs::remove(target, ec);
    rename_or_throw(staged, target);
    return;
  }
  std::vector<fs::path> old;
  for (const auto& e : fs::directory_iterator(target, ec)) {
    if (e.is_regular_file(ec) && is_our_file(e.path())) old.push_back(e.path());
  }
  for (const auto& p : old) fs::remove(p, ec);
  std::vector<fs::path> ours;  // listed first: the loop below empties the folder it reads
  for (const auto& e : fs::directory_iterator(staged, ec)) ours.push_back(e.path());
  for (const auto& p : ours) rename_or_throw(p, target / p.filename());
}

}  // namespace

cv::Mat camera_frame(const particles::Snapshot& s,
                     const std::vector<std::uint8_t>& heavy,
                     const particles::Box& region,
                     const FrameRenderOptions& o) {
  RenderOptions ro;
  ro.px_per_m = o.px_per_m;
  ro.px_per_m_name = o.names.px_per_m;
  ro.x_lo = region.lo.x();
  ro.x_hi = region.hi.x();
  ro.z_lo = region.lo.z();
  ro.z_hi = region.hi.z();
  if (o.slab_depth_m > 0) {
    ro.y_lo = region.lo.y();
    ro.y_hi = region.lo.y() + o.slab_depth_m;
  }
  const cv::Mat mask = heavy_mask_from_grey(render_grey(s, heavy, ro));
  cv::Mat frame(mask.rows, mask.cols, CV_8U);
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    std::uint8_t* f = frame.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) f[c] = m[c] ? o.heavy_grey : o.light_grey;
  }
  return frame;
}

FrameRenderSummary render_frames(particles::SnapshotSource& source,
                                 const fs::path& out,
                                 const FrameRenderOptions& o,
                                 Progress* progress) {
  // "frames/" names the folder "frames" (the staging folder goes beside it, not into it).
  const fs::path folder = out.has_filename() ? out : out.parent_path();
  if (!(o.px_per_m > 0) || !std::isfinite(o.px_per_m)) {
    throw InputError(o.names.px_per_m + ": must be a positive resolution");
  }
  if (!(o.slab_depth_m >= 0) || !std::isfinite(o.slab_depth_m)) {
    throw InputError(o.names.slab_depth + ": must be 0 (the whole depth) or a positive depth");
  }
  if (o.heavy_grey == o.light_grey) {
    throw InputError("render: heavy and light greys must differ");
  }
  check_target(folder, o);
  TempFolder staging(folder);  // removed on error and on SIGINT/SIGTERM (core/atomic_file)

  FrameRenderSummary sum;
  struct Staged {
    double time_s;
    fs::path file;
    std::string source;
  };
  std::vector<Staged> staged;
  particles::Frame frame;
  bool first = true;
  while (source.next(frame)) {
    const particles::Snapshot& s = frame.snapshot;
    if (!s.time_known) {
      throw InputError(s.source +
                       ": the snapshot has no time (a dump without a time column needs the DEM "
                       "time step)");
    }
    if (first) {
      sum.region = analysis_region(s);
      const double depth = sum.region.hi.y() - sum.region.lo.y();
      if (o.slab_depth_m > 0 && o.slab_depth_m > depth * (1 + 1e-9)) {
        throw InputError(o.names.slab_depth + ": " + number_text(o.slab_depth_m) +
                         " m is deeper than the bed (" + number_text(depth) + " m from " +
                         s.source + ")");
      }
      sum.slab_depth_m = o.slab_depth_m > 0 ? o.slab_depth_m : depth;
      first = false;
    }
    const cv::Mat image = camera_frame(s, classify(s, o.rule), sum.region, o);
    if (staged.empty()) {
      sum.width_px = image.cols;
      sum.height_px = image.rows;
    }
    const fs::path file = staging.path() / ("staged_" + std::to_string(staged.size()) + ".png");
    imaging::write_frame_file(file, image, "png");
    staged.push_back({s.time_s, file, s.source});
    if (progress) progress->advance();
  }
  if (progress) progress->finish();
  if (staged.size() < 2) {
    throw InputError("render: " + std::to_string(staged.size()) +
                     " snapshot(s); frames of a growth need a time series");
  }
  // Frames in time order (shells sort dump.10000 before dump.2000).
  std::stable_sort(staged.begin(), staged.end(), [](const Staged& a, const Staged& b) {
    return a.time_s < b.time_s;
  });
  for (std::size_t i = 1; i < staged.size(); ++i) {
    if (!(staged[i].time_s > staged[i - 1].time_s)) {
      throw InputError(staged[i].source + ": snapshot time " + number_text(staged[i].time_s) +
                       " s repeats an earlier one (one copy of each step)");
    }
  }
  sum.frames = staged.size();
  sum.t_first_s = staged.front().time_s;
  sum.t_last_s = staged.back().time_s;
  sum.fps = static_cast<double>(sum.frames - 1) / (sum.t_last_s - sum.t_first_s);
  sum.uniform = true;
  const double step = 1.0 / sum.fps;
  std::string times = "time_s\n";
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t i = 0; i < staged.size(); ++i) {
    const std::string name = imaging::frame_file_name(i, staged.size(), "png");
    rename_or_throw(staged[i].file, staging.path() / name);
    times += exact_text(staged[i].time_s) + "\n";
    frames.push_back({{"file", name}, {"t_s", staged[i].time_s}, {"source", staged[i].source}});
    if (i > 0 && std::abs(staged[i].time_s - staged[i - 1].time_s - step) > 1e-6 * step)
      sum.uniform = false;
  }
  sum.inputs = source.inputs();
  const auto& lo = sum.region.lo;
  const auto& hi = sum.region.hi;
  const double mm = 1e3;
  nlohmann::json j = {
      {"format", "fingering-render"},
      {"version", 1},
      {"command", o.command_line},
      {"inputs", sum.inputs},
      {"units", {{"length", "mm"}, {"time", "s"}}},
      {"px_per_mm", o.px_per_m / mm},
      {"width_px", sum.width_px},
      {"height_px", sum.height_px},
      {"region_lo_mm", {lo.x() * mm, lo.y() * mm, lo.z() * mm}},
      {"region_hi_mm", {hi.x() * mm, hi.y() * mm, hi.z() * mm}},
      {"box_width_mm", (hi.x() - lo.x()) * mm},
      {"slab_depth_mm", sum.slab_depth_m * mm},
      {"front_wall", "y_lo"},
      {"heavy_grey", o.heavy_grey},
      {"light_grey", o.light_grey},
      {"heavy_phase", o.heavy_grey > o.light_grey ? "bright" : "dark"},
      {"fps", sum.fps},
      {"uniform_times", sum.uniform},
      {"frame_count", sum.frames},
      {"frames", frames},
  };
  write_text_atomically(staging.path() / "times.csv", times);
  write_text_atomically(staging.path() / "render.json", j.dump(1) + "\n");
  publish(staging.path(), folder);
  return sum;
}

}  // namespace fingering::phases
