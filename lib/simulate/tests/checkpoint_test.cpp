// The run's checkpoint file (checkpoint.hpp): the header, the engine (Engine::save) and an extra
// section (the gas coupling's, Restartable) round trip and continue bit for bit; a flipped byte
// is caught by the checksum; an extra section present on one side only is refused.
#include "fingering/simulate/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "fingering/dem/insertion.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::simulate {
namespace {

dem::Engine small_bed(std::int64_t steps) {
  dem::EngineParams p;
  p.container.width = 0.008;
  p.container.depth = 0.006;
  p.container.height = 0.05;
  p.species = {dem::SpeciesInfo{1, 6000.0, dem::Material{5e6, 0.2}}};
  p.wall_material = dem::Material{5e6, 0.2};
  p.dt = 1e-5;
  p.threads = 2;
  p.min_parallel_particles = 0;
  dem::ParticleState s;
  std::mt19937_64 rng(9);
  dem::pour_layer(s, dem::LayerSpec{0, 0.58e-3, 0.1, 6000.0, 0.004, 0.6}, p.container, 0.0, rng);
  dem::Engine e(p, s);
  e.prime();
  for (std::int64_t k = 0; k < steps; ++k) e.step();
  return e;
}

bool same_state(const dem::ParticleState& a, const dem::ParticleState& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z && a.vx == b.vx && a.vy == b.vy && a.vz == b.vz &&
         a.wx == b.wx && a.wy == b.wy && a.wz == b.wz && a.fx == b.fx && a.fz == b.fz;
}

// An extra section: one number.
struct Extra : Restartable {
  double value = 0;
  void save(dem::ByteWriter& w, const dem::Engine&) const override { w.pod(value); }
  void restore(dem::ByteReader& r, dem::Engine&) override { value = r.pod<double>(); }
};

TEST(SimulateCheckpoint, RestoredRunIsBitIdentical) {
  dem::Engine a = small_bed(2000);
  const auto path = std::filesystem::temp_directory_path() / "fingering_simulate_ckpt_test.bin";
  CheckpointInfo info;
  info.dt = 1e-5;
  info.log_rows = "row\n";
  info.phase = RunPhase::kSettlingHeavy;  // a settling checkpoint carries the pour's generator
  info.rng_state = "12 34";
  Extra extra;
  extra.value = 2.5;
  save_checkpoint(path, a, info, &extra);
  std::size_t n = 0;
  EXPECT_EQ(peek_checkpoint(path, &n).rng_state, "12 34");
  EXPECT_EQ(n, a.state().size());
  for (int k = 0; k < 1500; ++k) a.step(k % 100 == 0);
  dem::Engine b(a.params(), dem::ParticleState{});
  Extra back_extra;
  const CheckpointInfo back = load_checkpoint(path, b, &back_extra);
  EXPECT_EQ(back.log_rows, "row\n");
  EXPECT_EQ(back.phase, RunPhase::kSettlingHeavy);
  EXPECT_EQ(back.rng_state, "12 34");
  EXPECT_EQ(back_extra.value, 2.5);
  EXPECT_EQ(b.step_count(), 2000);
  for (int k = 0; k < 1500; ++k) b.step(k % 100 == 0);
  EXPECT_TRUE(same_state(a.state(), b.state()));
  // The extra section on one side only.
  dem::Engine c(a.params(), dem::ParticleState{});
  EXPECT_INPUT_ERROR(load_checkpoint(path, c),
                     path.string() + ": checkpoint holds a gas state, the run has none");
  // A flipped byte is caught by the checksum.
  {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    std::fseek(f, 200, SEEK_SET);
    const int ch = std::fgetc(f);
    std::fseek(f, 200, SEEK_SET);
    std::fputc(ch ^ 0x5a, f);
    std::fclose(f);
  }
  dem::Engine d(a.params(), dem::ParticleState{});
  EXPECT_INPUT_ERROR(load_checkpoint(path, d, &back_extra),
                     path.string() + ": checkpoint is corrupt (checksum mismatch)");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace fingering::simulate
