// The toolkit's HDF5 snapshot files: the writer (layout in hdf5_snapshots.hpp; the reader is
// hdf5_reader.cpp).
#include <algorithm>
#include <array>
#include <optional>

#include "fingering/core/error.hpp"
#include "fingering/core/version.hpp"
#include "fingering/h5/h5.hpp"
#include "fingering/particles/checks.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "hdf5_layout.hpp"

namespace fingering::particles {
namespace {

using detail::kFormat;
namespace L = detail::layout;
using h5::Object;

// ---------------------------------------------------------------- writing

void write_string_attr(const Object& o, const char* name, const std::string& value) {
  o.write_string_attr(name, value, Object::StringKind::kAsciiFixed);
}

template <class T>
void write_attr(const Object& o,
                const char* name,
                hid_t file_type,
                hid_t mem_type,
                const T* values,
                hsize_t count) {
  o.write_attr(name, file_type, mem_type, values, count);
}

// rows x cols dataset (cols == 1: one-dimensional), with its "units" attribute.
void write_dataset(const Object& group,
                   const char* name,
                   hid_t file_type,
                   hid_t mem_type,
                   const void* data,
                   std::size_t rows,
                   std::size_t cols,
                   const char* units,
                   int level) {
  std::vector<hsize_t> dims = {static_cast<hsize_t>(rows)};
  if (cols != 1) dims.push_back(static_cast<hsize_t>(cols));
  Object::Storage storage;
  if (rows > 0 && level > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    storage.chunk = dims;
    storage.chunk[0] = std::min<hsize_t>(dims[0], 65536);
    storage.shuffle = true;
    storage.deflate = level;
  }
  const Object ds = group.write_dataset(name, file_type, mem_type, data, dims, storage);
  write_string_attr(ds, L::kUnitsAttr, units);
}

void write_vec3(const Object& g,
                const char* name,
                const std::vector<Eigen::Vector3d>& v,
                const char* units,
                int level) {
  write_dataset(g,
                name,
                H5T_IEEE_F64LE,
                H5T_NATIVE_DOUBLE,
                v.empty() ? nullptr : v.data()->data(),
                v.size(),
                3,
                units,
                level);
}

void write_doubles(
    const Object& g, const char* name, const std::vector<double>& v, const char* units, int level) {
  write_dataset(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1, units, level);
}

}  // namespace

// ================================================================ writer

struct Hdf5SnapshotWriter::Impl {
  Impl(const std::filesystem::path& path, Hdf5WriteOptions o)
      : file(path, o.in_memory ? h5::FileStorage::kMemory : h5::FileStorage::kDisk), options(o) {}
  h5::OutputFile file;  // in memory until commit unless options.in_memory is false (lib/h5: why)
  Hdf5WriteOptions options;
  std::optional<Object> root;
  std::optional<Object> snapshots;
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
  const Object& root = impl_->root.emplace(impl_->file.root());
  write_string_attr(root, L::kFormatAttr, kFormat);
  const int version = kHdf5FormatVersion;
  write_attr(root, L::kFormatVersionAttr, H5T_STD_I32LE, H5T_NATIVE_INT, &version, 1);
  write_string_attr(root, L::kCreatorAttr, options.creator + " (fingering " + kVersion + ")");
  write_string_attr(root,
                    L::kUnitsAttr,
                    "SI: position m, velocity m/s, radius m, mass kg, density kg/m^3, force N, "
                    "omega rad/s, time s");
  impl_->snapshots.emplace(root.create_group(L::kSnapshots));
}

// Without commit, Impl's members close every handle (in memory) and then remove the temporary
// file, in that order.
Hdf5SnapshotWriter::~Hdf5SnapshotWriter() = default;

std::size_t Hdf5SnapshotWriter::count() const { return impl_->count; }

void Hdf5SnapshotWriter::write(const Snapshot& s, const Contacts* contacts, const GasFields* gas) {
  if (impl_->committed) throw std::logic_error("Hdf5SnapshotWriter::write after commit");
  validate_snapshot(s);
  if (contacts != nullptr) validate_contacts(*contacts);
  if (gas != nullptr) {
    const std::size_t cells = std::size_t(std::max(gas->cells[0], 0)) *
                              std::size_t(std::max(gas->cells[1], 0)) *
                              std::size_t(std::max(gas->cells[2], 0));
    if (cells == 0 || gas->void_fraction.size() != cells || gas->pressure_pa.size() != cells ||
        gas->velocity_m_per_s.size() != cells)
      throw InputError(s.source + ": gas fields do not match their grid");
  }
  const Object g = impl_->snapshots->create_group(L::snapshot_name(impl_->count));
  const int level = impl_->options.compression_level;

  write_attr(g, L::kStepAttr, H5T_STD_I64LE, H5T_NATIVE_INT64, &s.step, 1);
  write_attr(g, L::kTimeAttr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &s.time_s, 1);
  const std::uint8_t known = s.time_known ? 1 : 0;
  write_attr(g, L::kTimeKnownAttr, H5T_STD_U8LE, H5T_NATIVE_UINT8, &known, 1);
  write_attr(g, L::kBoxLoAttr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, s.box.lo.data(), 3);
  write_attr(g, L::kBoxHiAttr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, s.box.hi.data(), 3);
  const std::array<std::uint8_t, 3> periodic = {
      s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]};
  write_attr(g, L::kBoxPeriodicAttr, H5T_STD_U8LE, H5T_NATIVE_UINT8, periodic.data(), 3);
  write_string_attr(g, L::kOriginAttr, s.source);

