#include "fingering/particles/checks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fingering/core/error.hpp"
#include "fingering/particles/id_index.hpp"

namespace fingering::particles {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : " ") + n;
  return out.empty() ? "no columns" : out;
}

bool present(const Snapshot& s, std::string_view name) {
  if (name == "id") return !s.id.empty();
  if (name == "x" || name == "y" || name == "z")
    return s.position_m.size() == s.id.size() && !s.id.empty();
  if (name == "type") return s.has_type();
  if (name == "vx" || name == "vy" || name == "vz") return s.has_velocity();
  if (name == "fx" || name == "fy" || name == "fz") return s.has_force();
  if (name == "omegax" || name == "omegay" || name == "omegaz") return s.has_omega();
  if (name == "radius" || name == "diameter") return s.has_radius();
  if (name == "mass") return s.has_mass();
  if (name == "density") return s.has_density() || (s.has_mass() && s.has_radius());
  if (name == "time") return s.time_known;
  return std::find(s.columns.begin(), s.columns.end(), name) != s.columns.end();
}

template <class Names>
void require(const Snapshot& s, const Names& names, std::string_view analysis) {
  for (const auto& n : names) {
    const std::string_view name(n);
    if (present(s, name)) continue;
    std::string what = name == "time"
                           ? "has no time (no ITEM: TIME, no time column, and no time step given)"
                           : "column '" + std::string(name) + "' is missing";
    throw InputError((s.source.empty() ? std::string("snapshot") : s.source) + ": " + what +
                     ", needed for " + std::string(analysis) +
                     " (the snapshot has: " + joined(s.columns) + ")");
  }
}

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw InputError((where.empty() ? std::string("snapshot") : where) + ": " + what);
}

template <class V>
void sized(const std::string& where, const V& v, std::size_t n, const char* name, bool optional) {
  if (v.size() == n || (optional && v.empty())) return;
  bad(where,
      std::string(name) + " has " + std::to_string(v.size()) + " entries, expected " +
          std::to_string(n) + (optional ? " (or none)" : ""));
}

void finite3(const std::string& where, const std::vector<Eigen::Vector3d>& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].allFinite())
      bad(where, std::string(name) + " of entry " + std::to_string(i) + " is NaN or inf");
  }
}

void positive(const std::string& where, const std::vector<double>& v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || !(v[i] > 0.0)) {
      bad(where,
          std::string(name) + " of entry " + std::to_string(i) + " must be finite and > 0, got " +
              std::to_string(v[i]));
    }
  }
}

std::string row_place(const Contacts& c, std::size_t row) {
  if (c.first_row_line > 0 && !c.path.empty()) {
    return c.path + ":" + std::to_string(c.first_row_line + static_cast<std::int64_t>(row));
  }
  return (c.source.empty() ? std::string("contacts") : c.source) + " row " + std::to_string(row);
}

}  // namespace

void require_columns(const Snapshot& snapshot,
                     std::initializer_list<std::string_view> names,
                     std::string_view analysis) {
  require(snapshot, names, analysis);
}

void require_columns(const Snapshot& snapshot,
                     const std::vector<std::string>& names,
                     std::string_view analysis) {
  require(snapshot, names, analysis);
}

void validate_snapshot(const Snapshot& s) {
  const std::string& w = s.source;
  const std::size_t n = s.id.size();
  sized(w, s.position_m, n, "position", false);
  sized(w, s.type, n, "type", true);
  sized(w, s.velocity_m_per_s, n, "velocity", true);
  sized(w, s.radius_m, n, "radius", true);
  sized(w, s.mass_kg, n, "mass", true);
  sized(w, s.density_kg_per_m3, n, "density", true);
  sized(w, s.force_n, n, "force", true);
  sized(w, s.omega_rad_per_s, n, "omega", true);
  finite3(w, s.position_m, "position");
  finite3(w, s.velocity_m_per_s, "velocity");
  finite3(w, s.force_n, "force");
  finite3(w, s.omega_rad_per_s, "omega");
  positive(w, s.radius_m, "radius");
  positive(w, s.mass_kg, "mass");
  positive(w, s.density_kg_per_m3, "density");
  if (!std::isfinite(s.time_s)) bad(w, "time is NaN or inf");
  if (!s.box.lo.allFinite() || !s.box.hi.allFinite() ||
      (s.box.hi.array() < s.box.lo.array()).any()) {
    bad(w, "box must be finite with lo <= hi");
  }
  IdIndex index;
  if (const auto dup = index.build(s.id)) {
    bad(w,
        "id " + std::to_string(s.id[dup->second]) + " appears twice (entries " +
            std::to_string(dup->first) + " and " + std::to_string(dup->second) + ")");
  }
}

