#include "fingering/h5/h5.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "fingering/core/error.hpp"

namespace fingering::h5 {
namespace {

struct StackInfo {
  int os_errno = 0;       // from an "errno = N" in any entry's description
  std::string innermost;  // description of the deepest entry
  hid_t innermost_major = H5I_INVALID_HID;
  bool any = false;
};

extern "C" herr_t collect(unsigned n, const H5E_error2_t* e, void* data) {
  auto* info = static_cast<StackInfo*>(data);
  info->any = true;
  const char* desc = e->desc != nullptr ? e->desc : "";
  if (n == 0) {
    info->innermost = desc;
    info->innermost_major = e->maj_num;
  }
  // The POSIX drivers (sec2 open/read/write/truncate) put "errno = N, error message = '...'"
  // into their descriptions; that is the OS error the user needs.
  if (info->os_errno == 0) {
    if (const char* p = std::strstr(desc, "errno = "); p != nullptr) {
      info->os_errno = std::atoi(p + 8);
    }
  }
  return 0;
}

std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string reason_from_stack(int saved_errno) {
  StackInfo info;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect, &info);
  H5Eclear2(H5E_DEFAULT);
  if (info.os_errno != 0) return std::strerror(info.os_errno);
  // An I/O error whose description lost errno: the errno HDF5 left is the best account.
  if (info.innermost_major == H5E_IO && saved_errno != 0) return std::strerror(saved_errno);
  if (!info.any) return saved_errno != 0 ? std::strerror(saved_errno) : "";
  return "HDF5: " + one_line(info.innermost);
}

Handle checked(hid_t id,
               Handle::Closer close,
               const Object& o,
               const std::string& what,
               const std::string& name) {
  if (id < 0) o.fail(what, name);
  return Handle(id, close);
}

}  // namespace

void init() {
  thread_local bool done = false;
  if (done) return;
  H5open();
  // We turn failures into our own one-line messages (stack_reason); HDF5 must not print.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  done = true;
}

std::string stack_reason() { return reason_from_stack(errno); }

void fail(const std::string& file, const std::string& what) {
  const int saved = errno;
  const std::string reason = reason_from_stack(saved);
  throw InputError(file + ": cannot " + what + (reason.empty() ? "" : " (" + reason + ")"));
}

bool Handle::reset() noexcept {
  bool ok = true;
  if (id_ >= 0 && close_ != nullptr) ok = close_(id_) >= 0;
  // A failed close is reported by the return value; left on the error stack, it would become
  // the reason of the next, unrelated message.
  if (!ok) H5Eclear2(H5E_DEFAULT);
  id_ = H5I_INVALID_HID;
  return ok;
}

// ---------------------------------------------------------------- Object

std::string Object::child(const std::string& name) const {
  return path_ == "/" ? "/" + name : path_ + "/" + name;
}

void Object::fail(const std::string& what, const std::string& name) const {
  h5::fail(*file_, what + " " + (name.empty() ? path_ : child(name)));
}

Object Object::create_group(const std::string& name) const {
  init();
  Handle g = checked(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Gclose,
                     *this,
                     "create group",
                     name);
  return Object(std::move(g), file_, child(name));
}

Object Object::write_dataset(const std::string& name,
                             hid_t file_type,
                             hid_t mem_type,
                             const void* data,
                             const std::vector<hsize_t>& dims,
                             const Storage& storage) const {
  init();
  hsize_t count = 1;
  for (auto d : dims) count *= d;
  Handle space = checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                         H5Sclose,
                         *this,
                         "make the dataspace of",
                         name);
  Handle dcpl = checked(
      H5Pcreate(H5P_DATASET_CREATE), H5Pclose, *this, "make the creation properties of", name);
  if (!storage.chunk.empty()) {
    if (H5Pset_chunk(dcpl.get(), static_cast<int>(storage.chunk.size()), storage.chunk.data()) <
            0 ||
        (storage.shuffle && H5Pset_shuffle(dcpl.get()) < 0) ||
        (storage.deflate > 0 &&
         H5Pset_deflate(dcpl.get(), static_cast<unsigned>(storage.deflate)) < 0)) {
      fail("set chunks and compression of", name);
    }
  }
  Handle ds = checked(
      H5Dcreate2(id(), name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose,
      *this,
      "create dataset",
      name);
  if (count > 0 && H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail("write dataset", name);
  }
  return Object(std::move(ds), file_, child(name));
}

