#include "fingering/particles/dump_custom.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "dump_custom_plan.hpp"
#include "dump_header.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/particles/id_index.hpp"
#include "line_reader.hpp"

namespace fingering::particles {
namespace {

using detail::Column;
using detail::Field;
using detail::LineReader;
using detail::Plan;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "positions are written through a double* with stride 3");

// What to do with each column of an atom line: where a real value goes (base pointer, stride 3
// for vector components), its unit scale, and which checks apply. Kept in one flat array for the
// hot loop of AtomLines::parse.
enum class Op : std::uint8_t { kSkip, kId, kType, kReal, kPositive, kTime };
struct Dest {
  Op op = Op::kSkip;
  double* base = nullptr;
  std::size_t stride = 1;
  double scale = 1.0;
};

// Sizes the snapshot's arrays for `n` atoms: the ones the plan fills, and empties the others so a
// reused Snapshot carries nothing over from the previous frame.
void size_snapshot(const Plan& plan, std::size_t n, Snapshot& s) {
  s.id.resize(n);
  s.position_m.resize(n);
  plan.type ? s.type.resize(n) : s.type.clear();
  plan.velocity ? s.velocity_m_per_s.resize(n) : s.velocity_m_per_s.clear();
  plan.force ? s.force_n.resize(n) : s.force_n.clear();
  plan.omega ? s.omega_rad_per_s.resize(n) : s.omega_rad_per_s.clear();
  plan.radius ? s.radius_m.resize(n) : s.radius_m.clear();
  plan.mass ? s.mass_kg.resize(n) : s.mass_kg.clear();
  plan.density ? s.density_kg_per_m3.resize(n) : s.density_kg_per_m3.clear();
}

// One Dest per column, pointing into the arrays of `s` (sized by size_snapshot before).
std::vector<Dest> destinations(const Plan& plan, Snapshot& s) {
  const std::size_t ncols = plan.columns.size();
  std::vector<Dest> dest(ncols);
  // Component `ax` of the first vector (nullptr for an empty snapshot, where nothing is written).
  auto first = [](std::vector<Eigen::Vector3d>& v, std::size_t ax) {
    return v.empty() ? nullptr : v[0].data() + ax;
  };
  for (std::size_t c = 0; c < ncols; ++c) {
    const Column& col = plan.columns[c];
    const auto ax = static_cast<std::size_t>(col.axis);
    Dest& d = dest[c];
    d.scale = col.scale;
    d.op = Op::kReal;
    switch (col.field) {
      case Field::kSkip:
        d.op = Op::kSkip;
        break;
      case Field::kId:
        d.op = Op::kId;
        break;
      case Field::kType:
        d.op = Op::kType;
        break;
      case Field::kTime:
        d.op = Op::kTime;
        break;
      case Field::kPos:
      case Field::kScaledPos:
        d.base = first(s.position_m, ax);
        d.stride = 3;
        break;
      case Field::kVel:
        d.base = first(s.velocity_m_per_s, ax);
        d.stride = 3;
        break;
      case Field::kForce:
        d.base = first(s.force_n, ax);
        d.stride = 3;
        break;
      case Field::kOmega:
        d.base = first(s.omega_rad_per_s, ax);
        d.stride = 3;
        break;
      case Field::kRadius:
      case Field::kDiameter:
        d.base = s.radius_m.data();
        d.op = Op::kPositive;
        break;
      case Field::kMass:
        d.base = s.mass_kg.data();
        d.op = Op::kPositive;
        break;
      case Field::kDensity:
        d.base = s.density_kg_per_m3.data();
        d.op = Op::kPositive;
        break;
    }
  }
  return dest;
}

bool blank(char ch) { return ch == ' ' || ch == '\t'; }

const char* token_end(const char* q, const char* e) {
  while (q < e && !blank(*q)) ++q;
  return q;
}

// Parses the atom lines of one snapshot into the destinations. The fast paths (from_chars,
// parse_double_prefix) take well-formed tokens; anything else goes to slow_real/slow_int, which
// parse the whole token again and say what was wrong.
class AtomLines {
 public:
  AtomLines(const LineReader& in, const Plan& plan, const std::vector<Dest>& dest, Snapshot& s)
      : in_(in), names_(plan.names), dp_(dest.data()), ncols_(dest.size()), s_(s) {}

  // Line `i` of the snapshot; `data_line` (the ITEM: ATOMS line) is quoted in a count mismatch.
  void parse(std::size_t i, std::string_view line, std::int64_t data_line);

  // The value of the `time` column (the same on every atom line, checked), 0 without one.
  double time() const { return first_time_; }

