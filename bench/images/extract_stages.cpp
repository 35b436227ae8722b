// Where the time of `fingering images` goes after decoding: CPU time per frame of each stage of
// the interface extraction, on frames decoded once into memory. Not a test: built with the
// project (target fingering_bench_extract_stages), run by bench/images/run.sh.
//
//   fingering_bench_extract_stages DIR [--frames 40] [--px-per-mm 5] [--roi 4,0,1016,1024]
//
// One thread; thread CPU time (so other work on the machine does not count), best of 3 passes
// over the frames. Stages, each timed as a whole call of the public API:
//   decode              fingering::imaging::decode_frame (file read + cv::imdecode + grey)
//   otsu                otsu_threshold of the analysed region (histogram + Otsu)
//   segment             segment(): histogram, Otsu, contrast, binary mask
//   extract column      InterfaceExtractor, the paper's column rule
//   extract attached/0  InterfaceExtractor, attached rule, overhang_min_m = 0 (no opening)
//   extract attached    InterfaceExtractor, the default (attached, 3 mm overhang opening)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/interface.hpp"

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Best of `passes` of fn(i) over i = 0..n-1, in ms of CPU per call.
double ms_per_call(std::size_t n, const std::function<void(std::size_t)>& fn, int passes = 3) {
  double best = 1e30;
  for (int p = 0; p < passes; ++p) {
    const double t0 = thread_cpu_s();
    for (std::size_t i = 0; i < n; ++i) fn(i);
    best = std::min(best, thread_cpu_s() - t0);
  }
  return 1e3 * best / static_cast<double>(n);
}

int usage(const char* argv0) {
  std::fprintf(stderr, "usage: %s DIR [--frames N] [--px-per-mm P] [--roi x,y,w,h]\n", argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  namespace im = fingering::imaging;
  std::filesystem::path dir;
  std::size_t frames = 40;
  double px_per_mm = 5.0;
  im::Roi roi{4, 0, 1016, 1024};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--frames" && a + 1 < argc) {
      frames = static_cast<std::size_t>(std::max(1L, std::strtol(argv[++a], nullptr, 10)));
    } else if (arg == "--px-per-mm" && a + 1 < argc) {
      px_per_mm = std::strtod(argv[++a], nullptr);
    } else if (arg == "--roi" && a + 1 < argc) {
      if (std::sscanf(argv[++a], "%d,%d,%d,%d", &roi.x, &roi.y, &roi.width, &roi.height) != 4) {
        return usage(argv[0]);
      }
    } else if (!arg.empty() && arg[0] != '-' && dir.empty()) {
      dir = arg;
    } else {
      return usage(argv[0]);
    }
  }
  if (dir.empty()) return usage(argv[0]);
  cv::setNumThreads(1);
  try {
    // Frames spread over the whole run (early flat interface to late fingers).
    const std::vector<std::filesystem::path> all = im::list_frame_files(dir);
    std::vector<std::filesystem::path> files;
    frames = std::min(frames, all.size());
    for (std::size_t i = 0; i < frames; ++i) files.push_back(all[i * all.size() / frames]);
    std::vector<cv::Mat> grey;
    for (const auto& f : files) grey.push_back(im::decode_frame(f));

    im::ExtractOptions attached;
    attached.px_per_m = px_per_mm * 1e3;
    attached.roi = roi;
    im::ExtractOptions no_opening = attached;
    no_opening.overhang_min_m = 0.0;
    im::ExtractOptions column = attached;
    column.rule = im::InterfaceRule::kColumn;
    const im::Roi r = im::resolve_roi(attached, grey[0].size());
    const cv::Rect kept(r.x + attached.wall_px, r.y, r.width - 2 * attached.wall_px, r.height);

    im::InterfaceExtractor ex_attached(attached), ex_no_opening(no_opening), ex_column(column);
    double sink = 0.0;  // keeps the calls from being optimised away
    const std::size_t n = grey.size();
    struct Row {
      const char* name;
      double ms;
    };
    const std::vector<Row> rows = {
        {"decode",
         ms_per_call(
             n, [&](std::size_t i) { sink += im::decode_frame(files[i]).at<std::uint8_t>(0, 0); })},
        {"otsu", ms_per_call(n, [&](std::size_t i) { sink += im::otsu_threshold(grey[i](kept)); })},
        {"segment",
         ms_per_call(
             n, [&](std::size_t i) { sink += im::segment(grey[i](kept), attached).threshold; })},
        {"extract column",
         ms_per_call(n, [&](std::size_t i) { sink += ex_column(grey[i]).z_m[0]; })},
        {"extract attached/0",
         ms_per_call(n, [&](std::size_t i) { sink += ex_no_opening(grey[i]).z_m[0]; })},
        {"extract attached",
         ms_per_call(n, [&](std::size_t i) { sink += ex_attached(grey[i]).z_m[0]; })},
    };
    std::printf("stages: %zu frames of %dx%d px, one thread, CPU ms per frame (best of 3)\n",
                n,
                grey[0].cols,
                grey[0].rows);
    for (const auto& row : rows) std::printf("  %-20s %7.3f ms\n", row.name, row.ms);
    std::printf("(checksum %g)\n", sink);
  } catch (const fingering::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
