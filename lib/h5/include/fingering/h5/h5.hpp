#pragma once
// The toolkit's one RAII layer over the HDF5 C API, shared by particles (snapshot files) and
// results (results.h5). Private to those modules: they link fingering::h5 PRIVATE and include
// this header only from their .cpp files, so hdf5.h never reaches their users.
//
// What it guarantees:
// - Every hid_t is owned by a Handle and closed on every path (exceptions included).
// - HDF5's automatic error printing is off (init(), called by every entry point); a failed call
//   becomes one InputError line "<file>: cannot <action> <object> (<reason>)", the reason being
//   the OS error HDF5 recorded (strerror of its "errno = N"), else HDF5's innermost message.
// - Files being written live in memory (HDF5's core driver, no backing store) and reach the disk
//   in one POSIX write at commit (OutputFile). HDF5 1.10 cannot close a file whose last flush
//   failed: the id stays registered with freed state and H5_term_library crashes at exit. With
//   the file in memory no HDF5 call can meet a full disk; the write that can is ours, with errno.
//   A file too large for memory (a generator run's particles.h5: ~320 B per particle and
//   snapshot, 15 GB for the paper's bed) is written by HDF5 straight into the temporary file
//   (FileStorage::kDisk); its caller checks the free space first (core::require_free_space), so the
//   full disk that HDF5 cannot recover from is refused before the first byte.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fingering/core/atomic_file.hpp"

namespace fingering::h5 {

/// Once per thread: HDF5 initialised, its automatic printing of error stacks off.
void init();

/// The current thread's HDF5 error stack in a few words (the OS error if HDF5 recorded one,
/// else the innermost description), then clears the stack. "" if the stack is empty.
std::string stack_reason();

/// InputError "<file>: cannot <what> (<reason from the HDF5 error stack>)".
[[noreturn]] void fail(const std::string& file, const std::string& what);

/// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now; false if HDF5 reported an error while closing (the error stack is cleared).
  bool reset() noexcept;

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

/// How a dataset is stored.
struct Storage {
  int deflate = 0;  ///< gzip level (0: none)
  bool shuffle = false;
  std::vector<hsize_t> chunk;  ///< empty: contiguous
};

/// A group, dataset or the root of an open file, with the names its error messages use.
class Object {
 public:
  Object(Handle h, std::shared_ptr<const std::string> file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return h_.get(); }
  const std::string& file() const { return *file_; }
  /// "/", "/snapshots/000000", "/interface/z_mm".
  const std::string& path() const { return path_; }
  std::string child(const std::string& name) const;
  /// fail(file(), what + " " + object) for an object below this one ("" = this one).
  [[noreturn]] void fail(const std::string& what, const std::string& name = "") const;

  // ---- writing
  enum class StringKind { kUtf8Variable, kAsciiFixed };  ///< vlen UTF-8 (h5py: str) or NUL-term
  using Storage = h5::Storage;
  Object create_group(const std::string& name) const;
  /// A dataset of `dims` filled from `data` (row-major; nothing written when it is empty).
  Object write_dataset(const std::string& name,
                       hid_t file_type,
                       hid_t mem_type,
                       const void* data,
                       const std::vector<hsize_t>& dims,
                       const Storage& storage = {}) const;
  /// One-dimensional dataset of variable-length UTF-8 strings.
  Object write_strings(const std::string& name, const std::vector<std::string>& values) const;
  void write_string_attr(const std::string& name,
                         const std::string& value,
                         StringKind kind = StringKind::kUtf8Variable) const;
  /// `count` values (1: a scalar attribute, else one-dimensional).
  void write_attr(const std::string& name,
                  hid_t file_type,
                  hid_t mem_type,
                  const void* data,
                  hsize_t count) const;

  // ---- reading
  bool has(const std::string& name) const;  ///< a link of that name
  bool has_attr(const std::string& name) const;
  Object open_group(const std::string& name) const;
  Object open_dataset(const std::string& name) const;
  /// Names of the links in this group, in HDF5's name order.
  std::vector<std::string> link_names() const;
  std::optional<std::string> read_string_attr(const std::string& name) const;
  /// Number of values in attribute `name`.
  hssize_t attr_points(const std::string& name) const;
  void read_attr(const std::string& name, hid_t mem_type, void* out) const;
  /// Shape of this dataset.
  std::vector<hsize_t> dims() const;
  /// The whole dataset converted to `mem_type`.
  void read(hid_t mem_type, void* out) const;

 private:
  Handle h_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

/// A file being written: in memory until commit(), which writes it to a temporary file beside
/// `target` and renames it there. Destroyed without commit(): nothing at the target, no
/// temporary file. The temporary file is created by the constructor, so an unwritable folder
/// is reported before any work ("<target>: cannot create (<OS error>)").
/// Where a file being written lives until commit (see the top of this file).
enum class FileStorage { kMemory, kDisk };

class OutputFile {
 public:
  explicit OutputFile(const std::filesystem::path& target,
                      FileStorage storage = FileStorage::kMemory);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();
  Object root() const;
  /// Writes and renames: InputError "<target>: cannot write (<OS error>)" on failure.
  void commit();

 private:
  AtomicOutput out_;
  std::shared_ptr<const std::string> name_;
  FileStorage storage_;
  Handle file_;
};

/// A file opened read-only.
class InputFile {
 public:
  explicit InputFile(const std::filesystem::path& path);
  Object root() const;

 private:
  std::shared_ptr<const std::string> name_;
  Handle file_;
};

}  // namespace fingering::h5
