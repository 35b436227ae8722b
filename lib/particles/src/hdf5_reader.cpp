// The toolkit's HDF5 snapshot files: the reader, which takes a file as untrusted input (layout
// in hdf5_snapshots.hpp; the writer is hdf5_writer.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>
#include <utility>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/natural_sort.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/h5/h5.hpp"
#include "fingering/particles/checks.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "hdf5_layout.hpp"

namespace fingering::particles {
namespace {

using detail::kFormat;
namespace L = detail::layout;
using h5::Object;

// ---------------------------------------------------------------- reading

// "<file>:<object>" for messages about what a file holds (not about HDF5 failing).
std::string where(const Object& o) { return o.file() + ":" + o.path(); }

std::optional<std::string> read_string_attr(const Object& o, const char* name) {
  return o.read_string_attr(name);
}

// Numeric attribute of exactly `count` values, converted to the memory type.
template <class T>
bool read_attr(const Object& o,
               const char* name,
               hid_t mem_type,
               T* out,
               hssize_t count,
               const std::string& w) {
  if (!o.has_attr(name)) return false;
  if (o.attr_points(name) != count) {
    throw InputError(w + ": attribute '" + name + "' should hold " + std::to_string(count) +
                     " value(s)");
  }
  o.read_attr(name, mem_type, out);
  return true;
}

// A file declares its sizes; a few hundred bytes can declare 2e9 particles or a 2000^3 grid
// (HDF5 stores no chunk that was never written, and reads it as the fill value). Before we
// allocate for a dataset, the file must hold its data: every byte without a filter, or at least
// 1/1032 of them through deflate (zlib's largest ratio; shuffle and checksums keep the size).
// Other filters (scale-offset, n-bit, szip) have no such bound: there only the memory budget of
// the caller holds.
void require_stored(const Object& ds, double declared_bytes) {
  if (!(declared_bytes > 0.0)) return;
  double expand = 1.0;
  const h5::Handle dcpl(H5Dget_create_plist(ds.id()), H5Pclose);
  const int filters = dcpl.valid() ? H5Pget_nfilters(dcpl.get()) : 0;
  for (int k = 0; k < filters; ++k) {
    unsigned flags = 0, config = 0, values[8];
    std::size_t count = 8;
    char name[16];
    const H5Z_filter_t f =
        H5Pget_filter2(dcpl.get(), unsigned(k), &flags, &count, values, sizeof name, name, &config);
    if (f == H5Z_FILTER_DEFLATE)
      expand *= 1032.0;
    else if (f != H5Z_FILTER_SHUFFLE && f != H5Z_FILTER_FLETCHER32)
      return;
  }
  const double stored = static_cast<double>(H5Dget_storage_size(ds.id()));
  if (stored * expand < declared_bytes) {
    throw InputError(where(ds) + ": declares " + byte_text(declared_bytes) +
                     " of data but the file holds only " + byte_text(stored) +
                     " of it (a damaged or hand-made file)");
  }
}

// Bytes of a dataset's declared elements in the file's type.
double declared_bytes(const Object& ds, const std::vector<hsize_t>& dims) {
  const h5::Handle type(H5Dget_type(ds.id()), H5Tclose);
  double n = type.valid() ? static_cast<double>(H5Tget_size(type.get())) : 1.0;
  for (hsize_t d : dims) n *= static_cast<double>(d);
  return n;
}

// The rows of dataset `name` (the particle or contact count), to size the memory budget before
// any dataset is read. 0 when there is none or it is not one-dimensional (read_dataset says
// what is wrong then).
double declared_rows(const Object& group, const char* name) {
  if (!group.has(name)) return 0.0;
  const auto dims = group.open_dataset(name).dims();
  return dims.size() == 1 ? static_cast<double>(dims[0]) : 0.0;
}

// Bytes in memory per particle of a snapshot with every column (id, type, 4 vectors, 3
// scalars: 132) plus the flat copy a vector is read through (24), rounded up.
constexpr double kBytesPerParticle = 160.0;
// Per contact: ids, 4 vectors, periodic and wall id (213) plus a flat copy (24), rounded up.
constexpr double kBytesPerContact = 240.0;
// Per gas cell: void fraction, pressure and velocity (40) plus the flat velocity (24).
constexpr double kBytesPerGasCell = 64.0;

// The unit the toolkit writes for dataset `name` (hdf5_writer.cpp), or null for counts and ids.
const char* si_unit(const char* name) {
  static constexpr std::pair<std::string_view, const char*> kUnits[] = {{"position", "m"},
                                                                        {"contact_point", "m"},
                                                                        {"position_i", "m"},
                                                                        {"position_j", "m"},
                                                                        {"radius", "m"},
                                                                        {"velocity", "m/s"},
                                                                        {"mass", "kg"},
                                                                        {"density", "kg/m^3"},
                                                                        {"force", "N"},
                                                                        {"omega", "rad/s"},
                                                                        {"pressure", "Pa"},
                                                                        {"void_fraction", "1"}};
  for (const auto& [n, u] : kUnits)
    if (n == name) return u;
  return nullptr;
}

// A dataset's "units" attribute, where it has one, must be the SI unit the reader takes: a file
// with positions in mm (units = "mm") was read as metres without a word (issue 23 #12).
void require_si_units(const Object& ds, const char* name) {
  const char* want = si_unit(name);
  if (want == nullptr) return;
  const std::optional<std::string> units = read_string_attr(ds, "units");
  if (!units || *units == want) return;
  std::string shown;
  for (char ch : units->substr(0, 40)) shown += (ch >= ' ' && ch <= '~') ? ch : '?';
  throw InputError(where(ds) + ": units = '" + shown + "', expected '" + want +
                   "' (the toolkit's HDF5 files hold SI values; convert the dataset to " + want +
                   ")");
}

// Reads dataset `name` of shape (rows) or (rows, cols). rows < 0: take the dataset's.
template <class T>
bool read_dataset(const Object& group,
                  const char* name,
                  hid_t mem_type,
                  std::size_t cols,
                  std::int64_t& rows,
                  std::vector<T>& out) {
  if (!group.has(name)) return false;
  const Object ds = group.open_dataset(name);
  const std::string w = where(ds);
  const auto dims = ds.dims();
  const std::size_t want_rank = cols == 1 ? 1 : 2;
  if (dims.size() != want_rank || (cols > 1 && dims[1] != cols)) {
    throw InputError(w + ": expected shape (N" +
                     (cols > 1 ? " x " + std::to_string(cols) : std::string()) + ")");
  }
  const auto n = static_cast<std::int64_t>(dims[0]);
  if (rows >= 0 && n != rows) {
    throw InputError(w + ": has " + std::to_string(n) + " rows, expected " + std::to_string(rows) +
                     " (as many as 'id')");
  }
  rows = n;
  require_si_units(ds, name);
  require_stored(ds, declared_bytes(ds, dims));
  out.resize(static_cast<std::size_t>(n) * cols);
  if (n > 0) ds.read(mem_type, out.data());
  return true;
}

bool read_vec3(const Object& group,
               const char* name,
               std::int64_t rows,
               std::vector<Eigen::Vector3d>& out) {
  std::vector<double> flat;
  if (!read_dataset(group, name, H5T_NATIVE_DOUBLE, 3, rows, flat)) {
    out.clear();
    return false;
  }
  out.resize(static_cast<std::size_t>(rows));
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return true;
}

}  // namespace

// ================================================================ reader

struct Hdf5SnapshotReader::Impl {
  explicit Impl(const std::filesystem::path& p) : path(p.string()), file(p), root(file.root()) {}
  std::string path;
  h5::InputFile file;
  Object root;
  std::optional<Object> snapshots;
  std::vector<std::string> names;
  std::size_t next = 0;

