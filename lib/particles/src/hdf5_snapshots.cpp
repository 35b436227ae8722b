#include "fingering/particles/hdf5_snapshots.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/natural_sort.hpp"
#include "fingering/core/version.hpp"
#include "fingering/particles/checks.hpp"
#include "h5_handle.hpp"

namespace fingering::particles {
namespace {

using detail::H5Handle;

constexpr const char* kFormat = "fingering-particles";

// ---------------------------------------------------------------- writing

void check(herr_t status, const std::string& what) {
  if (status < 0) throw InputError(what);
}

void write_string_attr(hid_t obj,
                       const char* name,
                       const std::string& value,
                       const std::string& where) {
  H5Handle type = detail::h5_type(H5Tcopy(H5T_C_S1));
  check(H5Tset_size(type.get(), value.size() + 1), where + ": cannot make string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), where + ": cannot make string type");
  H5Handle space = detail::h5_space(H5Screate(H5S_SCALAR));
  H5Handle attr = detail::h5_attribute(
      H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw InputError(where + ": cannot create attribute '" + name + "'");
  check(H5Awrite(attr.get(), type.get(), value.c_str()),
        where + ": cannot write attribute '" + name + "'");
}

template <class T>
void write_attr(hid_t obj,
                const char* name,
                hid_t file_type,
                hid_t mem_type,
                const T* values,
                hsize_t count,
                const std::string& where) {
  H5Handle space =
      detail::h5_space(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr));
  H5Handle attr =
      detail::h5_attribute(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw InputError(where + ": cannot create attribute '" + name + "'");
  check(H5Awrite(attr.get(), mem_type, values), where + ": cannot write attribute '" + name + "'");
}

// rows x cols dataset (cols == 1: one-dimensional).
void write_dataset(hid_t group,
                   const char* name,
                   hid_t file_type,
                   hid_t mem_type,
                   const void* data,
                   std::size_t rows,
                   std::size_t cols,
                   const char* units,
                   int level,
                   const std::string& where) {
  const std::array<hsize_t, 2> dims = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  const int rank = cols == 1 ? 1 : 2;
  H5Handle space = detail::h5_space(H5Screate_simple(rank, dims.data(), nullptr));
  H5Handle dcpl = detail::h5_plist(H5Pcreate(H5P_DATASET_CREATE));
  if (rows > 0 && level > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    const std::array<hsize_t, 2> chunk = {std::min<hsize_t>(dims[0], 65536), dims[1]};
    check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), where + ": cannot set chunks");
    check(H5Pset_shuffle(dcpl.get()), where + ": cannot set shuffle");
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(level)), where + ": cannot set deflate");
  }
  H5Handle ds = detail::h5_dataset(
      H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!ds.valid()) throw InputError(where + ": cannot create dataset '" + name + "'");
  if (rows > 0) {
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          where + ": cannot write dataset '" + name + "'");
  }
  write_string_attr(ds.get(), "units", units, where + "/" + name);
}

void write_vec3(hid_t g,
                const char* name,
                const std::vector<Eigen::Vector3d>& v,
                const char* units,
                int level,
                const std::string& where) {
  write_dataset(g,
                name,
                H5T_IEEE_F64LE,
                H5T_NATIVE_DOUBLE,
                v.empty() ? nullptr : v.data()->data(),
                v.size(),
                3,
                units,
                level,
                where);
}

void write_doubles(hid_t g,
                   const char* name,
                   const std::vector<double>& v,
                   const char* units,
                   int level,
                   const std::string& where) {
  write_dataset(
      g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1, units, level, where);
}

// ---------------------------------------------------------------- reading

bool has_link(hid_t obj, const char* name) { return H5Lexists(obj, name, H5P_DEFAULT) > 0; }

