// Speed of the coarse-graining on a paper-sized bed: 200,000 particles in 200 x 10 x 200 mm with
// about 2 contacts per particle, one snapshot onto a 1D profile (dz = 1 mm) and onto a 2D x-z
// map (1 x 1 mm). Not a test: built with the project, run by hand.
//
//   fingering_coarsegrain_bench                          # Heaviside, w = 2 mm, 2 threads
//   fingering_coarsegrain_bench --kernel lucy --threads 1 --width-mm 1.5
//   fingering_coarsegrain_bench --dump /tmp/cgbench      # also write the bed and the results as
//                                                        # .npy for bench/coarsegrain_numpy.py
//
// The bed is a jittered lattice (spacing ~1.26 mm) of light large particles below heavy small
// ones, random velocities, and contacts to the +x and +z lattice neighbours with random forces:
// the structure is irrelevant to the timing, only the counts and sizes matter.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/error.hpp"

namespace {

using fingering::coarsegrain::Fields;
using fingering::coarsegrain::Options;
namespace particles = fingering::particles;

struct Bed {
  particles::Snapshot snap;
  particles::Contacts contacts;
  std::vector<std::int64_t> ci, cj;  ///< contact rows as particle indices (for the .npy)
};

Bed make_bed(int target) {
  Bed bed;
  auto& s = bed.snap;
  s.source = "bench bed";
  s.box.hi = Eigen::Vector3d(0.2, 0.01, 0.2);
  const double a = std::cbrt(0.2 * 0.01 * 0.2 / target);
  const int nx = static_cast<int>(std::lround(0.2 / a)),
            ny = static_cast<int>(std::lround(0.01 / a));
  const int nz = (target + nx * ny - 1) / (nx * ny);
  const double ax = 0.2 / nx, ay = 0.01 / ny, az = 0.2 / nz;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::int64_t> at(static_cast<std::size_t>(nx) * ny * nz, -1);
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        if (static_cast<int>(s.size()) >= target) break;
        const bool heavy = iz >= nz / 2;
        const double r = (heavy ? 0.58e-3 : 0.62e-3) * (1.0 + 0.1 * u(rng));
        const double rho = heavy ? 6000.0 : 2500.0;
        at[static_cast<std::size_t>(ix + nx * (iy + ny * iz))] =
            static_cast<std::int64_t>(s.size());
        s.id.push_back(static_cast<std::int64_t>(s.size()) + 1);
        s.type.push_back(heavy ? 2 : 1);
        s.position_m.emplace_back((ix + 0.5 + 0.1 * u(rng)) * ax,
                                  (iy + 0.5 + 0.1 * u(rng)) * ay,
                                  (iz + 0.5 + 0.1 * u(rng)) * az);
        s.velocity_m_per_s.emplace_back(0.01 * g(rng), 0.01 * g(rng), 0.01 * g(rng));
        s.radius_m.push_back(r);
        s.mass_kg.push_back(rho * 4.0 / 3.0 * std::numbers::pi * r * r * r);
      }
  auto& c = bed.contacts;
  c.source = "bench contacts";
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const std::int64_t i = at[static_cast<std::size_t>(ix + nx * (iy + ny * iz))];
        if (i < 0) continue;
        for (int dir = 0; dir < 2; ++dir) {
          const int jx = ix + (dir == 0), jz = iz + (dir == 1);
          if (jx >= nx || jz >= nz) continue;
          const std::int64_t j = at[static_cast<std::size_t>(jx + nx * (iy + ny * jz))];
          if (j < 0) continue;
          const Eigen::Vector3d b =
              s.position_m[static_cast<std::size_t>(j)] - s.position_m[static_cast<std::size_t>(i)];
          c.id_i.push_back(i + 1);
          c.id_j.push_back(j + 1);
          c.force_on_i_n.push_back(-1e-3 * (1.0 + 0.5 * u(rng)) * b.normalized() +
                                   Eigen::Vector3d(1e-4 * g(rng), 1e-4 * g(rng), 1e-4 * g(rng)));
          bed.ci.push_back(i);
          bed.cj.push_back(j);
        }
      }
  return bed;
}

/// Minimal .npy (version 1.0, little-endian float64, C order) writer.
void write_npy(const std::filesystem::path& path,
               const std::vector<double>& data,
               std::size_t rows,
               std::size_t cols) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw fingering::InputError(path.string() + ": cannot write");
  std::fwrite("\x93NUMPY\x01\x00", 1, 8, f);
  const auto len = static_cast<std::uint16_t>(header.size());
  const unsigned char lenb[2] = {static_cast<unsigned char>(len & 0xff),
                                 static_cast<unsigned char>(len >> 8)};
  std::fwrite(lenb, 1, 2, f);
  std::fwrite(header.data(), 1, header.size(), f);
  std::fwrite(data.data(), sizeof(double), data.size(), f);
  std::fclose(f);
}

