#pragma once
// Writing results files: groups, numeric datasets (1D and 2D, row-major), string lists, and
// attributes (units, descriptions). Every dataset that holds a physical quantity gets a "units"
// attribute. Built on the toolkit's private HDF5 layer (lib/h5): hdf5.h is not included here.
//
// A file is assembled in memory and written to a temporary file beside the target and renamed
// on commit(), so a failed run leaves no half-written results file (and no temporary file).
// Every failure is one InputError line naming the file, the object and the reason, e.g.
//   "out/r.h5: cannot write (No space left on device)"
//   "out/r.h5: cannot create dataset /interface/z_mm (HDF5: name already exists)"
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace fingering::h5 {
class Object;
class OutputFile;
}  // namespace fingering::h5

namespace fingering::results {

class Group {
 public:
  Group group(const std::string& name) const;  ///< creates the subgroup
  const std::string& path() const { return path_; }

  void write(const std::string& name,
             std::span<const double> values,
             const std::string& units,
             const std::string& description = "") const;
  /// rows x cols, row-major.
  void write(const std::string& name,
             std::span<const double> values,
             std::size_t rows,
             std::size_t cols,
             const std::string& units,
             const std::string& description = "") const;
  /// Any rank, row-major (last index fastest).
  void write_array(const std::string& name,
                   std::span<const double> values,
                   const std::vector<std::size_t>& dims,
                   const std::string& units,
                   const std::string& description = "") const;
  void write(const std::string& name,
             std::span<const std::int64_t> values,
             const std::string& description = "") const;
  void write(const std::string& name,
             std::span<const std::uint8_t> values,
             std::size_t rows,
             std::size_t cols,
             const std::string& description = "") const;
  /// uint8 of any rank (images: [count, rows, cols]), chunked and deflated.
  void write_array(const std::string& name,
                   std::span<const std::uint8_t> values,
                   const std::vector<std::size_t>& dims,
                   const std::string& description = "") const;
  void write_strings(const std::string& name,
                     const std::vector<std::string>& values,
                     const std::string& description = "") const;

  void attr(const std::string& name, const std::string& value) const;
  void attr(const std::string& name, double value) const;
  void attr(const std::string& name, std::int64_t value) const;

 private:
  friend class H5Writer;
  explicit Group(std::shared_ptr<const h5::Object> object);
  std::shared_ptr<const h5::Object> object_;
  std::string path_;
};

/// A results file being written. Nothing appears at `target` until commit(). The constructor
/// creates the temporary file, so an unwritable folder is an InputError before any work.
class H5Writer {
 public:
  explicit H5Writer(const std::filesystem::path& target);
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  ~H5Writer();
  Group root() const;
  void commit();  ///< writes the file and renames it onto the target

 private:
  std::unique_ptr<h5::OutputFile> file_;
};

}  // namespace fingering::results
