#include "fingering/core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

#include "fingering/core/error.hpp"

namespace fingering {

void check_can_write(const std::filesystem::path& target, bool force, const std::string& flag) {
  std::error_code ec;
  if (std::filesystem::exists(target, ec) && !force) {
    throw InputError(flag + ": '" + target.string() +
                     "' exists; pass --force to overwrite it");
  }
  const auto parent = target.has_parent_path() ? target.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, ec)) {
    throw InputError(flag + ": folder '" + parent.string() + "' does not exist");
  }
}

AtomicOutput::AtomicOutput(std::filesystem::path target) : target_(std::move(target)) {
  static std::atomic<unsigned> counter{0};
  const auto parent = target_.has_parent_path() ? target_.parent_path() : ".";
  temp_ = parent / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                    "-" + std::to_string(counter.fetch_add(1)));
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicOutput::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    throw InputError(target_.string() + ": cannot write (" + ec.message() + ")");
  }
  committed_ = true;
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  AtomicOutput out(target);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    f << text;
    f.flush();
    if (!f) throw InputError(target.string() + ": cannot write");
  }
  out.commit();
}

}  // namespace fingering
