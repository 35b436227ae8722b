#include "fingering/simulate/config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::simulate {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DemConfig, RequiredKeysExist) {
  const auto keys = known_keys();
  for (const char* k : {"duration_s",
                        "dt_s",
                        "snapshot_interval_s",
                        "checkpoint_interval_s",
                        "seed",
                        "threads",
                        "gravity_m_per_s2",
                        "container.width_m",
                        "container.depth_m",
                        "container.height_m",
                        "vibration.amplitude_m",
                        "vibration.frequency_hz",
                        "contact.youngs_modulus_pa",
                        "contact.poisson_ratio",
                        "contact.restitution",
                        "contact.friction",
                        "contact.rolling_friction"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

TEST(DemConfig, UnknownKeyNamesTheClosest) {
  Config c;
  const std::string m =
      message_of([&] { load_toml_text(c, "[contact]\nfricton = 0.2\n", "run.toml"); });
  EXPECT_NE(m.find("run.toml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("contact.fricton"), std::string::npos) << m;
  EXPECT_NE(m.find("contact.friction"), std::string::npos) << m;
  const std::string s = message_of([&] { apply_set(c, "vibration.amplitud_m=0.001"); });
  EXPECT_NE(s.find("vibration.amplitude_m"), std::string::npos) << s;
}

TEST(DemConfig, MessagesNameSettingsAsTheCallerDoes) {
  Config c;
  EXPECT_INPUT_ERROR(apply_set(c, "x"), "set x: expected key=value (e.g. contact.friction=0.1)");
  EXPECT_INPUT_ERROR(apply_set(c, "x", "--set"),
                     "--set x: expected key=value (e.g. contact.friction=0.1)");
  EXPECT_INPUT_ERROR(preset_config("huge", "--preset"),
                     "--preset: unknown preset 'huge' (expected small or paper)");
}

TEST(DemConfig, TypesAndRangesAreChecked) {
  Config c;
  EXPECT_NE(message_of([&] { load_toml_text(c, "seed = \"x\"\n", "a.toml"); }).find("seed"),
            std::string::npos);
  EXPECT_NE(message_of([&] { apply_set(c, "container.width_m=-0.1"); }).find("container.width_m"),
            std::string::npos);
  EXPECT_NE(message_of([&] { apply_set(c, "contact.restitution=1.5"); }).find("outside"),
            std::string::npos);
  apply_set(c, "contact.friction=0.1");
  EXPECT_EQ(c.contact.friction, 0.1);
  load_toml_text(c, "duration_s = 2\n[vibration]\nfrequency_hz = 25.0\n", "b.toml");
  EXPECT_EQ(c.run.duration_s, 2.0);
  EXPECT_EQ(c.container.frequency, 25.0);
}

// Found by tests/fuzz/fuzz_dem_config (tests/fuzz/regressions/dem_config/): TOML's inf and nan
// passed the range check, whose upper bound is often +inf, and reached the engine.
TEST(DemConfig, InfAndNanAreRefused) {
  for (const char* text : {"duration_s = inf\n",
                           "duration_s = +inf\n",
                           "[container]\nx0_m = -inf\n",
                           "gravity_m_per_s2 = nan\n",
                           "[contact]\nfriction = -nan\n"}) {
    Config c;
    const std::string m = message_of([&] { load_toml_text(c, text, "run.toml"); });
    EXPECT_NE(m.find("run.toml:"), std::string::npos) << text << " -> " << m;
    EXPECT_NE(m.find("is not a finite number"), std::string::npos) << text << " -> " << m;
    EXPECT_EQ(to_toml(c), to_toml(Config{})) << text;  // nothing was set
  }
  Config c;
  EXPECT_NE(message_of([&] { apply_set(c, "duration_s=inf"); }).find("finite"), std::string::npos);
}

TEST(DemConfig, EffectiveTomlRoundTrips) {
  Config a = preset_config("paper");
  apply_set(a, "contact.friction=0.123456789012345");
  Config b = preset_config("small");
  load_toml_text(b, to_toml(a), "config.toml");
  EXPECT_EQ(to_toml(a), to_toml(b));
  EXPECT_EQ(b.container.width, 0.2);
  EXPECT_EQ(b.light.diameter_m, 1.70e-3);
  EXPECT_EQ(b.heavy.density_kg_per_m3, 6000.0);
}

}  // namespace
}  // namespace fingering::simulate
