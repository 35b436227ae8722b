// Wall and CPU time per pass of fingering's dump custom reader over one file, with fresh arrays
// for every snapshot (what numpy.loadtxt and pandas do) or one Snapshot reused for all (the
// streaming use). Complements lib/particles/bench/parse_dump.cpp, which reports wall time only:
// on a shared machine the first pass of a new process also waits for the CPU, so CPU time is
// the steadier measure. Not a test: built with the project (target
// fingering_bench_parse_cpu), run by bench/dumps/run.sh.
//
//   fingering_bench_parse_cpu DUMP [--passes 3]
//
// Prints, per mode, the best pass by CPU time:
//   parse_cpu mode=fresh passes=3 mb=100.1 wall_s=0.250 cpu_s=0.240 cpu_mb_per_s=417.1 atoms=649350
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/particles/dump_custom.hpp"

namespace {

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  int passes = 3;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--passes" && a + 1 < argc) {
      passes = std::max(1, std::atoi(argv[++a]));
    } else if (!arg.empty() && arg[0] != '-' && file.empty()) {
      file = arg;
    } else {
      std::fprintf(stderr, "usage: %s DUMP [--passes N]\n", argv[0]);
      return 2;
    }
  }
  if (file.empty()) {
    std::fprintf(stderr, "usage: %s DUMP [--passes N]\n", argv[0]);
    return 2;
  }
  try {
    const double mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
    for (const bool fresh : {true, false}) {
      double best_cpu = 1e30, best_wall = 0.0;
      std::size_t atoms = 0;
      fingering::particles::Snapshot reused;
      for (int p = 0; p < passes; ++p) {
        const auto w0 = std::chrono::steady_clock::now();
        const double c0 = cpu_s();
        fingering::particles::DumpCustomReader reader(file);
        atoms = 0;
        if (fresh) {
          while (auto s = reader.next()) atoms += s->size();
        } else {
          while (reader.next(reused)) atoms += reused.size();
        }
        const double c = cpu_s() - c0;
        const double w =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        if (c < best_cpu) {
          best_cpu = c;
          best_wall = w;
        }
      }
      std::printf(
          "parse_cpu mode=%s passes=%d mb=%.1f wall_s=%.3f cpu_s=%.3f cpu_mb_per_s=%.1f "
          "atoms=%zu\n",
          fresh ? "fresh" : "reused",
          passes,
          mb,
          best_wall,
          best_cpu,
          mb / best_cpu,
          atoms);
    }
  } catch (const fingering::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "error: %s: %s\n", file.c_str(), e.code().message().c_str());
    return 2;
  }
  return 0;
}
