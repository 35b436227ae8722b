#include "fingering/results/images_io.hpp"

#include <cstdio>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/units.hpp"

namespace fingering::results {

void write_csv_exports(const std::filesystem::path& dir,
                       const InterfaceHistory& h,
                       const growth::InterfaceAnalysis& a,
                       const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(what + ": cannot create '" + dir.string() + "' (" + ec.message() + ")");
  std::string z = "time_s";
  for (double x : h.x_m) z += "," + std::to_string(units::m_to_mm(x));
  z += "\n";
  char buf[64];
  for (std::size_t t = 0; t < h.frames(); ++t) {
    std::snprintf(buf, sizeof buf, "%.9g", h.time_s[t]);
    z += buf;
    for (std::size_t i = 0; i < h.columns(); ++i) {
      std::snprintf(buf, sizeof buf, ",%.6f", units::m_to_mm(h.row(t)[i]));
      z += buf;
    }
    z += "\n";
  }
  write_text_atomically(dir / "interface_z_mm.csv", z);
  std::string s = "time_s";
  for (double k : a.spectra.k_per_m) {
    std::snprintf(buf, sizeof buf, ",k=%.6g/mm", units::per_m_to_per_mm(k));
    s += buf;
  }
  s += "\n";
  for (std::size_t t = 0; t < a.spectra.time_s.size(); ++t) {
    std::snprintf(buf, sizeof buf, "%.9g", a.spectra.time_s[t]);
    s += buf;
    for (const auto& mode : a.spectra.amplitude_m) {
      std::snprintf(buf, sizeof buf, ",%.6g", units::m_to_mm(mode[t]));
      s += buf;
    }
    s += "\n";
  }
  write_text_atomically(dir / "spectra_amplitude_mm.csv", s);
}

std::size_t frames_with_overhangs(const imaging::ExtractedHistory& e) {
  std::size_t n = 0;
  for (double c : e.overhang_columns) n += c > 0;
  return n;
}

void write_images(const OutputPaths& paths,
                  const Provenance& provenance,
                  const imaging::ExtractedHistory& e,
                  const growth::InterfaceAnalysis& analysis,
                  const growth::AnalysisOptions& options,
                  const nlohmann::json& summary_extra) {
  nlohmann::json summary = summary_extra;
  summary["skipped_frames"] = e.skipped;
  summary["frames_with_overhangs"] = frames_with_overhangs(e);
  const InterfaceHistory& h = e.history;
  write_results(
      paths,
      provenance,
      h,
      analysis,
      options,
      [&](const Group&, const Group& interface) {
        const auto& c = e.calibration;
        interface.attr("px_per_mm", units::per_m_to_per_mm(c.px_per_m));
        interface.attr("roi_x_px", std::int64_t{c.roi_px.x});
        interface.attr("roi_y_px", std::int64_t{c.roi_px.y});
        interface.attr("roi_width_px", std::int64_t{c.roi_px.width});
        interface.attr("roi_height_px", std::int64_t{c.roi_px.height});
        interface.attr("wall_px", std::int64_t{c.wall_px});
        interface.attr("frame_width_px", std::int64_t{c.frame_width_px});
        interface.attr("frame_height_px", std::int64_t{c.frame_height_px});
        interface.write("threshold",
                        e.threshold,
                        "grey level",
                        "threshold used per frame (Otsu, fixed, or mean adaptive level)");
        interface.write("overhang_columns",
                        e.overhang_columns,
                        "columns",
                        "columns with a multi-valued interface, per frame");
        interface.write("overhang",
                        e.overhang,
                        h.frames(),
                        h.columns(),
                        "1 where the interface is multi-valued (overhang), [time, x]");
        interface.write_strings("frame_files", e.frame_files, "the frame behind each time");
      },
      summary);
}

}  // namespace fingering::results