namespace {
Handle utf8_string_type(const Object& o, const std::string& name) {
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, o, "make the string type of", name);
  if (H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    o.fail("make the string type of", name);
  }
  return type;
}
}  // namespace

Object Object::write_strings(const std::string& name,
                             const std::vector<std::string>& values) const {
  init();
  Handle type = utf8_string_type(*this, name);
  const hsize_t dims[1] = {values.size()};
  Handle space =
      checked(H5Screate_simple(1, dims, nullptr), H5Sclose, *this, "make the dataspace of", name);
  Handle ds = checked(
      H5Dcreate2(
          id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose,
      *this,
      "create dataset",
      name);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (!ptrs.empty() &&
      H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0) {
    fail("write dataset", name);
  }
  return Object(std::move(ds), file_, child(name));
}

void Object::write_string_attr(const std::string& name,
                               const std::string& value,
                               StringKind kind) const {
  init();
  const std::string what = "write attribute '" + name + "' of";
  Handle type;
  if (kind == StringKind::kUtf8Variable) {
    // Variable-length UTF-8, so h5py reads it as str (fixed-length strings come back as bytes).
    type = utf8_string_type(*this, "");
  } else {
    type = checked(H5Tcopy(H5T_C_S1), H5Tclose, *this, what, "");
    if (H5Tset_size(type.get(), value.size() + 1) < 0 ||
        H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0) {
      fail(what);
    }
  }
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, *this, what, "");
  Handle a =
      checked(H5Acreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose,
              *this,
              what,
              "");
  const char* ptr = value.c_str();
  const herr_t s = kind == StringKind::kUtf8Variable ? H5Awrite(a.get(), type.get(), &ptr)
                                                     : H5Awrite(a.get(), type.get(), ptr);
  if (s < 0) fail(what);
}

void Object::write_attr(const std::string& name,
                        hid_t file_type,
                        hid_t mem_type,
                        const void* data,
                        hsize_t count) const {
  init();
  const std::string what = "write attribute '" + name + "' of";
  Handle space = checked(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr),
                         H5Sclose,
                         *this,
                         what,
                         "");
  Handle a =
      checked(H5Acreate2(id(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose,
              *this,
              what,
              "");
  if (H5Awrite(a.get(), mem_type, data) < 0) fail(what);
}

// ---------------------------------------------------------------- reading

bool Object::has(const std::string& name) const {
  init();
  const htri_t r = H5Lexists(id(), name.c_str(), H5P_DEFAULT);
  if (r < 0) fail("look up", name);
  return r > 0;
}

bool Object::has_attr(const std::string& name) const {
  init();
  const htri_t r = H5Aexists(id(), name.c_str());
  if (r < 0) fail("look up attribute '" + name + "' of");
  return r > 0;
}

Object Object::open_group(const std::string& name) const {
  init();
  Handle g =
      checked(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose, *this, "open group", name);
  return Object(std::move(g), file_, child(name));
}

Object Object::open_dataset(const std::string& name) const {
  init();
  Handle d =
      checked(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose, *this, "open dataset", name);
  return Object(std::move(d), file_, child(name));
}

std::vector<std::string> Object::link_names() const {
  init();
  H5G_info_t info{};
  if (H5Gget_info(id(), &info) < 0) fail("list group");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail("list group");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(
            id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT) < 0) {
      fail("list group");
    }
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  return names;
}

