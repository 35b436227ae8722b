#include "fingering/particles/dump_local.hpp"

#include <cmath>
#include <limits>

#include "dump_header.hpp"
#include "line_reader.hpp"

namespace fingering::particles {
namespace {

using detail::LineReader;

struct Group {
  std::string_view keyword;
  int ContactLayout::*offset;
  int width;  // -1: history values
};

// Output order of LIGGGHTS 3.8 compute pair/gran/local (heatFlux is written into the last column).
constexpr Group kGroups[] = {
    {"pos", &ContactLayout::pos, 6},
    {"vel", &ContactLayout::vel, 6},
    {"id", &ContactLayout::id, 3},
    {"force", &ContactLayout::force, 3},
    {"force_normal", &ContactLayout::force_normal, 3},
    {"force_tangential", &ContactLayout::force_tangential, 3},
    {"torque", &ContactLayout::torque, 3},
    {"torque_normal", &ContactLayout::torque_normal, 3},
    {"torque_tangential", &ContactLayout::torque_tangential, 3},
    {"history", &ContactLayout::history, -1},
    {"contactArea", &ContactLayout::contact_area, 1},
    {"delta", &ContactLayout::delta, 1},
    {"contactPoint", &ContactLayout::contact_point, 3},
    {"ms_id", &ContactLayout::ms_id, 2},
    {"heatFlux", &ContactLayout::heat_flux, 1},
};

constexpr std::string_view kDefaults[] = {
    "pos", "vel", "id", "force", "torque", "history", "contactArea"};

enum class Target : std::uint8_t {
  kSkip,
  kIdI,
  kIdJ,
  kPeriodic,
  kMesh,
  kParticle,  // wall rows: the kParticle id
  kForce,
  kPosI,
  kPosJ,
  kContactPoint,
};

struct Slot {
  Target target = Target::kSkip;
  int axis = 0;
};

// "c_name[k]" -> (name, k); false if the column is not of that form.
bool parse_compute_column(std::string_view s, std::string_view& name, int& k) {
  if (!s.starts_with("c_") || !s.ends_with("]")) return false;
  const auto open = s.find('[');
  if (open == std::string_view::npos || open < 3) return false;
  name = s.substr(2, open - 2);
  const std::string_view digits = s.substr(open + 1, s.size() - open - 2);
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
  return ec == std::errc() && ptr == digits.data() + digits.size() && k >= 1;
}

}  // namespace

ContactLayout ContactLayout::from_keywords(std::string_view keywords,
                                           ContactKind kind,
                                           int history_values) {
  if (history_values < 0 || history_values > 64) {
    throw InputError("contact layout: number of history values must be 0..64, got " +
                     std::to_string(history_values));
  }
  ContactLayout layout;
  layout.kind = kind;
  layout.history_values = history_values;
  std::vector<std::string_view> words;
  std::string text(keywords);
  for (char& c : text) {
    if (c == ',') c = ' ';
  }
  for (std::string_view w : detail::split(text)) {
    if (w != "verbose") words.push_back(w);
  }
  if (words.empty()) words.assign(std::begin(kDefaults), std::end(kDefaults));
  for (std::string_view w : words) {
    bool known = false;
    for (const Group& g : kGroups) known = known || g.keyword == w;
    if (!known) {
      std::string list;
      for (const Group& g : kGroups) list += (list.empty() ? "" : ", ") + std::string(g.keyword);
      throw InputError("contact layout '" + std::string(keywords) + "': unknown keyword '" +
                       std::string(w) + "' (expected some of " + list + ")");
    }
  }
  int next = 0;
  for (const Group& g : kGroups) {
    bool on = false;
    for (std::string_view w : words) on = on || w == g.keyword;
    if (!on) continue;
    layout.*g.offset = next;
    next += g.width < 0 ? history_values : g.width;
  }
  layout.columns = next;
  return layout;
}

std::string ContactLayout::describe() const {
  std::string out;
  for (const Group& g : kGroups) {
    const int start = this->*g.offset;
    if (start < 0) continue;
    const int width = g.width < 0 ? history_values : g.width;
    if (!out.empty()) out += ", ";
    out += std::string(g.keyword) + " c" + std::to_string(start + 1);
    if (width > 1) out += "-" + std::to_string(start + width);
    if (width == 0) out += " (empty)";
  }
  return (kind == ContactKind::kWall ? "wall: " : "pair: ") + out;
}

struct DumpLocalReader::Impl {
  Impl(const std::filesystem::path& path, DumpLocalOptions o)
      : in(path, o.block_bytes), options(o), file_bytes(in.size_bound()) {}
  LineReader in;
  DumpLocalOptions options;
  std::uintmax_t file_bytes = 0;
  std::size_t count = 0;
  std::vector<std::string> plan_names;
  std::vector<Slot> plan;
  bool has_pos = false;