  write_dataset(
      g, L::kId, H5T_STD_I64LE, H5T_NATIVE_INT64, s.id.data(), s.id.size(), 1, "1", level);
  if (s.has_type()) {
    write_dataset(
        g, L::kType, H5T_STD_I32LE, H5T_NATIVE_INT, s.type.data(), s.type.size(), 1, "1", level);
  }
  write_vec3(g, L::kPosition, s.position_m, "m", level);
  if (s.has_velocity()) write_vec3(g, L::kVelocity, s.velocity_m_per_s, "m/s", level);
  if (s.has_radius()) write_doubles(g, L::kRadius, s.radius_m, "m", level);
  if (s.has_mass()) write_doubles(g, L::kMass, s.mass_kg, "kg", level);
  if (s.has_density()) write_doubles(g, L::kDensity, s.density_kg_per_m3, "kg/m^3", level);
  if (s.has_force()) write_vec3(g, L::kForce, s.force_n, "N", level);
  if (s.has_omega()) write_vec3(g, L::kOmega, s.omega_rad_per_s, "rad/s", level);

  if (contacts != nullptr) {
    const Contacts& c = *contacts;
    const Object cg = g.create_group(L::kContacts);
    write_attr(cg, L::kStepAttr, H5T_STD_I64LE, H5T_NATIVE_INT64, &c.step, 1);
    write_string_attr(cg, L::kOriginAttr, c.source);
    const std::size_t m = c.size();
    write_dataset(cg, L::kIdI, H5T_STD_I64LE, H5T_NATIVE_INT64, c.id_i.data(), m, 1, "1", level);
    write_dataset(cg, L::kIdJ, H5T_STD_I64LE, H5T_NATIVE_INT64, c.id_j.data(), m, 1, "1", level);
    write_vec3(cg, L::kContactForce, c.force_on_i_n, "N", level);
    if (c.contact_point_m.size() == m && m > 0)
      write_vec3(cg, L::kContactPoint, c.contact_point_m, "m", level);
    if (c.position_i_m.size() == m && m > 0)
      write_vec3(cg, L::kPositionI, c.position_i_m, "m", level);
    if (c.position_j_m.size() == m && m > 0)
      write_vec3(cg, L::kPositionJ, c.position_j_m, "m", level);
    if (c.periodic.size() == m && m > 0) {
      write_dataset(
          cg, L::kPeriodic, H5T_STD_U8LE, H5T_NATIVE_UINT8, c.periodic.data(), m, 1, "1", level);
    }
    if (c.wall_mesh_id.size() == m && m > 0) {
      write_dataset(cg,
                    L::kWallMeshId,
                    H5T_STD_I32LE,
                    H5T_NATIVE_INT,
                    c.wall_mesh_id.data(),
                    m,
                    1,
                    "1",
                    level);
    }
  }
  if (gas != nullptr) {
    const Object gg = g.create_group(L::kGas);
    write_attr(gg, L::kCellsAttr, H5T_STD_I32LE, H5T_NATIVE_INT, gas->cells.data(), 3);
    write_attr(gg, L::kGridOriginAttr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, gas->origin_m.data(), 3);
    write_attr(gg, L::kSpacingAttr, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, gas->spacing_m.data(), 3);
    // (nz, ny, nx): C order of the flat index i + nx (j + ny k), as XDMF's 3DCoRectMesh wants.
    std::vector<hsize_t> dims = {
        hsize_t(gas->cells[2]), hsize_t(gas->cells[1]), hsize_t(gas->cells[0])};
    auto put = [&](const char* dataset,
                   const double* data,
                   const std::vector<hsize_t>& d,
                   const char* units) {
      const Object ds = gg.write_dataset(dataset, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, d);
      write_string_attr(ds, L::kUnitsAttr, units);
    };
    put(L::kVoidFraction, gas->void_fraction.data(), dims, "1");
    put(L::kPressure, gas->pressure_pa.data(), dims, "Pa");
    std::vector<hsize_t> dims3 = dims;
    dims3.push_back(3);
    put(L::kGasVelocity, gas->velocity_m_per_s.data()->data(), dims3, "m/s");
  }
  ++impl_->count;
}

void Hdf5SnapshotWriter::commit() {
  if (impl_->committed) return;
  const auto count = static_cast<std::int64_t>(impl_->count);
  write_attr(*impl_->root, L::kSnapshotCountAttr, H5T_STD_I64LE, H5T_NATIVE_INT64, &count, 1);
  impl_->snapshots.reset();
  impl_->root.reset();
  impl_->file.commit();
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

}  // namespace fingering::particles
