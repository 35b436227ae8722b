#include "fingering/results/h5.hpp"

#include <algorithm>

#include "fingering/core/error.hpp"
#include "fingering/h5/h5.hpp"

namespace fingering::results {
namespace {

std::vector<hsize_t> to_dims(const std::vector<std::size_t>& dims, std::size_t values) {
  std::size_t count = 1;
  std::vector<hsize_t> hd;
  for (auto d : dims) {
    count *= d;
    hd.push_back(d);
  }
  FINGERING_ASSERT(values == count, "dataset shape");
  return hd;
}

void describe(const h5::Object& ds, const std::string& units, const std::string& description) {
  if (!units.empty()) ds.write_string_attr("units", units);
  if (!description.empty()) ds.write_string_attr("description", description);
}

}  // namespace

Group::Group(std::shared_ptr<const h5::Object> object)
    : object_(std::move(object)), path_(object_->path()) {}

Group Group::group(const std::string& name) const {
  return Group(std::make_shared<const h5::Object>(object_->create_group(name)));
}

void Group::write(const std::string& name,
                  std::span<const double> values,
                  const std::string& units,
                  const std::string& description) const {
  write(name, values, values.size(), 1, units, description);
}

void Group::write(const std::string& name,
                  std::span<const double> values,
                  std::size_t rows,
                  std::size_t cols,
                  const std::string& units,
                  const std::string& description) const {
  if (cols == 1) {
    write_array(name, values, std::vector<std::size_t>{rows}, units, description);
  } else {
    write_array(name, values, std::vector<std::size_t>{rows, cols}, units, description);
  }
}

void Group::write_array(const std::string& name,
                        std::span<const double> values,
                        const std::vector<std::size_t>& dims,
                        const std::string& units,
                        const std::string& description) const {
  const auto hd = to_dims(dims, values.size());
  describe(object_->write_dataset(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), hd),
           units,
           description);
}

void Group::write(const std::string& name,
                  std::span<const std::int64_t> values,
                  const std::string& description) const {
  const std::vector<hsize_t> hd{values.size()};
  describe(object_->write_dataset(name, H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(), hd),
           "",
           description);
}

void Group::write(const std::string& name,
                  std::span<const std::uint8_t> values,
                  std::size_t rows,
                  std::size_t cols,
                  const std::string& description) const {
  write_array(name, values, std::vector<std::size_t>{rows, cols}, description);
}

void Group::write_array(const std::string& name,
                        std::span<const std::uint8_t> values,
                        const std::vector<std::size_t>& dims,
                        const std::string& description) const {
  const auto hd = to_dims(dims, values.size());
  // Chunked and deflated: masks, flags and images compress well. One chunk per leading index
  // for stacks of images, 64 rows otherwise.
  h5::Object::Storage storage;
  if (!values.empty()) {
    for (auto d : hd) storage.chunk.push_back(std::max<hsize_t>(d, 1));
    storage.chunk[0] = std::min<hsize_t>(hd[0], hd.size() > 2 ? 1 : 64);
    storage.deflate = 4;
  }
  describe(object_->write_dataset(name, H5T_STD_U8LE, H5T_NATIVE_UINT8, values.data(), hd, storage),
           "",
           description);
}

void Group::write_strings(const std::string& name,
                          const std::vector<std::string>& values,
                          const std::string& description) const {
  describe(object_->write_strings(name, values), "", description);
}

void Group::attr(const std::string& name, const std::string& value) const {
  object_->write_string_attr(name, value);
}

void Group::attr(const std::string& name, double value) const {
  object_->write_attr(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, 1);
}

void Group::attr(const std::string& name, std::int64_t value) const {
  object_->write_attr(name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, 1);
}

H5Writer::H5Writer(const std::filesystem::path& target)
    : file_(std::make_unique<h5::OutputFile>(target)) {}

H5Writer::~H5Writer() = default;

Group H5Writer::root() const { return Group(std::make_shared<const h5::Object>(file_->root())); }

void H5Writer::commit() { file_->commit(); }

}  // namespace fingering::results