 private:
  const char* slow_real(std::size_t c, const char* t, const char* e, double& v) const {
    const char* q = token_end(t, e);
    const std::string_view tok(t, static_cast<std::size_t>(q - t));
    if (!detail::scan_double(t, q, v)) {
      in_.fail("column '" + names_[c] + "': expected a number, got " + detail::quote(tok));
    }
    if (!std::isfinite(v))
      in_.fail("column '" + names_[c] + "' is " + detail::quote(tok) + " (NaN or inf)");
    return q;
  }
  const char* slow_int(std::size_t c, const char* t, const char* e, std::int64_t& v) const {
    const char* q = token_end(t, e);
    if (!detail::scan_int64(t, q, v)) {
      in_.fail("column '" + names_[c] + "': expected an integer, got " +
               detail::quote(std::string_view(t, static_cast<std::size_t>(q - t))));
    }
    return q;
  }

  const LineReader& in_;
  const std::vector<std::string>& names_;
  const Dest* dp_;
  std::size_t ncols_;
  Snapshot& s_;
  double first_time_ = 0.0;
};

void AtomLines::parse(std::size_t i, std::string_view line, std::int64_t data_line) {
  // Locals, not members, in the loop: the stores into the snapshot cannot alias them.
  const Dest* const dp = dp_;
  const std::size_t ncols = ncols_;
  const char* p = line.data();
  const char* const e = p + line.size();
  std::size_t c = 0;
  for (;; ++c) {
    while (p < e && blank(*p)) ++p;
    if (p == e) break;
    if (c >= ncols) {
      p = token_end(p, e);
      continue;
    }
    const Dest& d = dp[c];
    switch (d.op) {
      case Op::kSkip:
        p = token_end(p, e);
        break;
      case Op::kId:
      case Op::kType: {
        std::int64_t v = 0;
        auto [q, ec] = std::from_chars(p, e, v);
        if (ec == std::errc() && (q == e || blank(*q))) {
          p = q;
        } else {
          p = slow_int(c, p, e, v);
        }
        if (d.op == Op::kId) {
          s_.id[i] = v;
        } else {
          if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
            in_.fail("column 'type': " + std::to_string(v) + " is out of range");
          }
          s_.type[i] = static_cast<int>(v);
        }
        break;
      }
      default: {
        double v = 0.0;
        const char* q = detail::parse_double_prefix(p, e, v);
        const char* const t = p;
        if (q != nullptr && (q == e || blank(*q))) {
          p = q;
        } else {
          p = slow_real(c, p, e, v);
        }
        if (d.op == Op::kReal) {
          d.base[i * d.stride] = v * d.scale;
        } else if (d.op == Op::kPositive) {
          if (!(v > 0.0)) {
            in_.fail("column '" + names_[c] + "' must be > 0, got " +
                     detail::quote(std::string_view(t, static_cast<std::size_t>(p - t))));
          }
          d.base[i * d.stride] = v * d.scale;
        } else {  // time
          if (i == 0) {
            first_time_ = v;
          } else if (v != first_time_) {
            in_.fail("column 'time' differs between atoms of one snapshot");
          }
        }
        break;
      }
    }
  }
  if (c != ncols) {
    in_.fail("expected " + std::to_string(ncols) + " values (as named by ITEM: ATOMS on line " +
             std::to_string(data_line) + "), got " + std::to_string(c));
  }
}

// Reads the header's `count` atom lines into `s`; returns the `time` column's value (0 without
// one). A short block (end of file or the next ITEM: too early) fails naming the header.
double read_atom_lines(LineReader& in, const detail::DumpHeader& h, const Plan& plan, Snapshot& s) {
  const auto n = static_cast<std::size_t>(h.count);
  const std::vector<Dest> dest = destinations(plan, s);
  AtomLines atoms(in, plan, dest, s);
  std::string_view line;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.next(line)) {
      in.fail_at(in.line_number() + 1,
                 "file ends after " + std::to_string(i) + " of " + std::to_string(n) +
                     " atom lines (truncated snapshot; header at " + s.source + ")");
    }
    // Data lines start with a digit or a sign; only then is a header possible here.
    if (!line.empty() && (line[0] == 'I' || line[0] == ' ') &&
        detail::trim(line).starts_with("ITEM:")) {
      in.fail("NUMBER OF ATOMS is " + std::to_string(n) + " but only " + std::to_string(i) +
              " atom lines follow the header at " + s.source);
    }
    atoms.parse(i, line, h.data_line);
  }
  detail::expect_end_of_block(in, detail::DumpKind::kCustom, h.count);
  return atoms.time();
}

// Scaled coordinates are fractions of the box.
void unscale_positions(const Plan& plan, Snapshot& s) {
  for (std::size_t ax = 0; ax < 3; ++ax) {
    if (plan.position_kind[ax] != Field::kScaledPos) continue;
    const double lo = s.box.lo[static_cast<Eigen::Index>(ax)];
    const double len = s.box.size()[static_cast<Eigen::Index>(ax)];
    for (auto& x : s.position_m)
      x[static_cast<Eigen::Index>(ax)] = lo + x[static_cast<Eigen::Index>(ax)] * len;
  }
}

