#include "fingering/results/h5.hpp"

#include <hdf5.h>

#include "fingering/core/error.hpp"

namespace fingering::results {
namespace {

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw InputError("HDF5: cannot " + what);
  return id;
}

void check_status(herr_t s, const std::string& what) {
  if (s < 0) throw InputError("HDF5: cannot " + what);
}

H5Id scalar_space() { return H5Id(check(H5Screate(H5S_SCALAR), "make a dataspace"), H5Id::Kind::Dataspace); }

void write_string_attr(hid_t obj, const std::string& name, const std::string& value) {
  // Variable-length UTF-8, so h5py reads it as str (fixed-length strings come back as bytes).
  H5Id type(check(H5Tcopy(H5T_C_S1), "copy a string type"), H5Id::Kind::Datatype);
  check_status(H5Tset_size(type.get(), H5T_VARIABLE), "make a variable string type");
  check_status(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set UTF-8");
  H5Id space = scalar_space();
  H5Id a(check(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
               "create attribute " + name),
         H5Id::Kind::Attribute);
  const char* ptr = value.c_str();
  check_status(H5Awrite(a.get(), type.get(), &ptr), "write attribute " + name);
}

}  // namespace

H5Id& H5Id::operator=(H5Id&& o) noexcept {
  if (this != &o) {
    this->~H5Id();
    id_ = o.id_;
    kind_ = o.kind_;
    o.id_ = -1;
  }
  return *this;
}

H5Id::~H5Id() {
  if (id_ < 0) return;
  const auto id = static_cast<hid_t>(id_);
  switch (kind_) {
    case Kind::File:
      H5Fclose(id);
      break;
    case Kind::Group:
      H5Gclose(id);
      break;
    case Kind::Dataset:
      H5Dclose(id);
      break;
    case Kind::Dataspace:
      H5Sclose(id);
      break;
    case Kind::Attribute:
      H5Aclose(id);
      break;
    case Kind::Datatype:
      H5Tclose(id);
      break;
    case Kind::PropertyList:
      H5Pclose(id);
      break;
  }
  id_ = -1;
}

Group Group::group(const std::string& name) const {
  const std::string p = path_ == "/" ? "/" + name : path_ + "/" + name;
  H5Id g(check(H5Gcreate2(static_cast<hid_t>(id_.get()), name.c_str(), H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT),
               "create group " + p),
         H5Id::Kind::Group);
  return Group(std::move(g), p);
}

void Group::describe(std::int64_t dataset, const std::string& units,
                     const std::string& description) const {
  if (!units.empty()) write_string_attr(static_cast<hid_t>(dataset), "units", units);
  if (!description.empty()) {
    write_string_attr(static_cast<hid_t>(dataset), "description", description);
  }
}

void Group::write(const std::string& name, std::span<const double> values,
                  const std::string& units, const std::string& description) const {
  write(name, values, values.size(), 1, units, description);
}

void Group::write(const std::string& name, std::span<const double> values, std::size_t rows,
                  std::size_t cols, const std::string& units,
                  const std::string& description) const {
  if (cols == 1) {
    write_array(name, values, std::vector<std::size_t>{rows}, units, description);
  } else {
    write_array(name, values, std::vector<std::size_t>{rows, cols}, units, description);
  }
}

void Group::write_array(const std::string& name, std::span<const double> values,
                  const std::vector<std::size_t>& dims, const std::string& units,
                  const std::string& description) const {
  std::size_t count = 1;
  std::vector<hsize_t> hd;
  for (auto d : dims) {
    count *= d;
    hd.push_back(d);
  }
  FINGERING_ASSERT(values.size() == count, "dataset shape");
  H5Id space(check(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr),
                   "make a dataspace"),
             H5Id::Kind::Dataspace);
  H5Id ds(check(H5Dcreate2(static_cast<hid_t>(id_.get()), name.c_str(), H5T_IEEE_F64LE,
                           space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "create dataset " + path_ + "/" + name),
          H5Id::Kind::Dataset);
  if (!values.empty()) {
    check_status(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                          values.data()),
                 "write dataset " + name);
  }
  describe(ds.get(), units, description);
}

