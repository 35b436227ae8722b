// core/settings.hpp on a settings struct of its own (no module's keys): the table reads TOML and
// assignments into the struct, refuses what its declarations exclude, prints TOML that reads
// back to the same values, and a reader of part of a file passes over the other owners' keys.
#include "fingering/core/settings.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "fingering/testing/input_error.hpp"

namespace fingering::core {

struct Toy {
  double length_m = 1.5;
  std::int64_t count = 3;
  int type = 1;
  bool on = false;
};

template <class F>
void for_each_field(Toy& t, F&& f) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(FieldInfo{"length_m", "m", "a length", 0, inf, true}, FieldRef{&t.length_m});
  f(FieldInfo{"box.count", "1", "how many", 1, 10}, FieldRef{&t.count});
  f(FieldInfo{"box.type", "1", "a type", 1, 255}, FieldRef{&t.type});
  f(FieldInfo{"lamp.on", "bool", "switched on"}, FieldRef{&t.on});
}

namespace {

TEST(Settings, TomlSetsTheDeclaredMembersAndNamesThem) {
  Toy t;
  std::set<std::string> set;
  load_toml_text(field_table(t), "length_m = 2\n[box]\ncount = 7\n[lamp]\non = true\n", "f", set);
  EXPECT_EQ(t.length_m, 2.0);
  EXPECT_EQ(t.count, 7);
  EXPECT_EQ(t.type, 1);
  EXPECT_TRUE(t.on);
  EXPECT_EQ(set, (std::set<std::string>{"length_m", "box.count", "lamp.on"}));
}

TEST(Settings, BadValuesNameTheFileLineAndKey) {
  Toy t;
  std::set<std::string> set;
  const FieldTable table = field_table(t);
  EXPECT_INPUT_ERROR(load_toml_text(table, "[box]\ncont = 2\n", "f.toml", set),
                     "f.toml:2: unknown key 'box.cont' (closest known key: 'box.count')");
  EXPECT_INPUT_ERROR(load_toml_text(table, "\nlength_m = 0\n", "f.toml", set),
                     "f.toml:2: length_m = 0.0 is outside (0.0, inf) (m)");
  EXPECT_INPUT_ERROR(load_toml_text(table, "[box]\ncount = 1.5\n", "f.toml", set),
                     "f.toml:2: box.count must be an integer");
  EXPECT_INPUT_ERROR(load_toml_text(table, "[lamp]\non = 1\n", "f.toml", set),
                     "f.toml:2: lamp.on must be true or false");
  EXPECT_INPUT_ERROR(load_toml_text(table, "length_m = inf\n", "f.toml", set),
                     "f.toml:1: length_m = inf is not a finite number (m)");
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(t.length_m, 1.5);  // nothing set by a refused value
}

TEST(Settings, TopLevelKeysOutsideTheTableGoToTheirOwner) {
  Toy t;
  std::set<std::string> set;
  std::string name;
  const OtherTomlKey other =
      [&](const std::string& key, const std::optional<std::string>& value, const std::string&) {
        if (key != "name" || !value) return false;
        name = *value;
        return true;
      };
  load_toml_text(field_table(t), "name = \"x\"\nlength_m = 3.0\n", "f", set, other);
  EXPECT_EQ(name, "x");
  EXPECT_EQ(t.length_m, 3.0);
  EXPECT_INPUT_ERROR(load_toml_text(field_table(t), "nme = 1\n", "f", set, other),
                     "f:1: unknown key 'nme' (closest known key: 'box.type')");
}

TEST(Settings, AssignmentsParseAndRefuseAsTheFileDoes) {
  Toy t;
  const FieldTable table = field_table(t);
  EXPECT_EQ(apply_assignment(table, " box.type = 9 ", "set"), "box.type");
  EXPECT_EQ(t.type, 9);
  EXPECT_EQ(apply_assignment(table, "lamp.on=true", "set"), "lamp.on");
  EXPECT_TRUE(t.on);
  EXPECT_INPUT_ERROR(apply_assignment(table, "box.type=256", "set"),
                     "set: box.type = 256.0 is outside [1.0, 255.0] (1)");
  EXPECT_INPUT_ERROR(apply_assignment(table, "count=2", "set"),
                     "set: unknown key 'count' (closest known key: 'box.count')");
  EXPECT_INPUT_ERROR(apply_assignment(table, "=2", "--set", "box.count=2"),
                     "--set =2: expected key=value (e.g. box.count=2)");
}

TEST(Settings, PrintedTomlReadsBackToTheSameValues) {
  Toy a;
  a.length_m = 0.1 + 0.2;  // a double that needs all its digits
  a.count = 10;
  a.type = 200;
  a.on = true;
  const std::string flat = flat_toml(field_table(a));
  EXPECT_EQ(flat.substr(0, flat.find('\n')), "length_m = 0.30000000000000004  # [m] a length");
  for (const std::string& text : {flat, sectioned_toml(field_table(a))}) {
    Toy b;
    std::set<std::string> set;
    load_toml_text(field_table(b), text, "printed", set);
    EXPECT_EQ(b.length_m, a.length_m) << text;
    EXPECT_EQ(b.count, a.count);
    EXPECT_EQ(b.type, a.type);
    EXPECT_EQ(b.on, a.on);
    EXPECT_EQ(set.size(), 4u);
  }
  EXPECT_EQ(sectioned_toml(field_table(a)).substr(0, 61),
            "length_m = 0.30000000000000004  # [m] a length\n\n[box]\ncount =");
  EXPECT_EQ(field_keys(field_table(a)),
            (std::vector<std::string>{"length_m", "box.count", "box.type", "lamp.on"}));
}

TEST(Settings, APartialReaderPassesOverOtherOwnersKeys) {
  // A name of this process's own: other checkouts may run the same test at the same time.
  const auto path = std::filesystem::temp_directory_path() /
                    ("fingering_settings_test_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(path);
    out << "length_m = 4.0\nother = 1\n[box]\ncount = 5\n[gas]\nx = 1\n";
  }
  Toy t;
  std::set<std::string> set;
  load_known_toml_keys(field_table(t), path, set);
  EXPECT_EQ(t.length_m, 4.0);
  EXPECT_EQ(t.count, 5);
  EXPECT_EQ(set, (std::set<std::string>{"length_m", "box.count"}));
  EXPECT_INPUT_ERROR(load_toml_file(field_table(t), path, set),
                     path.string() + ":6: unknown key 'gas.x' (closest known key: 'lamp.on')");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace fingering::core