// Mass from density when the dump has no mass column (sphere volume).
void mass_from_density(const Plan& plan, Snapshot& s) {
  if (plan.mass && plan.density &&
      !std::count_if(plan.columns.begin(), plan.columns.end(), [](const Column& c) {
        return c.field == Field::kMass;
      })) {
    for (std::size_t i = 0; i < s.id.size(); ++i) {
      const double r = s.radius_m[i];
      s.mass_kg[i] = s.density_kg_per_m3[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
  }
}

// Time: the file's own time (ITEM: TIME) wins over the time column, which wins over step * dt.
// `time_column` is the column's value in dump units.
void set_time(const detail::DumpHeader& h,
              const Plan& plan,
              double time_column,
              const DumpCustomOptions& options,
              Snapshot& s) {
  if (h.time_s) {
    s.time_s = *h.time_s;
    s.time_known = true;
  } else if (plan.time && h.count > 0) {
    s.time_s = time_column * options.units.time_s;
    s.time_known = true;
  } else if (options.timestep_s > 0.0) {
    s.time_s = static_cast<double>(s.step) * options.timestep_s;
    s.time_known = true;
  } else {
    s.time_s = 0.0;
    s.time_known = false;
  }
}

}  // namespace

struct DumpCustomReader::Impl {
  Impl(const std::filesystem::path& path, DumpCustomOptions o)
      : in(path, o.block_bytes), options(o), file_bytes(in.size_bound()) {}
  LineReader in;
  DumpCustomOptions options;
  std::uintmax_t file_bytes = 0;
  std::size_t count = 0;
  Plan plan;
  bool have_plan = false;
  IdIndex ids;

  bool next(Snapshot& s);
  void check_unique_ids(const detail::DumpHeader& h, const Snapshot& s);
};

// Each id once per snapshot; the message names both lines.
void DumpCustomReader::Impl::check_unique_ids(const detail::DumpHeader& h, const Snapshot& s) {
  const std::int64_t first_atom_line = h.data_line + 1;
  const auto dup = ids.build(s.id);
  if (dup) {
    in.fail_at(first_atom_line + static_cast<std::int64_t>(dup->second),
               "id " + std::to_string(s.id[dup->second]) +
                   " appears twice in the snapshot (first on line " +
                   std::to_string(first_atom_line + static_cast<std::int64_t>(dup->first)) + ")");
  }
}

bool DumpCustomReader::Impl::next(Snapshot& s) {
  detail::DumpHeader h;
  if (!detail::read_dump_header(in, detail::DumpKind::kCustom, options.units, file_bytes, h)) {
    return false;
  }
  // The column plan is rebuilt only when ITEM: ATOMS names change between snapshots.
  if (!have_plan || h.columns != plan.names) {
    plan = make_plan(h.columns, options.units, in, h.data_line);
    have_plan = true;
  }
  s.step = h.step;
  s.box = h.box;
  s.source = in.where(h.first_line);
  s.columns = h.columns;
  size_snapshot(plan, static_cast<std::size_t>(h.count), s);
  const double time_column = read_atom_lines(in, h, plan, s);
  unscale_positions(plan, s);
  mass_from_density(plan, s);
  set_time(h, plan, time_column, options, s);
  if (options.check_unique_ids) check_unique_ids(h, s);
  ++count;
  return true;
}

DumpCustomReader::DumpCustomReader(const std::filesystem::path& path, DumpCustomOptions options) {
  if (!std::isfinite(options.timestep_s) || options.timestep_s < 0.0) {
    throw InputError(path.string() + ": time step must be a finite number >= 0 s, got " +
                     number_text(options.timestep_s));
  }
  detail::validate_units(options.units, path.string());
  impl_ = std::make_unique<Impl>(path, options);
}

DumpCustomReader::~DumpCustomReader() = default;
DumpCustomReader::DumpCustomReader(DumpCustomReader&&) noexcept = default;
DumpCustomReader& DumpCustomReader::operator=(DumpCustomReader&&) noexcept = default;

bool DumpCustomReader::next(Snapshot& out) { return impl_->next(out); }

std::optional<Snapshot> DumpCustomReader::next() {
  Snapshot s;
  if (!impl_->next(s)) return std::nullopt;
  return s;
}

std::size_t DumpCustomReader::count() const { return impl_->count; }

std::vector<Snapshot> read_dump_custom(const std::filesystem::path& path,
                                       const DumpCustomOptions& options) {
  DumpCustomReader reader(path, options);
  std::vector<Snapshot> out;
  Snapshot s;
  while (reader.next(s)) out.push_back(s);
  return out;
}

}  // namespace fingering::particles