void Group::write(const std::string& name, std::span<const std::int64_t> values,
                  const std::string& description) const {
  const hsize_t dims[1] = {values.size()};
  H5Id space(check(H5Screate_simple(1, dims, nullptr), "make a dataspace"), H5Id::Kind::Dataspace);
  H5Id ds(check(H5Dcreate2(static_cast<hid_t>(id_.get()), name.c_str(), H5T_STD_I64LE,
                           space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "create dataset " + path_ + "/" + name),
          H5Id::Kind::Dataset);
  if (!values.empty()) {
    check_status(H5Dwrite(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                          values.data()),
                 "write dataset " + name);
  }
  describe(ds.get(), "", description);
}

void Group::write(const std::string& name, std::span<const std::uint8_t> values, std::size_t rows,
                  std::size_t cols, const std::string& description) const {
  write_array(name, values, std::vector<std::size_t>{rows, cols}, description);
}

void Group::write_array(const std::string& name, std::span<const std::uint8_t> values,
                  const std::vector<std::size_t>& dims, const std::string& description) const {
  std::size_t count = 1;
  std::vector<hsize_t> hd, chunk;
  for (auto d : dims) {
    count *= d;
    hd.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  FINGERING_ASSERT(values.size() == count, "dataset shape");
  H5Id space(check(H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr),
                   "make a dataspace"),
             H5Id::Kind::Dataspace);
  // Chunked and deflated: masks, flags and images compress well. One chunk per leading index.
  H5Id plist(check(H5Pcreate(H5P_DATASET_CREATE), "make a property list"),
             H5Id::Kind::PropertyList);
  if (count > 0) {
    chunk[0] = std::min<hsize_t>(hd[0], hd.size() > 2 ? 1 : 64);
    H5Pset_chunk(plist.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(plist.get(), 4);
  }
  H5Id ds(check(H5Dcreate2(static_cast<hid_t>(id_.get()), name.c_str(), H5T_STD_U8LE,
                           space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
                "create dataset " + path_ + "/" + name),
          H5Id::Kind::Dataset);
  if (!values.empty()) {
    check_status(H5Dwrite(ds.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                          values.data()),
                 "write dataset " + name);
  }
  describe(ds.get(), "", description);
}

void Group::write_strings(const std::string& name, const std::vector<std::string>& values,
                          const std::string& description) const {
  // Variable-length UTF-8 strings: h5py reads them as str.
  H5Id type(check(H5Tcopy(H5T_C_S1), "copy a string type"), H5Id::Kind::Datatype);
  check_status(H5Tset_size(type.get(), H5T_VARIABLE), "make a variable string type");
  check_status(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set UTF-8");
  const hsize_t dims[1] = {values.size()};
  H5Id space(check(H5Screate_simple(1, dims, nullptr), "make a dataspace"), H5Id::Kind::Dataspace);
  H5Id ds(check(H5Dcreate2(static_cast<hid_t>(id_.get()), name.c_str(), type.get(), space.get(),
                           H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "create dataset " + path_ + "/" + name),
          H5Id::Kind::Dataset);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (!ptrs.empty()) {
    check_status(H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()),
                 "write dataset " + name);
  }
  describe(ds.get(), "", description);
}

void Group::attr(const std::string& name, const std::string& value) const {
  write_string_attr(static_cast<hid_t>(id_.get()), name, value);
}

void Group::attr(const std::string& name, double value) const {
  H5Id space = scalar_space();
  H5Id a(check(H5Acreate2(static_cast<hid_t>(id_.get()), name.c_str(), H5T_IEEE_F64LE,
                          space.get(), H5P_DEFAULT, H5P_DEFAULT),
               "create attribute " + name),
         H5Id::Kind::Attribute);
  check_status(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void Group::attr(const std::string& name, std::int64_t value) const {
  H5Id space = scalar_space();
  H5Id a(check(H5Acreate2(static_cast<hid_t>(id_.get()), name.c_str(), H5T_STD_I64LE,
                          space.get(), H5P_DEFAULT, H5P_DEFAULT),
               "create attribute " + name),
         H5Id::Kind::Attribute);
  check_status(H5Awrite(a.get(), H5T_NATIVE_INT64, &value), "write attribute " + name);
}

H5Writer::H5Writer(const std::filesystem::path& target) : out_(target) {
  file_ = H5Id(check(H5Fcreate(out_.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                     "create " + target.string()),
               H5Id::Kind::File);
}

Group H5Writer::root() const {
  return Group(H5Id(check(H5Gopen2(static_cast<hid_t>(file_.get()), "/", H5P_DEFAULT),
                          "open the root group"),
                    H5Id::Kind::Group),
               "/");
}

void H5Writer::commit() {
  check_status(H5Fflush(static_cast<hid_t>(file_.get()), H5F_SCOPE_GLOBAL), "flush the file");
  file_ = H5Id();
  out_.commit();
}

}  // namespace fingering::results
