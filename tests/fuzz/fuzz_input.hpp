#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is written to one
// scratch file per process (in /dev/shm when there is one, so no disk I/O) and read back from
// there. The file is removed when the process exits.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace fingering::fuzz {

class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) {
    std::error_code ec;
    std::filesystem::path dir = "/dev/shm";
    if (!std::filesystem::is_directory(dir, ec)) dir = std::filesystem::temp_directory_path();
    path_ = dir / ("fingering-fuzz-" + std::to_string(::getpid()) + "-" + name);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }

  /// Replaces the file's content with the input; returns its path.
  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr) std::abort();  // the harness itself is broken, not the reader
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return path_;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace fingering::fuzz