std::optional<std::string> Object::read_string_attr(const std::string& name) const {
  if (!has_attr(name)) return std::nullopt;
  const std::string what = "read attribute '" + name + "' of";
  Handle attr = checked(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose, *this, what, "");
  Handle type = checked(H5Aget_type(attr.get()), H5Tclose, *this, what, "");
  if (H5Tget_class(type.get()) != H5T_STRING) {
    throw InputError(file() + ":" + path_ + ": attribute '" + name + "' is not a string");
  }
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem = checked(H5Tcopy(H5T_C_S1), H5Tclose, *this, what, "");
    // Same character set as stored (h5py writes UTF-8): HDF5 converts no ASCII <-> UTF-8.
    if (H5Tset_size(mem.get(), H5T_VARIABLE) < 0 ||
        H5Tset_cset(mem.get(), H5Tget_cset(type.get())) < 0) {
      fail(what);
    }
    char* s = nullptr;
    if (H5Aread(attr.get(), mem.get(), &s) < 0) fail(what);
    std::string out = s != nullptr ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string buf(size, '\0');
  if (H5Aread(attr.get(), type.get(), buf.data()) < 0) fail(what);
  buf.resize(std::min(buf.find('\0'), buf.size()));
  return buf;
}

hssize_t Object::attr_points(const std::string& name) const {
  init();
  const std::string what = "read attribute '" + name + "' of";
  Handle attr = checked(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose, *this, what, "");
  Handle space = checked(H5Aget_space(attr.get()), H5Sclose, *this, what, "");
  return H5Sget_simple_extent_npoints(space.get());
}

void Object::read_attr(const std::string& name, hid_t mem_type, void* out) const {
  init();
  const std::string what = "read attribute '" + name + "' of";
  Handle attr = checked(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose, *this, what, "");
  if (H5Aread(attr.get(), mem_type, out) < 0) fail(what);
}

std::vector<hsize_t> Object::dims() const {
  init();
  Handle space = checked(H5Dget_space(id()), H5Sclose, *this, "read the shape of", "");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("read the shape of");
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), d.data(), nullptr) != rank) {
    fail("read the shape of");
  }
  return d;
}

void Object::read(hid_t mem_type, void* out) const {
  init();
  if (H5Dread(id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) fail("read dataset");
}

// ---------------------------------------------------------------- files

OutputFile::OutputFile(const std::filesystem::path& target, FileStorage storage)
    : out_(target), name_(std::make_shared<const std::string>(target.string())), storage_(storage) {
  init();
  out_.create();  // an unwritable folder is reported now, in our words, not at commit
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid()) h5::fail(*name_, "set up HDF5 file access");
  // In memory (core driver, no backing store) unless asked otherwise: see the header for why.
  if (storage_ == FileStorage::kMemory &&
      H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, 0) < 0) {
    h5::fail(*name_, "set up HDF5 file access");
  }
  file_ =
      Handle(H5Fcreate(out_.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!file_.valid()) h5::fail(*name_, "create HDF5 file");
}

OutputFile::~OutputFile() = default;  // file_ is closed before out_ removes the temp

Object OutputFile::root() const {
  init();
  Handle g(H5Gopen2(file_.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!g.valid()) h5::fail(*name_, "open group /");
  return Object(std::move(g), name_, "/");
}

void OutputFile::commit() {
  init();
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) h5::fail(*name_, "finish the HDF5 file");
  if (storage_ == FileStorage::kDisk) {
    if (!file_.reset()) h5::fail(*name_, "close the HDF5 file");
    out_.commit();
    return;
  }
  const ssize_t size = H5Fget_file_image(file_.get(), nullptr, 0);
  if (size < 0) h5::fail(*name_, "finish the HDF5 file");
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file_.get(), image.data(), image.size()) != size) {
    h5::fail(*name_, "finish the HDF5 file");
  }
  if (!file_.reset()) h5::fail(*name_, "close the HDF5 file");
  out_.write_all(image.data(), image.size());
  out_.commit();
}

InputFile::InputFile(const std::filesystem::path& path)
    : name_(std::make_shared<const std::string>(path.string())) {
  init();
  file_ = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file_.valid()) h5::fail(*name_, "open HDF5 file");
}

Object InputFile::root() const {
  init();
  Handle g(H5Gopen2(file_.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!g.valid()) h5::fail(*name_, "open group /");
  return Object(std::move(g), name_, "/");
}

}  // namespace fingering::h5