  Object open(std::size_t index) const {
    if (index >= names.size()) {
      throw std::out_of_range("Hdf5SnapshotReader: snapshot " + std::to_string(index) + " of " +
                              std::to_string(names.size()));
    }
    return snapshots->open_group(names[index]);
  }
};

Hdf5SnapshotReader::Hdf5SnapshotReader(const std::filesystem::path& path)
    : impl_([&] {
        // Our own words for the two commonest cases, before HDF5 is asked to open it.
        h5::init();
        const std::string p = path.string();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) throw InputError(p + ": no such file");
        if (H5Fis_hdf5(p.c_str()) <= 0) {
          H5Eclear2(H5E_DEFAULT);
          throw InputError(p + ": not an HDF5 file");
        }
        return std::make_unique<Impl>(path);
      }()) {
  const std::string& p = impl_->path;
  const Object& root = impl_->root;
  const auto format = read_string_attr(root, L::kFormatAttr);
  if (!format || *format != kFormat) {
    throw InputError(p + ": not a fingering particle file (root attribute 'format' should be '" +
                     kFormat + "')");
  }
  int version = 0;
  if (!read_attr(root, L::kFormatVersionAttr, H5T_NATIVE_INT, &version, 1, p)) {
    throw InputError(p + ": root attribute 'format_version' is missing");
  }
  if (version < 1 || version > kHdf5FormatVersion) {
    throw InputError(p + ": format_version " + std::to_string(version) +
                     " is not supported (this toolkit reads up to " +
                     std::to_string(kHdf5FormatVersion) + ")");
  }
  if (!root.has(L::kSnapshots)) throw InputError(p + ": no group /snapshots");
  impl_->snapshots.emplace(root.open_group(L::kSnapshots));
  impl_->names = impl_->snapshots->link_names();
  std::sort(impl_->names.begin(),
            impl_->names.end(),
            [](const std::string& a, const std::string& b) { return natural_less(a, b); });
}

