// Parse rate of the dump custom reader (MB/s on one thread). Not a test: run by hand.
//
//   fingering_particles_bench_parse_dump                  # writes a ~100 MB dump to /tmp, parses
//   it fingering_particles_bench_parse_dump --mb 20 --keep   # smaller, and keep the file
//   fingering_particles_bench_parse_dump --file dump.txt  # parse an existing dump
//
// The generated file has one snapshot with the 16 columns of the LIGGGHTS sample
// (id type x y z vx vy vz fx fy fz radius mass omegax omegay omegaz) printed with "%g" like
// LIGGGHTS, so it can be compared with
//   /usr/bin/python3 -c "import numpy,time; t=time.time(); numpy.loadtxt('FILE', skiprows=9);
//                        print(time.time()-t)"
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/particles/dump_custom.hpp"

namespace {

void generate(const std::string& path, double megabytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::exit(1);
  }
  // About 157 bytes per atom line with these magnitudes.
  const auto n = static_cast<long>(megabytes * 1e6 / 157.0);
  std::fprintf(
      f, "ITEM: TIMESTEP\n80000\nITEM: NUMBER OF ATOMS\n%ld\nITEM: BOX BOUNDS ff pp ff\n", n);
  std::fprintf(f, "-0.001 0.041\n0 0.006\n-0.001 0.045\n");
  std::fprintf(f,
               "ITEM: ATOMS id type x y z vx vy vz fx fy fz radius mass omegax omegay omegaz \n");
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (long i = 0; i < n; ++i) {
    const int type = u(rng) < 0.25 ? 1 : 2;
    const double r = type == 1 ? 0.00085 : 0.00058;
    std::fprintf(f,
                 "%ld %d %g %g %g %g %g %g %g %g %g %g %g %g %g %g \n",
                 i + 1,
                 type,
                 0.04 * u(rng),
                 0.006 * u(rng),
                 0.03 * u(rng),
                 0.05 * g(rng),
                 0.05 * g(rng),
                 0.05 * g(rng),
                 1e-5 * g(rng),
                 1e-5 * g(rng),
                 1e-5 * g(rng),
                 r,
                 (type == 1 ? 2500.0 : 6000.0) * 4.18879 * r * r * r,
                 g(rng),
                 g(rng),
                 g(rng));
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  double megabytes = 100.0;
  std::string file;
  bool keep = false;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--mb") == 0 && a + 1 < argc) {
      megabytes = std::atof(argv[++a]);
    } else if (std::strcmp(argv[a], "--file") == 0 && a + 1 < argc) {
      file = argv[++a];
    } else if (std::strcmp(argv[a], "--keep") == 0) {
      keep = true;
    } else {
      std::fprintf(stderr, "usage: %s [--mb MB] [--file DUMP] [--keep]\n", argv[0]);
      return 2;
    }
  }
  bool generated = false;
  if (file.empty()) {
    file = (std::filesystem::temp_directory_path() / "fingering_bench_dump.txt").string();
    std::printf("generating %s (~%.0f MB)\n", file.c_str(), megabytes);
    generate(file, megabytes);
    generated = true;
  }
  const double mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
  // Pass 1 starts from an empty Snapshot (allocation and first touch of its arrays included);
  // later passes reuse it, as streaming through a file of many snapshots does.
  double first = 0.0;
  double best = 1e30;
  std::size_t atoms = 0;
  try {
    fingering::particles::Snapshot s;
    for (int rep = 0; rep < 4; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      fingering::particles::DumpCustomReader reader(file);
      atoms = 0;
      while (reader.next(s)) atoms += s.size();
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (rep == 0) {
        first = dt;
      } else {
        best = std::min(best, dt);
      }
    }
  } catch (const fingering::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  std::printf("%s: %.1f MB, %zu atoms\n", file.c_str(), mb, atoms);
  std::printf("  first pass (fresh arrays): %.3f s = %.0f MB/s\n", first, mb / first);
  std::printf("  best of 3 (arrays reused): %.3f s = %.0f MB/s (%.2f M atoms/s)\n",
              best,
              mb / best,
              static_cast<double>(atoms) / best / 1e6);
  if (generated && !keep) std::filesystem::remove(file);
  return 0;
}
