#include "dump_header.hpp"

#include <cmath>

#include "fingering/core/parse.hpp"

namespace fingering::particles::detail {
namespace {

constexpr std::string_view kItem = "ITEM:";

bool starts_with_item(std::string_view line) { return trim(line).starts_with(kItem); }

std::string_view item_name(std::string_view line) { return trim(trim(line).substr(kItem.size())); }

// The one value line after an item.
std::string_view value_line(LineReader& in, std::string_view item) {
  std::string_view line;
  if (!in.next(line)) {
    in.fail_at(in.line_number() + 1,
               "file ends after 'ITEM: " + std::string(item) + "' (truncated snapshot)");
  }
  return trim(line);
}

std::int64_t integer_after(LineReader& in, std::string_view item) {
  const std::string_view v = value_line(in, item);
  std::int64_t value = 0;
  auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
  if (v.empty() || ec != std::errc() || ptr != v.data() + v.size()) {
    in.fail("expected an integer after 'ITEM: " + std::string(item) + "', got " + quote(v));
  }
  return value;
}

}  // namespace

}  // namespace fingering::particles::detail

namespace fingering::particles {

const std::vector<std::string>& unit_styles() {
  static const std::vector<std::string> kStyles = {
      "si", "cgs", "real", "metal", "electron", "micro", "nano"};
  return kStyles;
}

UnitScale unit_style(std::string_view name, std::string_view what) {
  // CODATA 2018 / SI 2019 values (exact N_A); LAMMPS' own constants differ in the last digits.
  constexpr double kGramPerMole = 1e-3 / 6.02214076e23;  // kg, one particle of 1 g/mol
  constexpr double kBohr = 5.29177210903e-11;            // m
  const auto scale = [&](double l, double m, double t) {
    return UnitScale{.length_m = l, .mass_kg = m, .time_s = t, .style = std::string(name)};
  };
  if (name == "si") return scale(1.0, 1.0, 1.0);
  if (name == "cgs") return scale(1e-2, 1e-3, 1.0);
  if (name == "real") return scale(1e-10, kGramPerMole, 1e-15);
  if (name == "metal") return scale(1e-10, kGramPerMole, 1e-12);
  if (name == "electron") return scale(kBohr, kGramPerMole, 1e-15);
  if (name == "micro") return scale(1e-6, 1e-15, 1e-6);
  if (name == "nano") return scale(1e-9, 1e-21, 1e-9);
  if (name == "lj") {
    throw InputError(std::string(what) +
                     ": 'lj' units are reduced (multiples of the run's own sigma, mass and "
                     "epsilon) and have no fixed size in SI; rerun with a physical unit style "
                     "or convert the dump to SI");
  }
  std::string list;
  for (const auto& s : unit_styles()) list += (list.empty() ? "" : ", ") + s;
  throw InputError(std::string(what) + ": unknown LAMMPS unit style '" + std::string(name) +
                   "' (expected " + list + "; lj has no SI size)");
}

}  // namespace fingering::particles

namespace fingering::particles::detail {

void validate_units(const UnitScale& units, const std::string& what) {
  for (double v : {units.length_m, units.mass_kg, units.time_s}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw InputError(what + ": unit scale must be finite and > 0 (length " +
                       number_text(units.length_m) + " m, mass " + number_text(units.mass_kg) +
                       " kg, time " + number_text(units.time_s) + " s)");
    }
  }
}

