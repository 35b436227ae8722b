// Crafted checkpoints (issue 23 #1): a checkpoint is input, and its checksum proves only that it
// was not damaged - anyone can recompute it. Each test takes a real checkpoint, changes one field
// the way a hostile writer would, recomputes the checksum and checks that loading (or resuming
// from) it is one InputError naming the file, where before it crashed (an offset beyond the
// lists), hung (a decreasing offset), asserted (an empty gas force) or ran a truncated run with
// exit 0 (dt 0, NaN or doubled; a negative part count; a step past the end).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fingering/dem/insertion.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/run.hpp"
#include "fingering/testing/input_error.hpp"
#include "tiny_run.hpp"

namespace fingering::simulate {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_bytes(const fs::path& p, const std::string& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

// A checkpoint split into its fields, in the order of checkpoint.hpp's layout (written out
// independently of the reader): each a POD or a vector (u64 count + elements). Changing a field
// and writing the file back recomputes the checksum.
class Crafted {
 public:
  /// `file`: a checkpoint's bytes.
  explicit Crafted(const std::string& file) {
    body_ = file.substr(0, file.size() - 8);
    add_raw("magic", 8);
    add_pod("version", 4);
    add_pod("config_hash", 8);
    add_pod("part_count", 8);
    add_pod("snapshots_written", 8);
    add_pod("dt", 8);
    add_vec("log_rows", 1);
    add_pod("phase", 1);
    add_vec("rng_state", 1);
    add_pod("n", 8);
    add_pod("step", 8);
    add_vec("id", 8);
    add_vec("species", 1);
    for (const char* a : {"x",
                          "y",
                          "z",
                          "vx",
                          "vy",
                          "vz",
                          "wx",
                          "wy",
                          "wz",
                          "fx",
                          "fy",
                          "fz",
                          "tx",
                          "ty",
                          "tz",
                          "radius",
                          "mass",
                          "inv_mass",
                          "inv_inertia"})
      add_vec(a, 8);
    add_vec("pair_offset", 8);
    add_vec("pair_j", 4);
    add_vec("pair_shear", 8);
    add_vec("wall_offset", 8);
    add_vec("wall_id", 1);
    add_vec("wall_shear", 8);
    add_vec("ref_x", 8);
    add_vec("ref_y", 8);
    add_vec("ref_z", 8);
    add_pod("ref_offset", 8);
    add_pod("builds", 8);
    add_vec("input_index", 4);  // version 4: each index's input place, the next sort's step
    add_pod("next_sort", 8);
    add_pod("has_gas", 1);
    if (get<std::uint8_t>("has_gas") != 0) {
      add_pod("gas.last_step", 8);
      for (const char* a : {"gas.eps",
                            "gas.p",
                            "gas.u0",
                            "gas.u1",
                            "gas.u2",
                            "gas.drag",
                            "gas.explicit_force",
                            "gas.force",
                            "gas.damping"})
        add_vec(a, 8);
    }
    EXPECT_EQ(pos_, body_.size()) << "the test's layout differs from the file's";
  }

  template <class T>
  T get(const std::string& name, std::size_t k = 0) const {
    const Field& f = field(name);
    T v;
    std::memcpy(&v, f.bytes.data() + k * sizeof(T), sizeof(T));
    return v;
  }
  template <class T>
  void set(const std::string& name, T v, std::size_t k = 0) {
    Field& f = field(name);
    std::memcpy(f.bytes.data() + k * sizeof(T), &v, sizeof(T));
  }
  std::size_t count(const std::string& name) const {
    const Field& f = field(name);
    return f.bytes.size() / f.elem;
  }
  /// Replaces a vector field's elements.
  template <class T>
  void set_vec(const std::string& name, const std::vector<T>& v) {
    Field& f = field(name);
    f.bytes.assign(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }

  std::string bytes() const {
    std::string out;
    for (const Field& f : fields_) {
      if (f.vec) {
        const std::uint64_t n = f.bytes.size() / f.elem;
        out.append(reinterpret_cast<const char*>(&n), 8);
      }
      out += f.bytes;
    }
    const std::uint64_t sum = fnv1a64(out.data(), out.size());
    out.append(reinterpret_cast<const char*>(&sum), 8);
    return out;
  }
  void write(const fs::path& p) const { write_bytes(p, bytes()); }

 private:
  struct Field {
    std::string name;
    bool vec;
    std::size_t elem;
    std::string bytes;
  };
  void add_raw(const char* name, std::size_t size) {
    fields_.push_back({name, false, 1, body_.substr(pos_, size)});
    pos_ += size;
  }
  void add_pod(const char* name, std::size_t size) {
    fields_.push_back({name, false, size, body_.substr(pos_, size)});
    pos_ += size;
  }
  void add_vec(const char* name, std::size_t elem) {
    std::uint64_t n = 0;
    std::memcpy(&n, body_.data() + pos_, 8);
    pos_ += 8;
    fields_.push_back({name, true, elem, body_.substr(pos_, n * elem)});
    pos_ += n * elem;
  }
  const Field& field(const std::string& name) const {
    for (const Field& f : fields_)
      if (f.name == name) return f;
    ADD_FAILURE() << "no field " << name;
    return fields_.front();
  }
  Field& field(const std::string& name) {
    return const_cast<Field&>(static_cast<const Crafted&>(*this).field(name));
  }
  std::string body_;
  std::size_t pos_ = 0;
  std::vector<Field> fields_;
};

// ---------------------------------------------------------------- the engine's section

dem::EngineParams bed_params() {
  dem::EngineParams p;
  p.container.width = 0.008;
  p.container.depth = 0.006;
  p.container.height = 0.05;
  p.species = {dem::SpeciesInfo{1, 6000.0, dem::Material{5e6, 0.2}}};
  p.wall_material = dem::Material{5e6, 0.2};
  p.dt = 1e-5;
  p.threads = 1;
  p.skin = 1e-3;  // long lists: many pairs and walls per particle to craft
  return p;
}

// A settled bed's checkpoint (contacts in every list), and a fresh engine to load it into.
class CraftedEngine : public ::testing::Test {
 protected:
  void SetUp() override {
    dem::ParticleState s;
    std::mt19937_64 rng(9);
    dem::pour_layer(
        s, dem::LayerSpec{0, 0.58e-3, 0.1, 6000.0, 0.003, 0.6}, bed_params().container, 0.0, rng);
    dem::Engine e(bed_params(), s);
    e.prime();
    for (int k = 0; k < 50; ++k) e.step();
    CheckpointInfo info;
    info.dt = 1e-5;
    info.part_count = 1;
    info.snapshots_written = 2;
    path_ = fs::temp_directory_path() /
            ("fingering_crafted_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()) + ".bin");
    save_checkpoint(path_, e, info);
    original_ = read_bytes(path_);
  }
  void TearDown() override { fs::remove(path_); }

  /// Loading the crafted file is InputError "<file>: <message>".
  void expect_refused(const Crafted& c, const std::string& message) {
    c.write(path_);
    dem::Engine e(bed_params(), dem::ParticleState{});
    EXPECT_INPUT_ERROR(load_checkpoint(path_, e), path_.string() + ": " + message);
  }
  Crafted crafted() const { return Crafted(original_); }

  fs::path path_;
  std::string original_;
};

TEST_F(CraftedEngine, UnchangedLoads) {
  const Crafted c = crafted();
  EXPECT_EQ(c.bytes(), read_bytes(path_));  // the test's layout is the file's
  ASSERT_GT(c.count("pair_j"), 100u);
  ASSERT_GT(c.count("wall_id"), 10u);
  c.write(path_);
  dem::Engine e(bed_params(), dem::ParticleState{});
  EXPECT_EQ(load_checkpoint(path_, e).part_count, 1);
  EXPECT_EQ(e.step_count(), 50);
}

TEST_F(CraftedEngine, AHugeMiddleOffsetIsRefused) {
  for (const char* list : {"pair_offset", "wall_offset"}) {
    Crafted c = crafted();
    c.set<std::uint64_t>(list, std::uint64_t{1} << 60, c.count(list) / 2);
    expect_refused(c, "checkpoint lists are inconsistent (an offset decreases)");
  }
}

TEST_F(CraftedEngine, ADecreasingOffsetIsRefused) {
  for (const char* list : {"pair_offset", "wall_offset"}) {
    Crafted c = crafted();
    // Find a row with entries and swap its two offsets: the count becomes negative.
    std::size_t i = 1;
    while (c.get<std::uint64_t>(list, i + 1) == c.get<std::uint64_t>(list, i)) ++i;
    const auto a = c.get<std::uint64_t>(list, i), b = c.get<std::uint64_t>(list, i + 1);
    c.set<std::uint64_t>(list, b, i);
    c.set<std::uint64_t>(list, a, i + 1);
    expect_refused(c, "checkpoint lists are inconsistent (an offset decreases)");
  }
}

TEST_F(CraftedEngine, AFirstOffsetOtherThanZeroIsRefused) {
  Crafted c = crafted();
  c.set<std::uint64_t>("pair_offset", 1, 0);
  expect_refused(c, "checkpoint lists are inconsistent");
}

TEST_F(CraftedEngine, PartnersAndWallsOutOfOrderAreRefused) {
  {
    Crafted c = crafted();  // the first partner of a row made the particle itself
    std::size_t i = 0;
    while (c.get<std::uint64_t>("pair_offset", i + 1) == c.get<std::uint64_t>("pair_offset", i))
      ++i;
    c.set<std::uint32_t>(
        "pair_j", static_cast<std::uint32_t>(i), c.get<std::uint64_t>("pair_offset", i));
    expect_refused(c,
                   "checkpoint lists are inconsistent (a contact partner out of order or range)");
  }
  {
    Crafted c = crafted();  // a wall this container does not have (no lid)
    c.set<std::uint8_t>("wall_id", 5, 0);
    expect_refused(
        c, "checkpoint lists are inconsistent (a wall out of order or not of this container)");
  }
}

TEST_F(CraftedEngine, BadParticlesAreRefused) {
  {
    Crafted c = crafted();
    c.set<std::int64_t>("step", -5);
    expect_refused(c, "checkpoint has a negative step count");
  }
  {
    Crafted c = crafted();
    c.set<double>("z", std::numeric_limits<double>::quiet_NaN(), 3);
    expect_refused(c, "checkpoint holds a value that is NaN or inf");
  }
  {
    Crafted c = crafted();
    c.set<double>("mass", 0.0, 2);
    expect_refused(c, "checkpoint holds a particle without a positive radius and mass");
  }
  {
    Crafted c = crafted();
    c.set<std::int64_t>("id", c.get<std::int64_t>("id", 0), 1);
    expect_refused(c, "checkpoint holds a particle id twice");
  }
  {
    Crafted c = crafted();
    c.set<std::int64_t>("id", -1, 0);
    expect_refused(c, "checkpoint holds a negative particle id");
  }
}

TEST_F(CraftedEngine, AnInputOrderThatIsNotAPermutationIsRefused) {
  {
    Crafted c = crafted();  // two particles with one input place
    c.set<std::uint32_t>("input_index", c.get<std::uint32_t>("input_index", 0), 1);
    expect_refused(c, "checkpoint holds an input order that is not a permutation");
  }
  {
    Crafted c = crafted();  // a place beyond the particles
    c.set<std::uint32_t>("input_index", static_cast<std::uint32_t>(c.count("input_index")), 0);
    expect_refused(c, "checkpoint holds an input order that is not a permutation");
  }
  {
    Crafted c = crafted();
    c.set_vec<std::uint32_t>("input_index", {0, 1});
    expect_refused(c, "checkpoint arrays differ in length");
  }
  {
    Crafted c = crafted();
    c.set<std::int64_t>("next_sort", -1);
    expect_refused(c, "checkpoint holds a negative step of the next sort");
  }
}

TEST_F(CraftedEngine, BadHeaderCountsAndTimeStepAreRefused) {
  for (const std::int64_t parts : {std::int64_t{-1}, std::int64_t{3}}) {  // 2 snapshots written
    Crafted c = crafted();
    c.set<std::int64_t>("part_count", parts);
    expect_refused(c, "checkpoint's snapshot counts are inconsistent");
  }
  for (const double dt : {0.0, -1e-5, std::numeric_limits<double>::quiet_NaN()}) {
    Crafted c = crafted();
    c.set<double>("dt", dt);
    expect_refused(c, "checkpoint's time step is not a positive number");
  }
}

// ---------------------------------------------------------------- resuming a run

class CraftedResume : public ::testing::Test {
 protected:
  void start(std::initializer_list<const char*> sets) {
    dir_ = fs::temp_directory_path() /
           ("fingering_crafted_resume_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    RunOptions o;
    o.out_dir = dir_;
    o.quiet = true;
    o.stop_after_steps = 150;
    run_fresh(testing::tiny_run(sets), o);
    ck_ = dir_ / "checkpoint.bin";
    original_ = read_bytes(ck_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void expect_refused(const Crafted& c, const std::string& message) {
    c.write(ck_);
    RunOptions o;
    o.quiet = true;
    EXPECT_INPUT_ERROR(run_resume(dir_, std::nullopt, o), ck_.string() + ": " + message);
  }
  /// The untouched checkpoint still resumes, to the end.
  void expect_original_completes() {
    write_bytes(ck_, original_);
    RunOptions o;
    o.quiet = true;
    const RunSummary s = run_resume(dir_, std::nullopt, o);
    EXPECT_EQ(s.steps, 300);
    EXPECT_TRUE(fs::exists(dir_ / "particles.h5"));
  }
  Crafted crafted() const { return Crafted(original_); }

  fs::path dir_, ck_;
  std::string original_;
};

TEST_F(CraftedResume, ATimeStepOtherThanTheConfigsIsRefused) {
  start({});
  ASSERT_EQ(crafted().get<std::int64_t>("step"), 100);
  const std::string gives = " s is not the one " + (dir_ / "config.toml").string() + " gives";
  for (const auto& [dt, text] : {std::pair<double, const char*>{2e-5, "2e-05"},
                                 {std::nextafter(1e-5, 1.0), "1.0000000000000003e-05"}}) {
    Crafted c = crafted();
    c.set<double>("dt", dt);
    expect_refused(c, std::string("checkpoint's time step ") + text + gives);
  }
  expect_original_completes();
}

TEST_F(CraftedResume, AStepPastTheEndOrCountsOfAnotherRunAreRefused) {
  start({});
  {
    Crafted c = crafted();
    c.set<std::int64_t>("step", 301);
    expect_refused(c, "checkpoint's step 301 lies outside the run (0 to 300)");
  }
  {
    Crafted c = crafted();
    c.set<std::int64_t>("part_count", -1);
    expect_refused(c, "checkpoint's snapshot counts are inconsistent");
  }
  expect_original_completes();
}

TEST_F(CraftedResume, AutomaticTimeStepResumesAndACraftedOneIsRefused) {
  start({"dt_s=0"});
  const double dt = crafted().get<double>("dt");
  ASSERT_GT(dt, 1e-7);
  Crafted c = crafted();
  c.set<double>("dt", 2 * dt);
  c.write(ck_);
  RunOptions o;
  o.quiet = true;
  EXPECT_THROW(run_resume(dir_, std::nullopt, o), InputError);
  write_bytes(ck_, original_);
  const RunSummary s = run_resume(dir_, std::nullopt, o);
  EXPECT_EQ(s.dt, dt);
  EXPECT_TRUE(fs::exists(dir_ / "particles.h5"));
}

// The gas section: a 2 x 1 x 8 grid of 5 mm cells.
TEST_F(CraftedResume, GasSectionsThatDoNotFitAreRefused) {
  start({"gas.enabled=true", "gas.inlet_velocity_m_per_s=1.1"});
  {
    Crafted c = crafted();
    ASSERT_EQ(c.count("gas.eps"), 16u);
    c.set_vec("gas.force", std::vector<double>{});  // was an assertion
    expect_refused(c, "checkpoint gas arrays differ in length");
  }
  {
    Crafted c = crafted();
    c.set_vec("gas.u2", std::vector<double>(3, 0.0));
    expect_refused(c, "the gas state does not match the grid of gas.cell_size_m");
  }
  {
    Crafted c = crafted();
    c.set<double>("gas.eps", 0.0, 3);
    expect_refused(c, "checkpoint holds a gas void fraction outside (0, 1]");
  }
  {
    Crafted c = crafted();
    c.set<double>("gas.p", std::numeric_limits<double>::infinity(), 3);
    expect_refused(c, "checkpoint holds a gas value that is NaN or inf");
  }
  {
    Crafted c = crafted();
    c.set<std::int64_t>("gas.last_step", 1000);
    expect_refused(c, "checkpoint's last gas exchange is not of this run");
  }
  expect_original_completes();
}

}  // namespace
}  // namespace fingering::simulate