void validate_contacts(const Contacts& c) {
  const std::string& w = c.source;
  const std::size_t n = c.id_i.size();
  sized(w, c.id_j, n, "id_j", false);
  sized(w, c.force_on_i_n, n, "force", false);
  sized(w, c.contact_point_m, n, "contact_point", true);
  sized(w, c.position_i_m, n, "position_i", true);
  sized(w, c.position_j_m, n, "position_j", true);
  sized(w, c.periodic, n, "periodic", true);
  sized(w, c.wall_mesh_id, n, "wall_mesh_id", true);
  finite3(w, c.force_on_i_n, "force");
  finite3(w, c.contact_point_m, "contact_point");
  finite3(w, c.position_i_m, "position_i");
  finite3(w, c.position_j_m, "position_j");
  for (std::size_t r = 0; r < n; ++r) {
    if (c.id_i[r] < 0 || (c.id_j[r] < 0 && c.id_j[r] != Contacts::kWallId)) {
      bad(w, "row " + std::to_string(r) + " has a negative particle id");
    }
  }
}

ContactMatch match_contacts(const Contacts& c, const Snapshot& s, bool require_same_step) {
  if (require_same_step && c.step != s.step) {
    throw InputError((c.source.empty() ? std::string("contacts") : c.source) +
                     ": contacts of step " + std::to_string(c.step) +
                     " do not belong to the snapshot of step " + std::to_string(s.step) + " (" +
                     s.source + ")");
  }
  IdIndex index;
  if (const auto dup = index.build(s.id)) {
    bad(s.source, "id " + std::to_string(s.id[dup->second]) + " appears twice");
  }
  ContactMatch m;
  m.i.resize(c.size());
  m.j.resize(c.size());
  std::size_t unknown = 0;
  std::size_t first_row = 0;
  std::int64_t first_id = 0;
  for (std::size_t r = 0; r < c.size(); ++r) {
    const std::int64_t a = index.find(c.id_i[r]);
    const std::int64_t b = c.id_j[r] == Contacts::kWallId ? -1 : index.find(c.id_j[r]);
    const bool bad_j = c.id_j[r] != Contacts::kWallId && b < 0;
    if (a < 0 || bad_j) {
      if (unknown++ == 0) {
        first_row = r;
        first_id = a < 0 ? c.id_i[r] : c.id_j[r];
      }
      continue;
    }
    m.i[r] = static_cast<std::size_t>(a);
    m.j[r] = b;
  }
  if (unknown > 0) {
    throw InputError(
        row_place(c, first_row) + ": contact names particle id " + std::to_string(first_id) +
        ", which is not in the snapshot " + s.source +
        (unknown > 1 ? " (" + std::to_string(unknown - 1) + " more rows like it)" : ""));
  }
  return m;
}

void check_contacts(const Contacts& contacts, const Snapshot& snapshot, bool require_same_step) {
  (void)match_contacts(contacts, snapshot, require_same_step);
}

void normalize_contacts(Contacts& c) {
  const std::size_t n = c.size();
  for (std::size_t r = 0; r < n; ++r) {
    if (c.id_j[r] == Contacts::kWallId || c.id_i[r] <= c.id_j[r]) continue;
    std::swap(c.id_i[r], c.id_j[r]);
    c.force_on_i_n[r] = -c.force_on_i_n[r];
    if (c.position_i_m.size() == n && c.position_j_m.size() == n) {
      std::swap(c.position_i_m[r], c.position_j_m[r]);
    }
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (c.id_i[a] != c.id_i[b]) return c.id_i[a] < c.id_i[b];
    return c.id_j[a] < c.id_j[b];
  });
  auto permute = [&](auto& v) {
    if (v.size() != n) return;
    auto copy = v;
    for (std::size_t k = 0; k < n; ++k) v[k] = copy[order[k]];
  };
  permute(c.id_i);
  permute(c.id_j);
  permute(c.force_on_i_n);
  permute(c.contact_point_m);
  permute(c.position_i_m);
  permute(c.position_j_m);
  permute(c.periodic);
  permute(c.wall_mesh_id);
  // Rows no longer follow the file's lines.
  c.first_row_line = 0;
}

}  // namespace fingering::particles
