#include "fingering/particles/dump_custom.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "dump_header.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/particles/id_index.hpp"
#include "line_reader.hpp"

namespace fingering::particles {
namespace {

using detail::LineReader;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "positions are written through a double* with stride 3");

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

int axis_of(char c) { return c - 'x'; }

// Maps the ITEM: ATOMS names to fields; throws for what cannot make a snapshot.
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
};

bool DumpCustomReader::Impl::next(Snapshot& s) {
  detail::DumpHeader h;
  if (!detail::read_dump_header(in, detail::DumpKind::kCustom, options.units, file_bytes, h)) {
    return false;
  }
  if (!have_plan || h.columns != plan.names) {
    plan = make_plan(h.columns, options.units, in, h.data_line);
    have_plan = true;
  }
  const auto n = static_cast<std::size_t>(h.count);
  s.step = h.step;
  s.box = h.box;
  s.source = in.where(h.first_line);
  s.columns = h.columns;
  s.id.resize(n);
  s.position_m.resize(n);
  plan.type ? s.type.resize(n) : s.type.clear();
  plan.velocity ? s.velocity_m_per_s.resize(n) : s.velocity_m_per_s.clear();
  plan.force ? s.force_n.resize(n) : s.force_n.clear();
  plan.omega ? s.omega_rad_per_s.resize(n) : s.omega_rad_per_s.clear();
  plan.radius ? s.radius_m.resize(n) : s.radius_m.clear();
  plan.mass ? s.mass_kg.resize(n) : s.mass_kg.clear();
  plan.density ? s.density_kg_per_m3.resize(n) : s.density_kg_per_m3.clear();

  // What to do with each column: where a real value goes (base pointer, stride 3 for vector
  // components), its unit scale, and which checks apply. Kept in one flat array for the hot loop.
  enum class Op : std::uint8_t { kSkip, kId, kType, kReal, kPositive, kTime };
  struct Dest {
    Op op = Op::kSkip;
    double* base = nullptr;
    std::size_t stride = 1;
    double scale = 1.0;
  };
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

  const std::int64_t first_atom_line = h.data_line + 1;
  double first_time = 0.0;
  const Dest* const dp = dest.data();
  auto blank = [](char ch) { return ch == ' ' || ch == '\t'; };
  auto token_end = [&](const char* q, const char* e) {
    while (q < e && !blank(*q)) ++q;
    return q;
  };
  // Slow path for a real token the fast parser did not take: whole-token parse and messages.
  auto slow_real = [&](std::size_t c, const char* t, const char* e, double& v) -> const char* {
    const char* q = token_end(t, e);
    const std::string_view tok(t, static_cast<std::size_t>(q - t));
    if (!detail::scan_double(t, q, v)) {
      in.fail("column '" + plan.names[c] + "': expected a number, got " + detail::quote(tok));
    }
    if (!std::isfinite(v))
      in.fail("column '" + plan.names[c] + "' is " + detail::quote(tok) + " (NaN or inf)");
    return q;
  };
  auto slow_int = [&](std::size_t c, const char* t, const char* e, std::int64_t& v) -> const char* {
    const char* q = token_end(t, e);
    if (!detail::scan_int64(t, q, v)) {
      in.fail("column '" + plan.names[c] + "': expected an integer, got " +
              detail::quote(std::string_view(t, static_cast<std::size_t>(q - t))));
    }
    return q;
  };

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
            s.id[i] = v;
          } else {
            if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
              in.fail("column 'type': " + std::to_string(v) + " is out of range");
            }
            s.type[i] = static_cast<int>(v);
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
              in.fail("column '" + plan.names[c] + "' must be > 0, got " +
                      detail::quote(std::string_view(t, static_cast<std::size_t>(p - t))));
            }
            d.base[i * d.stride] = v * d.scale;
          } else {  // time
            if (i == 0) {
              first_time = v;
            } else if (v != first_time) {
              in.fail("column 'time' differs between atoms of one snapshot");
            }
          }
          break;
        }
      }
    }
    if (c != ncols) {
      in.fail("expected " + std::to_string(ncols) + " values (as named by ITEM: ATOMS on line " +
              std::to_string(h.data_line) + "), got " + std::to_string(c));
    }
  }
  detail::expect_end_of_block(in, detail::DumpKind::kCustom, h.count);

  // Scaled coordinates are fractions of the box.
  for (std::size_t ax = 0; ax < 3; ++ax) {
    if (plan.position_kind[ax] != Field::kScaledPos) continue;
    const double lo = s.box.lo[static_cast<Eigen::Index>(ax)];
    const double len = s.box.size()[static_cast<Eigen::Index>(ax)];
    for (auto& x : s.position_m)
      x[static_cast<Eigen::Index>(ax)] = lo + x[static_cast<Eigen::Index>(ax)] * len;
  }
  // Mass from density when the dump has no mass column (sphere volume).
  if (plan.mass && plan.density &&
      !std::count_if(plan.columns.begin(), plan.columns.end(), [](const Column& c) {
        return c.field == Field::kMass;
      })) {
    for (std::size_t i = 0; i < n; ++i) {
      const double r = s.radius_m[i];
      s.mass_kg[i] = s.density_kg_per_m3[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
  }
  // Time: the file's own time wins over step * dt.
  if (h.time_s) {
    s.time_s = *h.time_s;
    s.time_known = true;
  } else if (plan.time && n > 0) {
    s.time_s = first_time * options.units.time_s;
    s.time_known = true;
  } else if (options.timestep_s > 0.0) {
    s.time_s = static_cast<double>(s.step) * options.timestep_s;
    s.time_known = true;
  } else {
    s.time_s = 0.0;
    s.time_known = false;
  }
  if (options.check_unique_ids) {
    const auto dup = ids.build(s.id);
    if (dup) {
      in.fail_at(first_atom_line + static_cast<std::int64_t>(dup->second),
                 "id " + std::to_string(s.id[dup->second]) +
                     " appears twice in the snapshot (first on line " +
                     std::to_string(first_atom_line + static_cast<std::int64_t>(dup->first)) + ")");
    }
  }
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