std::optional<std::string> read_string_attr(hid_t obj, const char* name, const std::string& where) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  H5Handle attr = detail::h5_attribute(H5Aopen(obj, name, H5P_DEFAULT));
  H5Handle type = detail::h5_type(H5Aget_type(attr.get()));
  if (!attr.valid() || !type.valid() || H5Tget_class(type.get()) != H5T_STRING) {
    throw InputError(where + ": attribute '" + name + "' is not a string");
  }
  if (H5Tis_variable_str(type.get()) > 0) {
    H5Handle mem = detail::h5_type(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* s = nullptr;
    check(H5Aread(attr.get(), mem.get(), &s), where + ": cannot read attribute '" + name + "'");
    std::string out = s != nullptr ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string buf(size, '\0');
  check(H5Aread(attr.get(), type.get(), buf.data()),
        where + ": cannot read attribute '" + name + "'");
  buf.resize(std::min(buf.find('\0'), buf.size()));
  return buf;
}

// Numeric attribute of exactly `count` values, converted to the memory type.
template <class T>
bool read_attr(
    hid_t obj, const char* name, hid_t mem_type, T* out, hssize_t count, const std::string& where) {
  if (H5Aexists(obj, name) <= 0) return false;
  H5Handle attr = detail::h5_attribute(H5Aopen(obj, name, H5P_DEFAULT));
  H5Handle space = detail::h5_space(H5Aget_space(attr.get()));
  if (!attr.valid() || !space.valid() || H5Sget_simple_extent_npoints(space.get()) != count) {
    throw InputError(where + ": attribute '" + name + "' should hold " + std::to_string(count) +
                     " value(s)");
  }
  check(H5Aread(attr.get(), mem_type, out), where + ": cannot read attribute '" + name + "'");
  return true;
}

// Reads dataset `name` of shape (rows) or (rows, cols). rows < 0: take the dataset's.
template <class T>
bool read_dataset(hid_t group,
                  const char* name,
                  hid_t mem_type,
                  std::size_t cols,
                  std::int64_t& rows,
                  std::vector<T>& out,
                  const std::string& where) {
  if (!has_link(group, name)) return false;
  H5Handle ds = detail::h5_dataset(H5Dopen2(group, name, H5P_DEFAULT));
  H5Handle space = detail::h5_space(H5Dget_space(ds.get()));
  if (!ds.valid() || !space.valid()) throw InputError(where + "/" + name + ": cannot open dataset");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::array<hsize_t, 2> dims{0, 0};
  const int want_rank = cols == 1 ? 1 : 2;
  if (rank != want_rank || H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) != rank ||
      (cols > 1 && dims[1] != cols)) {
    throw InputError(where + "/" + name + ": expected shape (N" +
                     (cols > 1 ? " x " + std::to_string(cols) : std::string()) + ")");
  }
  const auto n = static_cast<std::int64_t>(dims[0]);
  if (rows >= 0 && n != rows) {
    throw InputError(where + "/" + name + ": has " + std::to_string(n) + " rows, expected " +
                     std::to_string(rows) + " (as many as 'id')");
  }
  rows = n;
  out.resize(static_cast<std::size_t>(n) * cols);
  if (n > 0) {
    check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          where + "/" + name + ": cannot read dataset");
  }
  return true;
}

bool read_vec3(hid_t group,
               const char* name,
               std::int64_t rows,
               std::vector<Eigen::Vector3d>& out,
               const std::string& where) {
  std::vector<double> flat;
  if (!read_dataset(group, name, H5T_NATIVE_DOUBLE, 3, rows, flat, where)) {
    out.clear();
    return false;
  }
  out.resize(static_cast<std::size_t>(rows));
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return true;
}

}  // namespace

// ================================================================ writer

struct Hdf5SnapshotWriter::Impl {
  Impl(const std::filesystem::path& path, Hdf5WriteOptions o)
      : target(path), out(path), options(o) {}
  std::filesystem::path target;
  AtomicOutput out;
  Hdf5WriteOptions options;
  H5Handle file;
  H5Handle snapshots;
  std::size_t count = 0;
  bool committed = false;
};

