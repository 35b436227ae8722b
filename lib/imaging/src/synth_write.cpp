// Writing synthetic frame sets: image files (encoded in memory, written via AtomicOutput) and
// truth.json.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parallel.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/core/version.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/frame_writer.hpp"
#include "fingering/imaging/synth.hpp"
#include "synth_model.hpp"

namespace fingering::imaging {
namespace {

void check_format(const SynthOptions& o, const SynthWriteOptions& w) {
  const std::string& format = w.format;
  frame_extension(format, w.names.format);
  if (o.bit_depth == 16 && format != "png" && format != "tiff") {
    throw InputError(w.names.bit_depth + " 16: " + w.names.format + " " + format +
                     " holds 8-bit images only (use png or tiff)");
  }
}

bool is_our_file(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return name == "truth.json" || (name.rfind("frame_", 0) == 0 && is_image_file(p));
}

void prepare_folder(const std::filesystem::path& folder, const SynthWriteOptions& w) {
  const std::string out = w.names.out + " " + folder.string();
  std::error_code ec;
  if (std::filesystem::exists(folder, ec)) {
    if (!std::filesystem::is_directory(folder, ec)) {
      throw InputError(out + ": exists and is not a folder");
    }
    bool empty = true;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
      (void)entry;
      empty = false;
      break;
    }
    if (!empty && !w.force) {
      throw InputError(out + ": folder is not empty (" + w.names.force + " writes into it)");
    }
    if (!empty) {
      // Stale frames from a longer earlier run would join a later analysis of this folder, so
      // remove what this command writes (frame_* images, truth.json) and nothing else.
      std::vector<std::filesystem::path> ours;
      for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        if (entry.is_regular_file(ec) && is_our_file(entry.path())) ours.push_back(entry.path());
      }
      for (const auto& p : ours) std::filesystem::remove(p, ec);
    }
    return;
  }
  const auto parent = folder.has_parent_path() ? folder.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, ec)) {
    throw InputError(out + ": parent folder '" + parent.string() + "' does not exist");
  }
  if (!std::filesystem::create_directory(folder, ec) || ec) {
    throw InputError(out + ": cannot create folder (" + ec.message() + ")");
  }
}

void write_frame(const SynthOptions& o,
                 const std::filesystem::path& folder,
                 const std::string& format,
                 std::size_t frame) {
  write_frame_file(folder / frame_file_name(o, frame, format), render_frame(o, frame), format);
}

}  // namespace

std::string frame_extension(const std::string& format, const std::string& what) {
  if (format == "png") return ".png";
  if (format == "tiff") return ".tiff";
  if (format == "jpg") return ".jpg";
  if (format == "bmp") return ".bmp";
  throw InputError(what + ": expected png, tiff, jpg or bmp, got '" + format + "'");
}

std::string frame_file_name(std::size_t frame, std::size_t count, const std::string& format) {
  std::size_t digits = 4;
  for (std::size_t n = count > 0 ? count - 1 : 0; n >= 10000; n /= 10) ++digits;
  std::string index = std::to_string(frame);
  if (index.size() < digits) index.insert(0, digits - index.size(), '0');
  return "frame_" + index + frame_extension(format);
}

std::string frame_file_name(const SynthOptions& o, std::size_t frame, const std::string& format) {
  return frame_file_name(frame, o.frames, format);
}

void write_frame_file(const std::filesystem::path& path,
                      const cv::Mat& image,
                      const std::string& format) {
  std::vector<int> params;
  if (format == "png") params = {cv::IMWRITE_PNG_COMPRESSION, 1};  // speed over size
  if (format == "jpg") params = {cv::IMWRITE_JPEG_QUALITY, 95};
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(frame_extension(format), image, bytes, params)) {
    throw InputError(path.string() + ": cannot encode image");
  }
  AtomicOutput out(path);
  out.write_all(bytes.data(), bytes.size());
  out.commit();
}

