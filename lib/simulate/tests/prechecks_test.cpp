// Checks of a run before its folder exists (issue 23 #3, #10, #12): an --initial file with
// overlapping particles, a particle through a wall, a periodic box too narrow for the cell
// list, two particles 10 km apart (std::bad_alloc before), a negative id, a mass or speed of
// 1e300; keys that passed their ranges but blew the run up (gravity 1e10, an amplitude of
// 1e300, a container at x0 = 1e300, densities of 1e300); a run that still blows up names its
// keys; the fluidisation curve's heavy layer and g = 0. Each is InputError, one line, and
// nothing is written under the run folder (or the export's).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/simulate/fluidisation.hpp"
#include "fingering/simulate/liggghts_export.hpp"
#include "fingering/simulate/run.hpp"
#include "tiny_run.hpp"

namespace fingering::simulate {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("fingering_prechecks_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

struct Particle {
  long long id;
  double x, y, z, vx, r, m;
};

constexpr double kMass = 6.4311e-06;  // a 1.7 mm glass bead
constexpr double kR = 0.00085;

/// A dump custom of `parts` in the box [x0, x1] x [y0, y1] x [z0, z1] ("ff pp ff" unless given).
fs::path dump(const std::string& name,
              const std::vector<Particle>& parts,
              std::array<double, 6> box = {-0.001, 0.041, 0, 0.006, -0.001, 0.045},
              const std::string& bounds = "ff pp ff") {
  const fs::path p = scratch(name + "_in").replace_extension(".txt");
  std::ofstream f(p);
  f.precision(17);
  f << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n"
    << parts.size() << "\nITEM: BOX BOUNDS " << bounds << "\n"
    << box[0] << " " << box[1] << "\n"
    << box[2] << " " << box[3] << "\n"
    << box[4] << " " << box[5] << "\nITEM: ATOMS id type x y z vx vy vz radius mass\n";
  for (const Particle& q : parts)
    f << q.id << " 1 " << q.x << " " << q.y << " " << q.z << " " << q.vx << " 0 0 " << q.r << " "
      << q.m << "\n";
  return p;
}

/// A DEM-only config that sets no container key: an --initial file's box is the container.
Config no_gas() {
  Config c;
  c.run.duration_s = 0.001;
  return c;
}

/// The error of a fresh run from `initial` (or poured when empty): its message; the run folder
/// must not exist afterwards.
std::string fresh_run_error(const Config& c, const fs::path& initial, const std::string& name) {
  RunOptions o;
  o.out_dir = scratch(name);
  o.quiet = true;
  if (!initial.empty()) o.initial = initial;
  std::string what;
  try {
    run_fresh(c, o);
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    what = e.what();
  }
  EXPECT_FALSE(fs::exists(o.out_dir)) << name << ": the run folder was made";
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  return what;
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST(Prechecks, OverlappingInitialParticlesAreRefusedBeforeTheFolder) {
  const fs::path in = dump(
      "overlap", {{1, 0.01, 0.003, 0.002, 0, kR, kMass}, {2, 0.011, 0.003, 0.002, 0, kR, kMass}});
  // 2 R - d = 0.7 mm of R = 0.85 mm.
  EXPECT_HAS(fresh_run_error(no_gas(), in, "overlap"),
             "particles 1 and 2 overlap by 0.824 of the smaller radius (more than "
             "insertion.max_overlap_fraction = 0.1)");
}

TEST(Prechecks, AParticleThroughAWallIsRefusedBeforeTheFolder) {
  // Its centre 0.2 mm above the floor at z = -1 mm: 0.65 mm into it.
  const fs::path in = dump(
      "wall", {{1, 0.01, 0.003, -0.0008, 0, kR, kMass}, {2, 0.02, 0.003, 0.002, 0, kR, kMass}});
  EXPECT_HAS(fresh_run_error(no_gas(), in, "wall"), "particle 1 and wall bottom overlap by 0.765");
}

TEST(Prechecks, APeriodicBoxTooNarrowForTheCellListIsRefusedBeforeTheFolder) {
  const fs::path in = dump("narrow",
                           {{1, 0.001, 0.003, 0.002, 0, kR, kMass}},
                           {0, 0.004, 0, 0.006, 0, 0.045},
                           "pp ff ff");
  EXPECT_HAS(fresh_run_error(no_gas(), in, "narrow"),
             "container.width_m = 0.004 m: a periodic container must be at least 3 neighbour "
             "cells wide");
  // A poured run too (the folder was made before the engine refused it).
  const Config poured = testing::tiny_run(
      {"gas.enabled=false", "container.periodic_x=true", "container.width_m=0.005"});
  EXPECT_HAS(fresh_run_error(poured, {}, "narrow_poured"),
             "container.width_m = 0.005 m: a periodic container must be at least 3");
}

TEST(Prechecks, ParticlesFarApartAreRefusedAgainstTheMemoryBudget) {
  // 1 km apart (a box of 10 km is refused by its size first: below).
  const fs::path in =
      dump("far",
           {{1, 0.001, 0.003, 0.002, 0, kR, kMass}, {2, 1e3, 1e3, 1e3, 0, kR, kMass}},
           {0, 1e3 + 0.01, 0, 1e3 + 0.01, 0, 1e3 + 0.01});
  const std::string e = fresh_run_error(no_gas(), in, "far");
  EXPECT_HAS(e, "the neighbour cell list of ");
  EXPECT_HAS(e, "more than the memory limit");
  EXPECT_HAS(e, in.string() + ": ");
  const fs::path wide =
      dump("wide",
           {{1, 0.001, 0.003, 0.002, 0, kR, kMass}, {2, 1e4, 1e4, 1e4, 0, kR, kMass}},
           {0, 1e4 + 0.01, 0, 1e4 + 0.01, 0, 1e4 + 0.01});
  EXPECT_HAS(fresh_run_error(no_gas(), wide, "wide"), "m on a side");
  // A box a light year from the origin passes no range check of the config's keys.
  const fs::path away = dump("away",
                             {{1, 1e16, 0.003, 0.002, 0, kR, kMass}},
                             {1e16 - 0.01, 1e16 + 0.03, 0, 0.006, 0, 0.045});
  EXPECT_HAS(fresh_run_error(no_gas(), away, "away"), "the box's corner");
}

TEST(Prechecks, BadParticlesOfTheFileAreRefusedBeforeTheFolder) {
  const std::vector<std::tuple<std::string, Particle, std::string>> cases = {
      {"negid", {-3, 0.01, 0.003, 0.002, 0, kR, kMass}, "particle -3 has a negative id"},
      {"mass",
       {1, 0.01, 0.003, 0.002, 0, kR, 1e300},
       "particle 1: its mass 1e+300 kg and radius 0.00085 m give a density of"},
      {"speed",
       {1, 0.01, 0.003, 0.002, 1e300, kR, kMass},
       "particle 1: its speed 1e+300 m/s is above 1e+03 m/s"},
      {"huge", {1, 0.01, 0.003, 0.002, 0, 0.1, kMass}, "does not fit the container"}};
  for (const auto& [name, p, message] : cases) {
    const fs::path in = dump(name, {p, {7, 0.03, 0.003, 0.002, 0, kR, kMass}});
    EXPECT_HAS(fresh_run_error(no_gas(), in, name), message);
  }
}

TEST(Prechecks, KeysThatBlewTheRunUpAreBoundedAndNamed) {
  for (const auto& [set, key] : std::vector<std::pair<const char*, const char*>>{
           {"gravity_m_per_s2=1e10", "gravity_m_per_s2 = 1e+10 is outside [0.0, 10000.0]"},
           {"vibration.amplitude_m=1e300", "vibration.amplitude_m = 1e+300 is outside"},
           {"container.x0_m=1e300", "container.x0_m = 1e+300 is outside [-1000.0, 1000.0]"},
           {"heavy.density_kg_per_m3=1e300", "heavy.density_kg_per_m3 = 1e+300 is outside"}}) {
    Config c = no_gas();
    try {
      apply_set(c, set);
      ADD_FAILURE() << set << ": accepted";
    } catch (const InputError& e) {
      EXPECT_HAS(std::string(e.what()), key);
    }
  }
  // The gas's own bounds, checked with the run's.
  EXPECT_HAS(
      fresh_run_error(
          testing::tiny_run({"gas.enabled=true", "gas.density_kg_per_m3=1e300"}), {}, "gasrho"),
      "gas.density_kg_per_m3 = 1e+300: expected at most 10000 kg/m^3");
  EXPECT_HAS(fresh_run_error(
                 testing::tiny_run({"gas.enabled=true", "gas.viscosity_pa_s=1e300"}), {}, "gasmu"),
             "gas.viscosity_pa_s = 1e+300: expected at most 1 Pa s");
}

TEST(Prechecks, ARunThatStillBlowsUpNamesTheLikelyKeys) {
  // 10 times the stability limit, forced: the bed explodes while it settles.
  Config c = testing::tiny_run({"gas.enabled=false",
                                "contact.youngs_modulus_pa=1e9",
                                "dt_s=1e-4",
                                "duration_s=0.01",
                                "insertion.settle_time_s=0.02"});
  RunOptions o;
  o.out_dir = scratch("blowup");
  o.quiet = true;
  o.unstable_dt = true;
  try {
    run_fresh(c, o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_HAS(what, "the run blew up at t = ");
    EXPECT_HAS(what, "position or velocity is NaN or inf; likely keys: dt_s (0.0001 s here)");
    EXPECT_HAS(what, "contact.youngs_modulus_pa = 1e+09");
  }
  fs::remove_all(o.out_dir);
}

TEST(Prechecks, TheExportRefusesOverlappingInitialParticles) {
  const fs::path in = dump(
      "export", {{1, 0.01, 0.003, 0.002, 0, kR, kMass}, {2, 0.011, 0.003, 0.002, 0, kR, kMass}});
  const fs::path deck = scratch("deck");
  const Config c = no_gas();
  try {
    export_liggghts(c, deck, in, false, 0, "export", "force", false, "unstable_dt");
    ADD_FAILURE() << "exported";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "particles 1 and 2 overlap by 0.824");
  }
  EXPECT_FALSE(fs::exists(deck));
}

TEST(Prechecks, PrintConfigChecksAreTheRunsChecks) {
  RunOptions o;
  o.unstable_dt = false;
  o.names.unstable_dt = "--unstable-dt";
  try {
    (void)check_fresh_run(testing::tiny_run({"dt_s=1e-3"}), o);
    ADD_FAILURE() << "dt accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "dt_s = 0.001 s is above the stability limit");
  }
  const CheckedRun ok = check_fresh_run(testing::tiny_run(), o);
  EXPECT_EQ(ok.dt, 1e-5);
  EXPECT_EQ(ok.initial, nullptr);
}

TEST(Prechecks, FluidisationRefusesAHeavyLayerAndNoGravity) {
  Config c = fluidisation_column();
  apply_set(c, "heavy.layer_height_m=0.01");
  try {
    (void)single_species(c, Species::kLight);
    ADD_FAILURE() << "heavy layer dropped without a word";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()),
               "heavy.layer_height_m = 0.01: a fluidisation curve is of one species");
  }
  // The column's own heavy.layer_height_m = 0, or the key unset, passes.
  (void)single_species(fluidisation_column(), Species::kHeavy);
  Config g0 = fluidisation_column();
  apply_set(g0, "gravity_m_per_s2=0");
  try {
    (void)checked_fluidisation_dt(g0, FluidisationOptions{});
    ADD_FAILURE() << "g = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "gravity_m_per_s2 = 0: a fluidisation curve needs gravity");
  }
  Config dense = fluidisation_column();
  apply_set(dense, "gas.density_kg_per_m3=3000");
  try {
    (void)checked_fluidisation_dt(dense, FluidisationOptions{});
    ADD_FAILURE() << "a gas denser than the grains accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "needs grains heavier than the gas");
  }
}

}  // namespace
}  // namespace fingering::simulate