Hdf5SnapshotReader::~Hdf5SnapshotReader() = default;
Hdf5SnapshotReader::Hdf5SnapshotReader(Hdf5SnapshotReader&&) noexcept = default;
Hdf5SnapshotReader& Hdf5SnapshotReader::operator=(Hdf5SnapshotReader&&) noexcept = default;

std::size_t Hdf5SnapshotReader::size() const { return impl_->names.size(); }

Snapshot Hdf5SnapshotReader::read(std::size_t index) const {
  const Object g = impl_->open(index);
  const std::string w = where(g);
  Snapshot s;
  s.source = w;
  if (!read_attr(g, L::kStepAttr, H5T_NATIVE_INT64, &s.step, 1, w)) {
    throw InputError(w + ": attribute 'step' is missing");
  }
  if (!read_attr(g, L::kTimeAttr, H5T_NATIVE_DOUBLE, &s.time_s, 1, w)) {
    throw InputError(w + ": attribute 'time_s' is missing");
  }
  std::uint8_t known = 1;
  read_attr(g, L::kTimeKnownAttr, H5T_NATIVE_UINT8, &known, 1, w);
  s.time_known = known != 0;
  if (!read_attr(g, L::kBoxLoAttr, H5T_NATIVE_DOUBLE, s.box.lo.data(), 3, w) ||
      !read_attr(g, L::kBoxHiAttr, H5T_NATIVE_DOUBLE, s.box.hi.data(), 3, w)) {
    throw InputError(w + ": attributes 'box_lo_m' and 'box_hi_m' are required");
  }
  std::array<std::uint8_t, 3> periodic{0, 0, 0};
  read_attr(g, L::kBoxPeriodicAttr, H5T_NATIVE_UINT8, periodic.data(), 3, w);
  for (std::size_t a = 0; a < 3; ++a) s.box.periodic[a] = periodic[a] != 0;

  const double rows = declared_rows(g, L::kId);
  require_memory_budget(kBytesPerParticle * rows,
                        default_memory_limit_bytes(),
                        w + ": the " + number_text(rows) + " particles it declares");
  std::int64_t n = -1;
  if (!read_dataset(g, L::kId, H5T_NATIVE_INT64, 1, n, s.id)) {
    throw InputError(w + ": dataset 'id' is missing");
  }
  s.columns = {"id"};
  if (read_dataset(g, L::kType, H5T_NATIVE_INT, 1, n, s.type)) s.columns.push_back("type");
  if (!read_vec3(g, L::kPosition, n, s.position_m)) {
    throw InputError(w + ": dataset 'position' is missing");
  }
  s.columns.insert(s.columns.end(), {"x", "y", "z"});
  if (read_vec3(g, L::kVelocity, n, s.velocity_m_per_s))
    s.columns.insert(s.columns.end(), {"vx", "vy", "vz"});
  if (read_dataset(g, L::kRadius, H5T_NATIVE_DOUBLE, 1, n, s.radius_m))
    s.columns.push_back("radius");
  if (read_dataset(g, L::kMass, H5T_NATIVE_DOUBLE, 1, n, s.mass_kg)) s.columns.push_back("mass");
  if (read_dataset(g, L::kDensity, H5T_NATIVE_DOUBLE, 1, n, s.density_kg_per_m3))
    s.columns.push_back("density");
  if (read_vec3(g, L::kForce, n, s.force_n)) s.columns.insert(s.columns.end(), {"fx", "fy", "fz"});
  if (read_vec3(g, L::kOmega, n, s.omega_rad_per_s)) {
    s.columns.insert(s.columns.end(), {"omegax", "omegay", "omegaz"});
  }
  validate_snapshot(s);
  return s;
}