bool read_dump_header(LineReader& in,
                      DumpKind kind,
                      const UnitScale& units,
                      std::uintmax_t file_bytes,
                      DumpHeader& out) {
  const bool custom = kind == DumpKind::kCustom;
  const std::string count_item = custom ? "NUMBER OF ATOMS" : "NUMBER OF ENTRIES";
  const std::string data_item = custom ? "ATOMS" : "ENTRIES";
  const std::string other_count = custom ? "NUMBER OF ENTRIES" : "NUMBER OF ATOMS";

  out = DumpHeader{};
  bool have_step = false;
  bool have_count = false;
  std::string_view line;
  // Skip blank lines between snapshots and at the end.
  for (;;) {
    if (!in.next(line)) return false;
    if (!trim(line).empty()) break;
  }
  out.first_line = in.line_number();
  for (;;) {
    if (!starts_with_item(line)) {
      in.fail("expected an 'ITEM:' line of a dump " + std::string(custom ? "custom" : "local") +
              " header, got " + quote(trim(line)));
    }
    // A copy: reading an item's value lines refills the reader's buffer, which `line` points
    // into, and the messages after that name the item.
    const std::string name_text(item_name(line));
    const std::string_view name = name_text;
    if (name == "TIMESTEP") {
      out.step = integer_after(in, name);
      have_step = true;
    } else if (name == "TIME") {
      const std::string_view v = value_line(in, name);
      double t = 0.0;
      if (!scan_double(v.data(), v.data() + v.size(), t) || !std::isfinite(t)) {
        in.fail("expected a finite time after 'ITEM: TIME', got " + quote(v));
      }
      out.time_s = t * units.time_s;
    } else if (name == "UNITS") {
      const std::string_view v = value_line(in, name);
      if (!units.style.empty() && v != units.style) {
        in.fail("dump written with 'units " + std::string(v) + "' but read as 'units " +
                units.style + "'");
      }
      if (units.style.empty() && v != "si" && units.is_identity()) {
        in.fail("dump written with 'units " + std::string(v) +
                "'; values are read as SI (LIGGGHTS 'units si') unless a unit scale is given");
      }
    } else if (name == count_item) {
      out.count = integer_after(in, name);
      if (out.count < 0) in.fail("negative " + count_item + " " + std::to_string(out.count));
      // Each data line holds at least one character and a newline; a larger count is garbage
      // (and would make us allocate it).
      if (static_cast<std::uintmax_t>(out.count) > file_bytes / 2) {
        in.fail(count_item + " " + std::to_string(out.count) + " cannot fit in a file of " +
                std::to_string(file_bytes) + " bytes");
      }
      have_count = true;
    } else if (name == other_count) {
      in.fail(std::string("'ITEM: ") + other_count + "': this is a dump " +
              (custom ? "local (contacts)" : "custom (particles)") + " file, not a dump " +
              (custom ? "custom" : "local") + " file");
    } else if (name.starts_with("BOX BOUNDS")) {
      const auto flags = split(name.substr(std::string_view("BOX BOUNDS").size()));
      for (std::string_view f : flags) {
        if (f == "xy" || f == "xz" || f == "yz") {
          in.fail("triclinic box ('ITEM: " + std::string(name) +
                  "') is not supported; dump an orthogonal box");
        }
      }
      if (!flags.empty() && flags.size() != 3) {
        in.fail("expected three boundary flags after 'ITEM: BOX BOUNDS' (e.g. 'pp pp ff'), got " +
                quote(name));
      }
      // LAMMPS writes "pp" (periodic) or two of f, s, m (each side fixed, shrink-wrapped or
      // shrink-wrapped with a minimum): anything else ("xx") was read as not periodic.
      for (std::string_view f : flags) {
        const auto side = [](char c) { return c == 'f' || c == 's' || c == 'm'; };
        if (!(f == "pp" || (f.size() == 2 && side(f[0]) && side(f[1])))) {
          in.fail("boundary flag " + quote(f) + " after 'ITEM: BOX BOUNDS' is not pp or two of " +
                  "f, s, m (e.g. 'pp pp ff')");
        }
      }
      for (int axis = 0; axis < 3; ++axis) {
        const std::string_view v = value_line(in, name);
        const auto tokens = split(v);
        if (tokens.size() != 2) {
          in.fail("expected 'lo hi' of box axis " + std::string(1, "xyz"[axis]) + ", got " +
                  quote(v) + (tokens.size() == 3 ? " (triclinic boxes are not supported)" : ""));
        }
        double lo = 0.0;
        double hi = 0.0;
        if (!scan_double(tokens[0].data(), tokens[0].data() + tokens[0].size(), lo) ||
            !scan_double(tokens[1].data(), tokens[1].data() + tokens[1].size(), hi) ||
            !std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
          in.fail("expected finite box bounds 'lo hi' with lo <= hi for axis " +
                  std::string(1, "xyz"[axis]) + ", got " + quote(v));
        }
        out.box.lo[axis] = lo * units.length_m;
        out.box.hi[axis] = hi * units.length_m;
        if (!flags.empty()) out.box.periodic[static_cast<std::size_t>(axis)] = flags[axis] == "pp";
      }
      out.has_box = true;
    } else if (name == data_item || name.starts_with(data_item + " ")) {
      out.data_line = in.line_number();
      for (std::string_view c : split(name.substr(data_item.size()))) out.columns.emplace_back(c);
      if (out.columns.empty()) in.fail("'ITEM: " + data_item + "' names no columns");
      if (!have_step) in.fail("snapshot has no 'ITEM: TIMESTEP' before 'ITEM: " + data_item + "'");
      if (!have_count) {
        in.fail("snapshot has no 'ITEM: " + count_item + "' before 'ITEM: " + data_item + "'");
      }
      if (custom && !out.has_box) {
        in.fail("snapshot has no 'ITEM: BOX BOUNDS' before 'ITEM: ATOMS'");
      }
      return true;
    } else {
      in.fail("unknown header item " + quote(trim(line)) + " (expected TIMESTEP, " + count_item +
              ", BOX BOUNDS or " + data_item + ")");
    }
    if (!in.next(line)) {
      in.fail_at(in.line_number() + 1,
                 "file ends inside a snapshot header (no 'ITEM: " + data_item +
                     "' line; truncated snapshot)");
    }
  }
}

void expect_end_of_block(LineReader& in, DumpKind kind, std::int64_t count) {
  std::string_view line;
  while (in.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    if (t.starts_with(kItem)) {
      in.unread();
      return;
    }
    in.fail(std::string("more ") + (kind == DumpKind::kCustom ? "atom" : "entry") +
            " lines than the header's " +
            (kind == DumpKind::kCustom ? "NUMBER OF ATOMS" : "NUMBER OF ENTRIES") + " (" +
            std::to_string(count) + ")");
  }
}

}  // namespace fingering::particles::detail