  void make_plan(const detail::DumpHeader& h);
  bool next(Contacts& c);
};

void DumpLocalReader::Impl::make_plan(const detail::DumpHeader& h) {
  const ContactLayout& L = options.layout;
  const bool wall = L.kind == ContactKind::kWall;
  auto fail = [&](const std::string& what) {
    in.fail_at(h.data_line, what + " [layout " + L.describe() + "]");
  };
  if (L.id < 0)
    fail("the contact layout has no 'id' group; contacts cannot be matched to particles");
  if (L.force < 0) fail("the contact layout has no 'force' group");

  // Column k of the compute (0-based) -> column of the dump.
  std::vector<int> where(static_cast<std::size_t>(L.columns), -1);
  std::string_view compute;
  int bracketed = 0, max_k = 0;
  for (std::size_t c = 0; c < h.columns.size(); ++c) {
    std::string_view name;
    int k = 0;
    if (!parse_compute_column(h.columns[c], name, k)) continue;
    if (compute.empty()) compute = name;
    if (name != compute) continue;  // another compute's columns
    ++bracketed;
    max_k = std::max(max_k, k);
    if (k > L.columns) {
      fail("column " + h.columns[c] + " lies beyond the layout's " + std::to_string(L.columns) +
           " columns; give the keywords used in the compute");
    }
    if (where[static_cast<std::size_t>(k - 1)] >= 0) {
      fail("column " + h.columns[c] + " appears twice");
    }
    where[static_cast<std::size_t>(k - 1)] = static_cast<int>(c);
  }
  if (bracketed == 0) {
    // Not c_ID[k] names (a converted file?): positional, if the count fits.
    if (static_cast<int>(h.columns.size()) != L.columns) {
      fail("ITEM: ENTRIES has " + std::to_string(h.columns.size()) +
           " columns and none named c_ID[k]; the layout needs " + std::to_string(L.columns));
    }
    for (int k = 0; k < L.columns; ++k) where[static_cast<std::size_t>(k)] = k;
  } else if (bracketed == max_k && max_k != L.columns) {
    // All of c_ID[1..M] were dumped, so M is the compute's width: the layout is wrong.
    fail("the dump has " + std::to_string(max_k) + " columns c_" + std::string(compute) + "[1.." +
         std::to_string(max_k) + "] but the layout has " + std::to_string(L.columns) +
         "; give the keywords used in the compute (and the number of history values)");
  }

  plan.assign(h.columns.size(), Slot{});
  auto need = [&](int k, Target t, int axis, const char* what) {
    const int c = where[static_cast<std::size_t>(k)];
    if (c < 0) {
      fail("the dump has no column c_" + std::string(compute.empty() ? "ID" : compute) + "[" +
           std::to_string(k + 1) + "] (" + what + ")");
      return;
    }
    plan[static_cast<std::size_t>(c)] = Slot{t, axis};
  };
  if (wall) {
    need(L.id + 0, Target::kMesh, 0, "mesh id");
    need(L.id + 2, Target::kParticle, 0, "particle id");
  } else {
    need(L.id + 0, Target::kIdI, 0, "id of particle i");
    need(L.id + 1, Target::kIdJ, 0, "id of particle j");
    need(L.id + 2, Target::kPeriodic, 0, "periodic flag");
  }
  for (int a = 0; a < 3; ++a) need(L.force + a, Target::kForce, a, "force");
  // Positions are optional: used when all six columns were dumped, ignored when none were.
  int pos_present = 0;
  for (int k = 0; L.pos >= 0 && k < 6; ++k)
    pos_present += where[static_cast<std::size_t>(L.pos + k)] >= 0 ? 1 : 0;
  has_pos = pos_present == 6;
  if (pos_present > 0) {
    for (int a = 0; a < 3; ++a) {
      need(L.pos + a,
           wall ? Target::kContactPoint : Target::kPosI,
           a,
           wall ? "contact point" : "position of i");
      need(L.pos + 3 + a,
           wall ? Target::kPosI : Target::kPosJ,
           a,
           wall ? "particle position" : "position of j");
    }
  }
  plan_names = h.columns;
}

bool DumpLocalReader::Impl::next(Contacts& out) {
  detail::DumpHeader h;
  if (!detail::read_dump_header(in, detail::DumpKind::kLocal, options.units, file_bytes, h)) {
    return false;
  }
  if (plan.empty() || h.columns != plan_names) make_plan(h);
  const bool wall = options.layout.kind == ContactKind::kWall;
  const auto n = static_cast<std::size_t>(h.count);
  const double L = options.units.length_m;
  const double F = options.units.mass_kg * L / (options.units.time_s * options.units.time_s);

  out.step = h.step;
  out.box = h.box;
  out.source = in.where(h.first_line);
  out.path = in.path();
  out.first_row_line = h.data_line + 1;
  out.id_i.resize(n);
  out.id_j.resize(n);
  out.force_on_i_n.resize(n);
  has_pos ? out.position_i_m.resize(n) : out.position_i_m.clear();
  (has_pos && !wall) ? out.position_j_m.resize(n) : out.position_j_m.clear();
  (has_pos && wall) ? out.contact_point_m.resize(n) : out.contact_point_m.clear();
  wall ? out.periodic.clear() : out.periodic.resize(n);
  wall ? out.wall_mesh_id.resize(n) : out.wall_mesh_id.clear();

  const std::size_t ncols = plan.size();
  std::string_view line;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.next(line)) {
      in.fail_at(in.line_number() + 1,
                 "file ends after " + std::to_string(i) + " of " + std::to_string(n) +
                     " entry lines (truncated block; header at " + out.source + ")");
    }
    if (!line.empty() && (line[0] == 'I' || line[0] == ' ') &&
        detail::trim(line).starts_with("ITEM:")) {
      in.fail("NUMBER OF ENTRIES is " + std::to_string(n) + " but only " + std::to_string(i) +
              " entry lines follow the header at " + out.source);
    }
    const char* p = line.data();
    const char* const e = p + line.size();
    std::size_t c = 0;
    for (;;) {
      while (p < e && (*p == ' ' || *p == '\t')) ++p;
      if (p == e) break;
      const char* const t = p;
      while (p < e && *p != ' ' && *p != '\t') ++p;
      if (c < ncols && plan[c].target != Target::kSkip) {
        const Slot& slot = plan[c];
        const std::string_view tok(t, static_cast<std::size_t>(p - t));
        switch (slot.target) {
          case Target::kIdI:
          case Target::kIdJ:
          case Target::kParticle:
          case Target::kMesh:
          case Target::kPeriodic: {
            std::int64_t v = 0;
            if (!detail::scan_int64(t, p, v)) {
              in.fail("column " + plan_names[c] + ": expected an integer id or flag, got " +
                      detail::quote(tok));
            }
            if (detail::id_lost_digits(tok, v)) {
              in.fail("column " + plan_names[c] + ": id " + detail::quote(tok) +
                      " was rounded by %g printing (ids >= 1e6); set a dump_modify format with "
                      "more digits for the id columns");
            }
            if (slot.target == Target::kIdI) out.id_i[i] = v;
            if (slot.target == Target::kIdJ) out.id_j[i] = v;
            if (slot.target == Target::kParticle) {
              out.id_i[i] = v;
              out.id_j[i] = Contacts::kWallId;
            }
            if (slot.target == Target::kMesh) out.wall_mesh_id[i] = static_cast<int>(v);
            if (slot.target == Target::kPeriodic) out.periodic[i] = v != 0 ? 1 : 0;
            break;
          }
          default: {
            double v = 0.0;
            if (!detail::scan_double(t, p, v)) {
              in.fail("column " + plan_names[c] + ": expected a number, got " + detail::quote(tok));
            }
            if (!std::isfinite(v)) {
              in.fail("column " + plan_names[c] + " is " + detail::quote(tok) + " (NaN or inf)");
            }
            const auto a = static_cast<Eigen::Index>(slot.axis);
            if (slot.target == Target::kForce) out.force_on_i_n[i][a] = v * F;
            if (slot.target == Target::kPosI) out.position_i_m[i][a] = v * L;
            if (slot.target == Target::kPosJ) out.position_j_m[i][a] = v * L;
            if (slot.target == Target::kContactPoint) out.contact_point_m[i][a] = v * L;
            break;
          }
        }
      }
      ++c;
    }
    if (c != ncols) {
      in.fail("expected " + std::to_string(ncols) + " values (as named by ITEM: ENTRIES on line " +
              std::to_string(h.data_line) + "), got " + std::to_string(c));
    }
  }
  detail::expect_end_of_block(in, detail::DumpKind::kLocal, h.count);
  ++count;
  return true;
}

DumpLocalReader::DumpLocalReader(const std::filesystem::path& path, DumpLocalOptions options) {
  detail::validate_units(options.units, path.string());
  if (options.layout.columns <= 0) {
    throw InputError(path.string() + ": empty contact layout");
  }
  impl_ = std::make_unique<Impl>(path, options);
}

DumpLocalReader::~DumpLocalReader() = default;
DumpLocalReader::DumpLocalReader(DumpLocalReader&&) noexcept = default;
DumpLocalReader& DumpLocalReader::operator=(DumpLocalReader&&) noexcept = default;

bool DumpLocalReader::next(Contacts& out) { return impl_->next(out); }

std::optional<Contacts> DumpLocalReader::next() {
  Contacts c;
  if (!impl_->next(c)) return std::nullopt;
  return c;
}

std::size_t DumpLocalReader::count() const { return impl_->count; }

std::vector<Contacts> read_dump_local(const std::filesystem::path& path,
                                      const DumpLocalOptions& options) {
  DumpLocalReader reader(path, options);
  std::vector<Contacts> out;
  Contacts c;
  while (reader.next(c)) out.push_back(c);
  return out;
}

}  // namespace fingering::particles