bool Hdf5SnapshotReader::has_contacts(std::size_t index) const {
  return impl_->open(index).has(L::kContacts);
}

bool Hdf5SnapshotReader::read_contacts(std::size_t index, Contacts& c) const {
  c = Contacts{};
  const Object g = impl_->open(index);
  if (!g.has(L::kContacts)) return false;
  const Object cg = g.open_group(L::kContacts);
  const std::string w = where(cg);
  c.source = w;
  c.path = impl_->path;
  if (!read_attr(cg, L::kStepAttr, H5T_NATIVE_INT64, &c.step, 1, w)) {
    throw InputError(w + ": attribute 'step' is missing");
  }
  // The box is the snapshot's.
  read_attr(g, L::kBoxLoAttr, H5T_NATIVE_DOUBLE, c.box.lo.data(), 3, w);
  read_attr(g, L::kBoxHiAttr, H5T_NATIVE_DOUBLE, c.box.hi.data(), 3, w);
  std::array<std::uint8_t, 3> periodic{0, 0, 0};
  read_attr(g, L::kBoxPeriodicAttr, H5T_NATIVE_UINT8, periodic.data(), 3, w);
  for (std::size_t a = 0; a < 3; ++a) c.box.periodic[a] = periodic[a] != 0;
  const double rows = declared_rows(cg, L::kIdI);
  require_memory_budget(kBytesPerContact * rows,
                        default_memory_limit_bytes(),
                        w + ": the " + number_text(rows) + " contacts it declares");
  std::int64_t m = -1;
  if (!read_dataset(cg, L::kIdI, H5T_NATIVE_INT64, 1, m, c.id_i) ||
      !read_dataset(cg, L::kIdJ, H5T_NATIVE_INT64, 1, m, c.id_j) ||
      !read_vec3(cg, L::kContactForce, m, c.force_on_i_n)) {
    throw InputError(w + ": datasets 'id_i', 'id_j' and 'force' are required");
  }
  read_vec3(cg, L::kContactPoint, m, c.contact_point_m);
  read_vec3(cg, L::kPositionI, m, c.position_i_m);
  read_vec3(cg, L::kPositionJ, m, c.position_j_m);
  read_dataset(cg, L::kPeriodic, H5T_NATIVE_UINT8, 1, m, c.periodic);
  read_dataset(cg, L::kWallMeshId, H5T_NATIVE_INT, 1, m, c.wall_mesh_id);
  validate_contacts(c);
  return true;
}