Hdf5SnapshotWriter::Hdf5SnapshotWriter(const std::filesystem::path& path,
                                       Hdf5WriteOptions options) {
  if (options.compression_level < 0 || options.compression_level > 9) {
    throw InputError(path.string() + ": HDF5 compression level must be 0..9, got " +
                     std::to_string(options.compression_level));
  }
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec)) {
    throw InputError(path.string() + ": folder '" + parent.string() + "' does not exist");
  }
  impl_ = std::make_unique<Impl>(path, options);
  detail::H5QuietErrors quiet;
  const std::string where = path.string();
  impl_->file = detail::h5_file(
      H5Fcreate(impl_->out.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!impl_->file.valid()) throw InputError(where + ": cannot create HDF5 file");
  const hid_t root = impl_->file.get();
  write_string_attr(root, "format", kFormat, where);
  const int version = kHdf5FormatVersion;
  write_attr(root, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version, 1, where);
  write_string_attr(root, "creator", options.creator + " (fingering " + kVersion + ")", where);
  write_string_attr(root,
                    "units",
                    "SI: position m, velocity m/s, radius m, mass kg, density kg/m^3, force N, "
                    "omega rad/s, time s",
                    where);
  impl_->snapshots =
      detail::h5_group(H5Gcreate2(root, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!impl_->snapshots.valid()) throw InputError(where + ": cannot create group /snapshots");
}

Hdf5SnapshotWriter::~Hdf5SnapshotWriter() {
  if (impl_ && !impl_->committed) {
    detail::H5QuietErrors quiet;
    impl_->snapshots.reset();
    impl_->file.reset();
    // AtomicOutput's destructor removes the temporary file.
  }
}

std::size_t Hdf5SnapshotWriter::count() const { return impl_->count; }

void Hdf5SnapshotWriter::write(const Snapshot& s, const Contacts* contacts) {
  if (impl_->committed) throw std::logic_error("Hdf5SnapshotWriter::write after commit");
  validate_snapshot(s);
  if (contacts != nullptr) validate_contacts(*contacts);
  detail::H5QuietErrors quiet;
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", impl_->count);
  const std::string where = impl_->target.string() + ":/snapshots/" + name;
  H5Handle g = detail::h5_group(
      H5Gcreate2(impl_->snapshots.get(), name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) throw InputError(where + ": cannot create group");
  const hid_t gid = g.get();
  const int level = impl_->options.compression_level;

  write_attr(gid, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &s.step, 1, where);
  write_attr(gid, "time_s", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &s.time_s, 1, where);
  const std::uint8_t known = s.time_known ? 1 : 0;
  write_attr(gid, "time_known", H5T_STD_U8LE, H5T_NATIVE_UINT8, &known, 1, where);
  write_attr(gid, "box_lo_m", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, s.box.lo.data(), 3, where);
  write_attr(gid, "box_hi_m", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, s.box.hi.data(), 3, where);
  const std::array<std::uint8_t, 3> periodic = {
      s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]};
  write_attr(gid, "box_periodic", H5T_STD_U8LE, H5T_NATIVE_UINT8, periodic.data(), 3, where);
  write_string_attr(gid, "origin", s.source, where);

  write_dataset(
      gid, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, s.id.data(), s.id.size(), 1, "1", level, where);
  if (s.has_type()) {
    write_dataset(gid,
                  "type",
                  H5T_STD_I32LE,
                  H5T_NATIVE_INT,
                  s.type.data(),
                  s.type.size(),
                  1,
                  "1",
                  level,
                  where);
  }
  write_vec3(gid, "position", s.position_m, "m", level, where);
  if (s.has_velocity()) write_vec3(gid, "velocity", s.velocity_m_per_s, "m/s", level, where);
  if (s.has_radius()) write_doubles(gid, "radius", s.radius_m, "m", level, where);
  if (s.has_mass()) write_doubles(gid, "mass", s.mass_kg, "kg", level, where);
  if (s.has_density()) write_doubles(gid, "density", s.density_kg_per_m3, "kg/m^3", level, where);
  if (s.has_force()) write_vec3(gid, "force", s.force_n, "N", level, where);
  if (s.has_omega()) write_vec3(gid, "omega", s.omega_rad_per_s, "rad/s", level, where);

  if (contacts != nullptr) {
    const Contacts& c = *contacts;
    const std::string cw = where + "/contacts";
    H5Handle cg =
        detail::h5_group(H5Gcreate2(gid, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!cg.valid()) throw InputError(cw + ": cannot create group");
    const hid_t cid = cg.get();
    write_attr(cid, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &c.step, 1, cw);
    write_string_attr(cid, "origin", c.source, cw);
    const std::size_t m = c.size();
    write_dataset(
        cid, "id_i", H5T_STD_I64LE, H5T_NATIVE_INT64, c.id_i.data(), m, 1, "1", level, cw);
    write_dataset(
        cid, "id_j", H5T_STD_I64LE, H5T_NATIVE_INT64, c.id_j.data(), m, 1, "1", level, cw);
    write_vec3(cid, "force", c.force_on_i_n, "N", level, cw);
    if (c.contact_point_m.size() == m && m > 0)
      write_vec3(cid, "contact_point", c.contact_point_m, "m", level, cw);
    if (c.position_i_m.size() == m && m > 0)
      write_vec3(cid, "position_i", c.position_i_m, "m", level, cw);
    if (c.position_j_m.size() == m && m > 0)
      write_vec3(cid, "position_j", c.position_j_m, "m", level, cw);
    if (c.periodic.size() == m && m > 0) {
      write_dataset(
          cid, "periodic", H5T_STD_U8LE, H5T_NATIVE_UINT8, c.periodic.data(), m, 1, "1", level, cw);
    }
    if (c.wall_mesh_id.size() == m && m > 0) {
      write_dataset(cid,
                    "wall_mesh_id",
                    H5T_STD_I32LE,
                    H5T_NATIVE_INT,
                    c.wall_mesh_id.data(),
                    m,
                    1,
                    "1",
                    level,
                    cw);
    }
  }
  ++impl_->count;
}

void Hdf5SnapshotWriter::commit() {
  if (impl_->committed) return;
  detail::H5QuietErrors quiet;
  const std::string where = impl_->target.string();
  const auto count = static_cast<std::int64_t>(impl_->count);
  write_attr(
      impl_->file.get(), "snapshot_count", H5T_STD_I64LE, H5T_NATIVE_INT64, &count, 1, where);
  impl_->snapshots.reset();
  if (!impl_->file.reset()) throw InputError(where + ": cannot finish writing the HDF5 file");
  impl_->out.commit();
  impl_->committed = true;
}

void write_hdf5_snapshots(const std::filesystem::path& path,
                          const std::vector<Snapshot>& snapshots,
                          const std::vector<Contacts>* contacts,
                          const Hdf5WriteOptions& options) {
  if (contacts != nullptr && contacts->size() != snapshots.size()) {
    throw std::invalid_argument("write_hdf5_snapshots: one Contacts per snapshot expected");
  }
  Hdf5SnapshotWriter out(path, options);
  for (std::size_t k = 0; k < snapshots.size(); ++k) {
    out.write(snapshots[k], contacts != nullptr ? &(*contacts)[k] : nullptr);
  }
  out.commit();
}

// ================================================================ reader

struct Hdf5SnapshotReader::Impl {
  std::string path;
  H5Handle file;
  H5Handle snapshots;
  std::vector<std::string> names;
  std::size_t next = 0;

  std::string where(std::size_t index) const { return path + ":/snapshots/" + names.at(index); }
  H5Handle open(std::size_t index) const {
    if (index >= names.size()) {
      throw std::out_of_range("Hdf5SnapshotReader: snapshot " + std::to_string(index) + " of " +
                              std::to_string(names.size()));
    }
    H5Handle g = detail::h5_group(H5Gopen2(snapshots.get(), names[index].c_str(), H5P_DEFAULT));
    if (!g.valid()) throw InputError(where(index) + ": cannot open group");
    return g;
  }
};

Hdf5SnapshotReader::Hdf5SnapshotReader(const std::filesystem::path& path)
    : impl_(std::make_unique<Impl>()) {
  detail::H5QuietErrors quiet;
  impl_->path = path.string();
  const std::string& p = impl_->path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(p + ": no such file");
  if (H5Fis_hdf5(p.c_str()) <= 0) throw InputError(p + ": not an HDF5 file");
  impl_->file = detail::h5_file(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!impl_->file.valid()) throw InputError(p + ": cannot open HDF5 file");
  const hid_t root = impl_->file.get();
  const auto format = read_string_attr(root, "format", p);
  if (!format || *format != kFormat) {
    throw InputError(p + ": not a fingering particle file (root attribute 'format' should be '" +
                     kFormat + "')");
  }
  int version = 0;
  if (!read_attr(root, "format_version", H5T_NATIVE_INT, &version, 1, p)) {
    throw InputError(p + ": root attribute 'format_version' is missing");
  }
  if (version < 1 || version > kHdf5FormatVersion) {
    throw InputError(p + ": format_version " + std::to_string(version) +
                     " is not supported (this toolkit reads up to " +
                     std::to_string(kHdf5FormatVersion) + ")");
  }
  if (!has_link(root, "snapshots")) throw InputError(p + ": no group /snapshots");
  impl_->snapshots = detail::h5_group(H5Gopen2(root, "snapshots", H5P_DEFAULT));
  H5G_info_t info{};
  if (!impl_->snapshots.valid() || H5Gget_info(impl_->snapshots.get(), &info) < 0) {
    throw InputError(p + ": cannot open group /snapshots");
  }
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(
        impl_->snapshots.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) throw InputError(p + ": cannot list /snapshots");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(impl_->snapshots.get(),
                       ".",
                       H5_INDEX_NAME,
                       H5_ITER_INC,
                       k,
                       name.data(),
                       name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    impl_->names.push_back(name);
  }
  std::sort(impl_->names.begin(),
            impl_->names.end(),
            [](const std::string& a, const std::string& b) { return natural_less(a, b); });
}

Hdf5SnapshotReader::~Hdf5SnapshotReader() = default;
Hdf5SnapshotReader::Hdf5SnapshotReader(Hdf5SnapshotReader&&) noexcept = default;
Hdf5SnapshotReader& Hdf5SnapshotReader::operator=(Hdf5SnapshotReader&&) noexcept = default;

std::size_t Hdf5SnapshotReader::size() const { return impl_->names.size(); }

Snapshot Hdf5SnapshotReader::read(std::size_t index) const {
  detail::H5QuietErrors quiet;
  H5Handle g = impl_->open(index);
  const hid_t gid = g.get();
  const std::string where = impl_->where(index);
  Snapshot s;
  s.source = where;
  if (!read_attr(gid, "step", H5T_NATIVE_INT64, &s.step, 1, where)) {
    throw InputError(where + ": attribute 'step' is missing");
  }
  if (!read_attr(gid, "time_s", H5T_NATIVE_DOUBLE, &s.time_s, 1, where)) {
    throw InputError(where + ": attribute 'time_s' is missing");
  }
  std::uint8_t known = 1;
  read_attr(gid, "time_known", H5T_NATIVE_UINT8, &known, 1, where);
  s.time_known = known != 0;
  if (!read_attr(gid, "box_lo_m", H5T_NATIVE_DOUBLE, s.box.lo.data(), 3, where) ||
      !read_attr(gid, "box_hi_m", H5T_NATIVE_DOUBLE, s.box.hi.data(), 3, where)) {
    throw InputError(where + ": attributes 'box_lo_m' and 'box_hi_m' are required");
  }
  std::array<std::uint8_t, 3> periodic{0, 0, 0};
  read_attr(gid, "box_periodic", H5T_NATIVE_UINT8, periodic.data(), 3, where);
  for (std::size_t a = 0; a < 3; ++a) s.box.periodic[a] = periodic[a] != 0;

  std::int64_t n = -1;
  if (!read_dataset(gid, "id", H5T_NATIVE_INT64, 1, n, s.id, where)) {
    throw InputError(where + ": dataset 'id' is missing");
  }
  s.columns = {"id"};
  if (read_dataset(gid, "type", H5T_NATIVE_INT, 1, n, s.type, where)) s.columns.push_back("type");
  if (!read_vec3(gid, "position", n, s.position_m, where)) {
    throw InputError(where + ": dataset 'position' is missing");
  }
  s.columns.insert(s.columns.end(), {"x", "y", "z"});
  if (read_vec3(gid, "velocity", n, s.velocity_m_per_s, where))
    s.columns.insert(s.columns.end(), {"vx", "vy", "vz"});
  if (read_dataset(gid, "radius", H5T_NATIVE_DOUBLE, 1, n, s.radius_m, where))
    s.columns.push_back("radius");
  if (read_dataset(gid, "mass", H5T_NATIVE_DOUBLE, 1, n, s.mass_kg, where))
    s.columns.push_back("mass");
  if (read_dataset(gid, "density", H5T_NATIVE_DOUBLE, 1, n, s.density_kg_per_m3, where))
    s.columns.push_back("density");
  if (read_vec3(gid, "force", n, s.force_n, where))
    s.columns.insert(s.columns.end(), {"fx", "fy", "fz"});
  if (read_vec3(gid, "omega", n, s.omega_rad_per_s, where)) {
    s.columns.insert(s.columns.end(), {"omegax", "omegay", "omegaz"});
  }
  validate_snapshot(s);
  return s;
}

bool Hdf5SnapshotReader::has_contacts(std::size_t index) const {
  detail::H5QuietErrors quiet;
  H5Handle g = impl_->open(index);
  return has_link(g.get(), "contacts");
}

bool Hdf5SnapshotReader::read_contacts(std::size_t index, Contacts& c) const {
  detail::H5QuietErrors quiet;
  c = Contacts{};
  H5Handle g = impl_->open(index);
  if (!has_link(g.get(), "contacts")) return false;
  const std::string where = impl_->where(index) + "/contacts";
  H5Handle cg = detail::h5_group(H5Gopen2(g.get(), "contacts", H5P_DEFAULT));
  if (!cg.valid()) throw InputError(where + ": cannot open group");
  const hid_t cid = cg.get();
  c.source = where;
  c.path = impl_->path;
  if (!read_attr(cid, "step", H5T_NATIVE_INT64, &c.step, 1, where)) {
    throw InputError(where + ": attribute 'step' is missing");
  }
  // The box is the snapshot's.
  read_attr(g.get(), "box_lo_m", H5T_NATIVE_DOUBLE, c.box.lo.data(), 3, where);
  read_attr(g.get(), "box_hi_m", H5T_NATIVE_DOUBLE, c.box.hi.data(), 3, where);
  std::array<std::uint8_t, 3> periodic{0, 0, 0};
  read_attr(g.get(), "box_periodic", H5T_NATIVE_UINT8, periodic.data(), 3, where);
  for (std::size_t a = 0; a < 3; ++a) c.box.periodic[a] = periodic[a] != 0;
  std::int64_t m = -1;
  if (!read_dataset(cid, "id_i", H5T_NATIVE_INT64, 1, m, c.id_i, where) ||
      !read_dataset(cid, "id_j", H5T_NATIVE_INT64, 1, m, c.id_j, where) ||
      !read_vec3(cid, "force", m, c.force_on_i_n, where)) {
    throw InputError(where + ": datasets 'id_i', 'id_j' and 'force' are required");
  }
  read_vec3(cid, "contact_point", m, c.contact_point_m, where);
  read_vec3(cid, "position_i", m, c.position_i_m, where);
  read_vec3(cid, "position_j", m, c.position_j_m, where);
  read_dataset(cid, "periodic", H5T_NATIVE_UINT8, 1, m, c.periodic, where);
  read_dataset(cid, "wall_mesh_id", H5T_NATIVE_INT, 1, m, c.wall_mesh_id, where);
  validate_contacts(c);
  return true;
}

bool Hdf5SnapshotReader::next(Snapshot& out, Contacts* contacts) {
  if (impl_->next >= impl_->names.size()) return false;
  out = read(impl_->next);
  if (contacts != nullptr) read_contacts(impl_->next, *contacts);
  ++impl_->next;
  return true;
}

}  // namespace fingering::particles
