#pragma once
// A small RAII layer over the HDF5 C API for writing results files: groups, numeric datasets
// (1D and 2D, row-major), string lists, and attributes (units, descriptions). Every dataset that
// holds a physical quantity gets a "units" attribute. Files are written to a temporary path and
// renamed on commit() (AtomicOutput), so a failed run leaves no half-written results file.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fingering/core/atomic_file.hpp"

namespace fingering::results {

/// Owns one HDF5 identifier and closes it with the right H5*close.
class H5Id {
 public:
  enum class Kind { File, Group, Dataset, Dataspace, Attribute, Datatype, PropertyList };
  H5Id() = default;
  H5Id(std::int64_t id, Kind kind) : id_(id), kind_(kind) {}
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  H5Id(H5Id&& o) noexcept : id_(o.id_), kind_(o.kind_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept;
  ~H5Id();
  std::int64_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  std::int64_t id_ = -1;
  Kind kind_ = Kind::File;
};

class Group {
 public:
  explicit Group(H5Id id, std::string path) : id_(std::move(id)), path_(std::move(path)) {}
  Group group(const std::string& name) const;  ///< creates the subgroup
  const std::string& path() const { return path_; }

  void write(const std::string& name, std::span<const double> values,
             const std::string& units, const std::string& description = "") const;
  /// rows x cols, row-major.
  void write(const std::string& name, std::span<const double> values, std::size_t rows,
             std::size_t cols, const std::string& units, const std::string& description = "") const;
  /// Any rank, row-major (last index fastest).
  void write_array(const std::string& name, std::span<const double> values,
             const std::vector<std::size_t>& dims, const std::string& units,
             const std::string& description = "") const;
  void write(const std::string& name, std::span<const std::int64_t> values,
             const std::string& description = "") const;
  void write(const std::string& name, std::span<const std::uint8_t> values, std::size_t rows,
             std::size_t cols, const std::string& description = "") const;
  /// uint8 of any rank (images: [count, rows, cols]), chunked and deflated.
  void write_array(const std::string& name, std::span<const std::uint8_t> values,
                   const std::vector<std::size_t>& dims,
                   const std::string& description = "") const;
  void write_strings(const std::string& name, const std::vector<std::string>& values,
                     const std::string& description = "") const;

  void attr(const std::string& name, const std::string& value) const;
  void attr(const std::string& name, double value) const;
  void attr(const std::string& name, std::int64_t value) const;

 private:
  void describe(std::int64_t dataset, const std::string& units,
                const std::string& description) const;
  H5Id id_;
  std::string path_;
};

/// A results file being written. Nothing appears at `target` until commit().
class H5Writer {
 public:
  explicit H5Writer(const std::filesystem::path& target);
  Group root() const;
  void commit();  ///< flushes, closes and renames onto the target

 private:
  AtomicOutput out_;
  H5Id file_;
};

}  // namespace fingering::results