std::string truth_json(const SynthOptions& o, const SynthWriteOptions& w) {
  using nlohmann::json;
  const double L = box_width_m(o);
  const double mm = 1e3;
  json j;
  j["format"] = "fingering-synth-truth";
  j["version"] = 1;
  j["toolkit_version"] = kVersion;
  if (!w.command_line.empty()) j["command"] = w.command_line;
  j["units"] = {
      {"length", "mm"}, {"k", "cycles per mm"}, {"n", "1/s"}, {"time", "s"}, {"phase", "rad"}};
  j["model"] =
      "z(x,t) = z0 + sum_m a_m(t) cos(2 pi m x / L + phase_m) (wall modes: a_m(t) "
      "sign(cos phase_m) cos(pi m x / L)), a_m(t) = sqrt(plateau_m^2 + "
      "(A0_m exp(n_m t))^2), onset_m = ln(plateau_m / A0_m) / n_m; x from the left side wall "
      "(left edge of box_roi_px), z above the bottom edge of the frame, L = box_width_mm; heavy "
      "above z";
  const Roi roi = interior_roi(o);
  j["geometry"] = {
      {"width_px", o.width_px},
      {"height_px", o.height_px},
      {"px_per_mm", o.px_per_m / mm},
      {"wall_px", o.wall_px},
      {"box_roi_px", {roi.x, roi.y, roi.width, roi.height}},
      {"box_width_mm", L * mm},
      {"height_mm", o.height_px / o.px_per_m * mm},
      {"z0_mm", mean_height_m(o) * mm},
      {"heavy_phase", o.heavy == HeavyPhase::kBright ? "bright" : "dark"},
  };
  static_assert(detail::kMaxTextureStrain == 0.3, "the texture note below spells it");
  j["particles"] = {
      {"d_heavy_mm", o.d_heavy_m * mm},
      {"d_light_mm", o.d_light_m * mm},
      {"d_heavy_px", o.d_heavy_m * o.px_per_m},
      {"d_light_px", o.d_light_m * o.px_per_m},
      {"heavy_grey", o.heavy_grey},
      {"light_grey", o.light_grey},
      {"noise_sd", o.noise_sd},
      {"highlights_per_mpx", o.highlights_per_mpx},
      // The grains are the material (docs/imaging.md, "Grain texture"): a site at height h of
      // the flat reference bed moves to h + g sum_m a_m(t) c_m(x) exp(-k_m |h - z0|).
      {"texture",
       "advected: each grain moves vertically with the interface's displacement, decaying as "
       "exp(-k |z - z0|) per mode, and keeps its phase; the grains follow a share g = min(1, "
       "0.3 / sum_m k_m |a_m(t)|) of it (1 until the fingers are large; beyond, the rest passes "
       "through them)"},
  };
  json modes = json::array();
  std::size_t dominant = 0;
  for (std::size_t i = 0; i < o.modes.size(); ++i) {
    const SynthMode& m = o.modes[i];
    if (m.n_per_s > o.modes[dominant].n_per_s) dominant = i;
    modes.push_back({{"m", m.m},
                     {"k_per_mm", m.k_per_m(L) / mm},
                     {"wavelength_mm", 1.0 / m.k_per_m(L) * mm},
                     {"wall", m.wall},
                     {"n_per_s", m.n_per_s},
                     {"A0_mm", m.a0_m * mm},
                     {"plateau_mm", m.plateau_m * mm},
                     {"phase_rad", m.phase_rad},
                     {"onset_s", m.onset_s()}});
  }
  j["modes"] = modes;
  // The basis the modes live in, i.e. the --basis that analyses them without leakage.
  j["basis"] = modes_basis_name(o.modes);
  j["dominant_mode"] = {{"index", dominant},
                        {"m", o.modes[dominant].m},
                        {"k_per_mm", o.modes[dominant].k_per_m(L) / mm},
                        {"n_per_s", o.modes[dominant].n_per_s}};
  j["overhang"] = o.overhang;
  j["bit_depth"] = o.bit_depth;
  j["file_format"] = w.format;
  j["seed"] = o.seed;
  j["fps"] = o.fps;
  j["fluctuations"] = {
      {"rms_mm", o.fluct_rms_m * mm}, {"tau_s", o.fluct_tau_s}, {"wall_modes", o.fluct_modes}};
  j["frame_count"] = o.frames;
  json frames = json::array();
  for (std::size_t f = 0; f < o.frames; ++f) {
    const double t = frame_time_s(o, f);
    json amps = json::array();
    for (const SynthMode& m : o.modes) amps.push_back(m.amplitude_m(t) * mm);
    frames.push_back({{"file", frame_file_name(o, f, w.format)}, {"t_s", t}, {"a_mm", amps}});
  }
  j["frames"] = frames;
  return j.dump(1) + "\n";
}

void write_synth_frames(const SynthOptions& o,
                        const std::filesystem::path& folder,
                        const SynthWriteOptions& w,
                        Progress* progress) {
  validate(o);
  check_format(o, w);
  // One frame per worker in flight, at most 256 (and no more than there are frames).
  unsigned threads = w.threads == 0 ? default_threads() : w.threads;
  threads = std::clamp<unsigned>(
      threads, 1u, static_cast<unsigned>(std::min<std::size_t>(o.frames, 256)));
  // Bytes one frame in flight holds: the float canvas and the float noise field (4 + 4 per px),
  // the 8/16-bit image and its encoded copy (at most 2 + 2 per px).
  constexpr double kRenderBytesPerPx = 12.0;
  require_memory_budget(kRenderBytesPerPx * o.width_px * o.height_px * threads,
                        default_memory_limit_bytes(),
                        "rendering " + std::to_string(threads) + " frames of " +
                            std::to_string(o.width_px) + "x" + std::to_string(o.height_px) +
                            " px at once",
                        "pass fewer " + w.names.threads + " or smaller " + o.names.width_px + "/" +
                            o.names.height_px);
  prepare_folder(folder, w);  // only once every check has passed
  parallel_for(o.frames, threads, [&](std::size_t f, unsigned) {
    write_frame(o, folder, w.format, f);
    if (progress) progress->advance();
  });
  write_text_atomically(folder / "truth.json", truth_json(o, w));
}

}  // namespace fingering::imaging
