// The floor of `fingering images` on a folder of frames: decode every image and nothing else.
// Not a test: built with the project (target fingering_bench_decode_only), run by
// bench/images/run.sh.
//
//   fingering_bench_decode_only DIR [--threads 2]
//
// Workers take the next file from one atomic index (as `fingering images` does) and
// cv::imread(IMREAD_UNCHANGED) it; the decoded image is dropped at once. Prints one line:
//   decode_only frames=500 threads=2 seconds=4.123 fps=121.3 megapixels=524.3 bytes=407000000
// The time covers listing the folder, decoding and joining the threads (not process start-up).
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <vector>

namespace {

bool is_image(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg" ||
         ext == ".bmp";
}

int usage(const char* argv0) {
  std::fprintf(stderr, "usage: %s DIR [--threads N]\n", argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir;
  unsigned threads = 2;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--threads" && a + 1 < argc) {
      const long t = std::strtol(argv[++a], nullptr, 10);
      if (t < 1) return usage(argv[0]);
      threads = static_cast<unsigned>(t);
    } else if (!arg.empty() && arg[0] != '-' && dir.empty()) {
      dir = arg;
    } else {
      return usage(argv[0]);
    }
  }
  if (dir.empty()) return usage(argv[0]);
  // Same as `fingering images`: the frames are the parallelism, not OpenCV's pool.
  cv::setNumThreads(1);

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && is_image(e.path())) files.push_back(e.path());
  }
  if (ec || files.empty()) {
    std::fprintf(stderr, "%s: no image files\n", dir.c_str());
    return 2;
  }
  std::sort(files.begin(), files.end());

  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> failed{0};
  std::atomic<unsigned long long> pixels{0};
  auto worker = [&] {
    unsigned long long mine = 0;
    for (std::size_t i = next++; i < files.size(); i = next++) {
      const cv::Mat image = cv::imread(files[i].string(), cv::IMREAD_UNCHANGED);
      if (image.empty()) {
        ++failed;
        continue;
      }
      mine += static_cast<unsigned long long>(image.total());
    }
    pixels += mine;
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (failed > 0) {
    std::fprintf(stderr, "%s: %zu file(s) did not decode\n", dir.c_str(), failed.load());
    return 1;
  }
  unsigned long long bytes = 0;
  for (const auto& f : files) bytes += std::filesystem::file_size(f, ec);
  std::printf(
      "decode_only frames=%zu threads=%u seconds=%.3f fps=%.1f megapixels=%.1f bytes=%llu\n",
      files.size(),
      threads,
      seconds,
      static_cast<double>(files.size()) / seconds,
      static_cast<double>(pixels.load()) / 1e6,
      bytes);
  return 0;
}
