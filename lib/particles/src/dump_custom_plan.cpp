#include "dump_custom_plan.hpp"

#include <string_view>

namespace fingering::particles::detail {
namespace {

int axis_of(char c) { return c - 'x'; }

}  // namespace

Plan make_plan(const std::vector<std::string>& names,
               const UnitScale& u,
               const LineReader& in,
               std::int64_t header_line) {
  Plan plan;
  plan.names = names;
  plan.columns.resize(names.size());
  auto fail = [&](const std::string& what) { in.fail_at(header_line, what); };

  // Index of every name, rejecting duplicates.
  auto find = [&](std::string_view name) -> int {
    int found = -1;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (names[c] == name) {
        if (found >= 0) fail("column '" + std::string(name) + "' appears twice in ITEM: ATOMS");
        found = static_cast<int>(c);
      }
    }
    return found;
  };
  const double L = u.length_m, M = u.mass_kg, T = u.time_s;
  auto set = [&](int c, Field f, int axis, double scale) {
    if (c >= 0) plan.columns[static_cast<std::size_t>(c)] = Column{f, axis, scale};
  };

  const int id = find("id");
  if (id < 0) fail("ITEM: ATOMS has no 'id' column (needed to match particles and contacts)");
  set(id, Field::kId, 0, 1.0);
  const int type = find("type");
  set(type, Field::kType, 0, 1.0);
  plan.type = type >= 0;

  for (const char a : {'x', 'y', 'z'}) {
    const std::string s(1, a);
    const int ax = axis_of(a);
    // Preference: wrapped, unwrapped, scaled, scaled unwrapped.
    const int plain = find(s), unwrapped = find(s + "u"), scaled = find(s + "s"),
              scaled_u = find(s + "su");
    if (plain >= 0) {
      set(plain, Field::kPos, ax, L);
      plan.position_kind[static_cast<std::size_t>(ax)] = Field::kPos;
    } else if (unwrapped >= 0) {
      set(unwrapped, Field::kPos, ax, L);
      plan.position_kind[static_cast<std::size_t>(ax)] = Field::kPos;
    } else if (scaled >= 0) {
      set(scaled, Field::kScaledPos, ax, 1.0);
      plan.position_kind[static_cast<std::size_t>(ax)] = Field::kScaledPos;
    } else if (scaled_u >= 0) {
      set(scaled_u, Field::kScaledPos, ax, 1.0);
      plan.position_kind[static_cast<std::size_t>(ax)] = Field::kScaledPos;
    } else {
      fail("ITEM: ATOMS has no position column for " + s + " (expected " + s + ", " + s + "u, " +
           s + "s or " + s + "su)");
    }
  }

  // A vector quantity is used only whole.
  auto vector_group = [&](const std::string& prefix, Field f, double scale, const char* what) {
    std::array<int, 3> c{};
    std::string have, lack;
    for (int ax = 0; ax < 3; ++ax) {
      const std::string name = prefix + "xyz"[ax];
      c[static_cast<std::size_t>(ax)] = find(name);
      (c[static_cast<std::size_t>(ax)] >= 0 ? have : lack) += " " + name;
    }
    if (!have.empty() && !lack.empty()) {
      fail(std::string("ITEM: ATOMS has ") + what + " column(s)" + have + " but not" + lack +
           " (a vector needs all three)");
    }
    for (int ax = 0; ax < 3; ++ax) set(c[static_cast<std::size_t>(ax)], f, ax, scale);
    return lack.empty();
  };
  plan.velocity = vector_group("v", Field::kVel, L / T, "velocity");
  plan.force = vector_group("f", Field::kForce, M * L / (T * T), "force");
  plan.omega = vector_group("omega", Field::kOmega, 1.0 / T, "angular velocity");

  const int radius = find("radius"), diameter = find("diameter");
  if (radius >= 0) {
    set(radius, Field::kRadius, 0, L);
  } else if (diameter >= 0) {
    set(diameter, Field::kDiameter, 0, 0.5 * L);
  }
  plan.radius = radius >= 0 || diameter >= 0;
  const int mass = find("mass"), density = find("density");
  set(mass, Field::kMass, 0, M);
  set(density, Field::kDensity, 0, M / (L * L * L));
  plan.mass = mass >= 0 || (density >= 0 && plan.radius);
  plan.density = density >= 0;
  const int time = find("time");
  set(time, Field::kTime, 0, T);
  plan.time = time >= 0;
  return plan;
}

}  // namespace fingering::particles::detail
