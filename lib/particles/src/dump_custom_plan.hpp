#pragma once
// Private: the column plan of a `dump custom` snapshot — what each name of ITEM: ATOMS means
// (field, axis, unit scale to SI) and which optional quantities the snapshot will carry. Built
// once per distinct ITEM: ATOMS line (dump_custom.cpp reads the rows through it).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fingering/particles/dump_custom.hpp"
#include "line_reader.hpp"

namespace fingering::particles::detail {

enum class Field : std::uint8_t {
  kSkip,
  kId,
  kType,
  kPos,        // x y z or xu yu zu
  kScaledPos,  // xs ys zs or xsu ysu zsu: fractions of the box
  kVel,
  kForce,
  kOmega,
  kRadius,
  kDiameter,
  kMass,
  kDensity,
  kTime,
};

struct Column {
  Field field = Field::kSkip;
  int axis = 0;
  double scale = 1.0;  // dump unit -> SI
};

struct Plan {
  std::vector<std::string> names;
  std::vector<Column> columns;
  std::array<Field, 3> position_kind{};  // pos or scaled_pos per axis
  bool velocity = false, force = false, omega = false, type = false;
  bool radius = false, mass = false, density = false, time = false;
};

/// Maps the ITEM: ATOMS names to fields; throws InputError at `header_line` of `in` for what
/// cannot make a snapshot (no id, no position for an axis, a partial vector, a repeated name).
Plan make_plan(const std::vector<std::string>& names,
               const UnitScale& u,
               const LineReader& in,
               std::int64_t header_line);

}  // namespace fingering::particles::detail