bool Hdf5SnapshotReader::has_gas(std::size_t index) const {
  return impl_->open(index).has(L::kGas);
}

bool Hdf5SnapshotReader::read_gas(std::size_t index, GasFields& out) const {
  out = GasFields{};
  const Object g = impl_->open(index);
  if (!g.has(L::kGas)) return false;
  const Object gg = g.open_group(L::kGas);
  const std::string w = where(gg);
  if (!read_attr(gg, L::kCellsAttr, H5T_NATIVE_INT, out.cells.data(), 3, w) ||
      !read_attr(gg, L::kGridOriginAttr, H5T_NATIVE_DOUBLE, out.origin_m.data(), 3, w) ||
      !read_attr(gg, L::kSpacingAttr, H5T_NATIVE_DOUBLE, out.spacing_m.data(), 3, w))
    throw InputError(w + ": attributes 'cells', 'origin_m' and 'spacing_m' are required");
  if (out.cells[0] <= 0 || out.cells[1] <= 0 || out.cells[2] <= 0)
    throw InputError(w + ": 'cells' must be positive");
  const std::vector<hsize_t> dims = {
      hsize_t(out.cells[2]), hsize_t(out.cells[1]), hsize_t(out.cells[0])};
  const double cells = double(dims[0]) * double(dims[1]) * double(dims[2]);
  require_memory_budget(kBytesPerGasCell * cells,
                        default_memory_limit_bytes(),
                        w + ": the gas grid of " + number_text(cells) + " cells it declares");
  const std::size_t n = std::size_t(dims[0] * dims[1] * dims[2]);
  auto get = [&](const char* name, std::vector<double>& v, bool vec) {
    if (!gg.has(name)) throw InputError(w + ": dataset '" + std::string(name) + "' is missing");
    const Object ds = gg.open_dataset(name);
    std::vector<hsize_t> want = dims;
    if (vec) want.push_back(3);
    if (ds.dims() != want)
      throw InputError(where(ds) + ": shape does not match the attribute 'cells'");
    require_si_units(ds, name);
    require_stored(ds, declared_bytes(ds, want));
    v.resize(n * (vec ? 3 : 1));
    ds.read(H5T_NATIVE_DOUBLE, v.data());
    // A NaN or negative void fraction (or a NaN pressure) was stored by `dumps` as it came
    // (issue 23 #12): the fields must be finite, the void fraction in [0, 1].
    const bool fraction = std::string_view(name) == "void_fraction";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (std::isfinite(v[i]) && (!fraction || (v[i] >= 0.0 && v[i] <= 1.0))) continue;
      char value[32];
      std::snprintf(value, sizeof value, "%g", v[i]);
      throw InputError(
          where(ds) + ": entry " + std::to_string(vec ? i / 3 : i) + " is " + value +
          (fraction ? ", expected a void fraction in [0, 1]" : ", expected a finite value"));
    }
  };
  get(L::kVoidFraction, out.void_fraction, false);
  get(L::kPressure, out.pressure_pa, false);
  std::vector<double> flat;
  get(L::kGasVelocity, flat, true);
  out.velocity_m_per_s.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out.velocity_m_per_s[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return true;
}

bool Hdf5SnapshotReader::next(Snapshot& out, Contacts* contacts, GasFields* gas) {
  if (impl_->next >= impl_->names.size()) return false;
  out = read(impl_->next);
  if (contacts != nullptr) read_contacts(impl_->next, *contacts);
  if (gas != nullptr) read_gas(impl_->next, *gas);
  ++impl_->next;
  return true;
}

}  // namespace fingering::particles
