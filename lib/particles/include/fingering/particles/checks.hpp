#pragma once
// Checks that analyses run on snapshots and contacts before they use them, each failing with an
// InputError that names the file (and line) and what was expected.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/particles/snapshot.hpp"

namespace fingering::particles {

/// Throws InputError "<source>: column 'vx' is missing, needed for <analysis> (the snapshot has:
/// id type x y z radius mass)" for the first requested column the snapshot lacks. Names are dump
/// column names: id type x y z vx vy vz fx fy fz omegax omegay omegaz radius diameter mass
/// density time; any other name must appear in Snapshot::columns.
///
/// **Example**: require_columns(snapshot, {"vx", "vy", "vz", "mass"}, "coarse-grained velocity");
void require_columns(const Snapshot& snapshot,
                     std::initializer_list<std::string_view> names,
                     std::string_view analysis);
void require_columns(const Snapshot& snapshot,
                     const std::vector<std::string>& names,
                     std::string_view analysis);

/// Invariants every reader guarantees and the HDF5 writer demands of a snapshot built in code:
/// arrays of equal length (optional ones empty or full), finite values, radius and mass > 0,
/// density > 0, unique ids, box lo <= hi. Throws InputError naming snapshot.source.
void validate_snapshot(const Snapshot& snapshot);
/// Same for contacts: equal lengths, finite values, ids of pair rows >= 0.
void validate_contacts(const Contacts& contacts);

/// For every contact row: index of particle i in the snapshot, and of j (-1 for wall rows).
struct ContactMatch {
  std::vector<std::size_t> i;
  std::vector<std::int64_t> j;
};

/// Finds both particles of every row by id. Throws InputError for a row naming an id the
/// snapshot does not have ("pair.settled.local:17: contact names particle id 99999, which is not
/// in the snapshot dump.settled.txt:1"), and, when require_same_step, for contacts of another
/// step than the snapshot.
ContactMatch match_contacts(const Contacts& contacts,
                            const Snapshot& snapshot,
                            bool require_same_step = true);

/// match_contacts() for its checks only.
void check_contacts(const Contacts& contacts,
                    const Snapshot& snapshot,
                    bool require_same_step = true);

/// Puts contacts in a canonical order, so that two steps (or two files) can be compared row by
/// row: pair rows get id_i < id_j (force negated, positions swapped), then all rows are sorted
/// by (id_i, id_j), wall rows (id_j = kWallId) before the pairs of the same particle.
void normalize_contacts(Contacts& contacts);

}  // namespace fingering::particles
