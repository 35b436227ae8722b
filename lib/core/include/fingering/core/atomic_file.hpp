#pragma once
// Output files appear whole or not at all: write to a temporary file beside the target, then
// rename over it (atomic on POSIX within one file system). An AtomicOutput that is destroyed
// without commit() removes its temporary file, so an error half-way leaves nothing behind.
#include <filesystem>
#include <string>

namespace fingering {

/// Throws InputError when `target` exists and `force` is false, or when its folder is missing.
void check_can_write(const std::filesystem::path& target, bool force, const std::string& flag);

class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  /// Where to write now (same folder as the target, hidden, unique name).
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Renames the temporary file onto the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// Writes `text` to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace fingering