/// Grid coordinates and the fields the NumPy script reproduces, one row per grid point:
/// x, z, density, solid_fraction, momentum_z, kinetic_zz, contact_zz, contact_xz, pressure.
std::vector<double> table(const Fields& f) {
  std::vector<double> out;
  for (int iz = 0; iz < f.grid.n[2]; ++iz)
    for (int ix = 0; ix < f.grid.n[0]; ++ix) {
      const auto i = static_cast<Eigen::Index>(f.grid.index(ix, 0, iz));
      const double x = f.grid.axes[0] ? f.grid.coordinate_m[0][ix] : 0.0;
      for (double v : {x,
                       f.grid.coordinate_m[2][iz],
                       f.density_kg_per_m3[i],
                       f.solid_fraction[i],
                       f.momentum_kg_per_m2_s(i, 2),
                       f.kinetic_stress_pa(i, 8),
                       f.contact_stress_pa(i, 8),
                       f.contact_stress_pa(i, 2),
                       f.pressure_pa[i]})
        out.push_back(v);
    }
  return out;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall_s = 0.0;  ///< median wall-clock time
  double cpu_s = 0.0;   ///< CPU time of that run, all threads (wall ~ cpu / threads on idle cores)
};

Timing time_of(const std::function<void()>& fn, int repeat) {
  std::vector<Timing> t;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    fn();
    t.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 cpu_seconds() - c0});
  }
  std::sort(
      t.begin(), t.end(), [](const Timing& a, const Timing& b) { return a.wall_s < b.wall_s; });
  return t[t.size() / 2];  // median by wall time
}

}  // namespace

int main(int argc, char** argv) {
  int n = 200000, threads = 2, repeat = 3;
  double width_mm = 2.0;
  std::string kernel = "heaviside", dump, only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--particles")
      n = std::atoi(next().c_str());
    else if (a == "--threads")
      threads = std::atoi(next().c_str());
    else if (a == "--repeat")
      repeat = std::max(1, std::atoi(next().c_str()));
    else if (a == "--width-mm")
      width_mm = std::atof(next().c_str());
    else if (a == "--kernel")
      kernel = next();
    else if (a == "--dump")
      dump = next();
    else if (a == "--only")
      only = next();
    else {
      std::fprintf(stderr,
                   "usage: %s [--particles N] [--threads T] [--kernel heaviside|gaussian|lucy] "
                   "[--width-mm W] [--repeat R] [--only 1d|2d] [--dump DIR]\n",
                   argv[0]);
      return 2;
    }
  }
  try {
    const Bed bed = make_bed(n);
    Options o;
    o.kernel = fingering::coarsegrain::parse_kernel(kernel, "--kernel");
    o.width_m = width_mm * 1e-3;
    o.threads = threads;
    std::printf("bed: %zu particles, %zu contacts; kernel %s, w = %.2f mm, %d thread(s)\n",
                bed.snap.size(),
                bed.contacts.size(),
                kernel.c_str(),
                width_mm,
                threads);

    Fields profile, map;
    Options o1 = o;
    o1.grid.axes = {false, false, true};
    o1.grid.spacing_m = {0.0, 0.0, 1e-3};
    Timing t1, t2;
    if (only != "2d")
      t1 = time_of(
          [&] { profile = fingering::coarsegrain::coarse_grain(bed.snap, &bed.contacts, o1); },
          repeat);
    Options o2 = o;
    o2.grid.axes = {true, false, true};
    o2.grid.spacing_m = {1e-3, 0.0, 1e-3};
    if (only != "1d")
      t2 = time_of([&] { map = fingering::coarsegrain::coarse_grain(bed.snap, &bed.contacts, o2); },
                   repeat);
    std::printf("1D profile z (%d points):      wall %.3f s, cpu %.3f s\n",
                profile.grid.n[2],
                t1.wall_s,
                t1.cpu_s);
    std::printf("2D map x-z (%d x %d points): wall %.3f s, cpu %.3f s\n",
                map.grid.n[0],
                map.grid.n[2],
                t2.wall_s,
                t2.cpu_s);
    std::printf(
        "(median of %d runs; every field: density, solid fractions, momentum, velocity, "
        "kinetic and contact stress, pressure)\n",
        repeat);

    if (!dump.empty()) {
      std::filesystem::create_directories(dump);
      std::vector<double> p;
      for (std::size_t i = 0; i < bed.snap.size(); ++i) {
        const auto& r = bed.snap.position_m[i];
        const auto& v = bed.snap.velocity_m_per_s[i];
        for (double x : {r[0],
                         r[1],
                         r[2],
                         v[0],
                         v[1],
                         v[2],
                         bed.snap.radius_m[i],
                         bed.snap.mass_kg[i],
                         static_cast<double>(bed.snap.type[i])})
          p.push_back(x);
      }
      write_npy(std::filesystem::path(dump) / "particles.npy", p, bed.snap.size(), 9);
      std::vector<double> c;
      for (std::size_t k = 0; k < bed.contacts.size(); ++k) {
        const auto& f = bed.contacts.force_on_i_n[k];
        for (double x :
             {static_cast<double>(bed.ci[k]), static_cast<double>(bed.cj[k]), f[0], f[1], f[2]})
          c.push_back(x);
      }
      write_npy(std::filesystem::path(dump) / "contacts.npy", c, bed.contacts.size(), 5);
      const std::vector<double> t1v = table(profile), t2v = table(map);
      write_npy(std::filesystem::path(dump) / "profile_z.npy", t1v, t1v.size() / 9, 9);
      write_npy(std::filesystem::path(dump) / "map_xz.npy", t2v, t2v.size() / 9, 9);
      std::printf("wrote %s/{particles,contacts,profile_z,map_xz}.npy (w = %.2f mm, kernel %s)\n",
                  dump.c_str(),
                  width_mm,
                  kernel.c_str());
    }
  } catch (const fingering::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
