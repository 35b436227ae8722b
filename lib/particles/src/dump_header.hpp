#pragma once
// Private: the header shared by `dump custom` and `dump local` snapshots (ITEM: TIMESTEP,
// ITEM: NUMBER OF ATOMS|ENTRIES, ITEM: BOX BOUNDS, ITEM: ATOMS|ENTRIES <names>, and the optional
// ITEM: UNITS / ITEM: TIME that LAMMPS writes first).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/snapshot.hpp"
#include "line_reader.hpp"

namespace fingering::particles::detail {

enum class DumpKind { kCustom, kLocal };

struct DumpHeader {
  std::int64_t step = 0;
  std::optional<double> time_s;  // from ITEM: TIME
  std::int64_t count = 0;        // atoms or entries
  Box box;
  bool has_box = false;
  std::vector<std::string> columns;
  std::int64_t first_line = 0;  // line of the first ITEM of this snapshot
  std::int64_t data_line = 0;   // line of ITEM: ATOMS / ITEM: ENTRIES
};

/// Reads up to and including the ITEM: ATOMS (custom) or ITEM: ENTRIES (local) line. Returns
/// false at a clean end of file (only blank lines left); throws InputError with file:line for
/// anything else that is not a complete header.
bool read_dump_header(LineReader& in,
                      DumpKind kind,
                      const UnitScale& units,
                      std::uintmax_t file_bytes,
                      DumpHeader& out);

/// After the `count` data lines of a snapshot: the next line must be the end of the file, blank
/// lines, or the next ITEM (left unread); anything else means the count was too small.
void expect_end_of_block(LineReader& in, DumpKind kind, std::int64_t count);

/// InputError if `units` has a non-positive or non-finite entry (`what` names the caller).
void validate_units(const UnitScale& units, const std::string& what);

}  // namespace fingering::particles::detail
