#pragma once
// Helpers for the particles tests: a scratch folder per test, writing small files, and checking
// that an InputError carries the expected "file:line" and text.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "fingering/core/error.hpp"

namespace fingering::particles::testing {

class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "t";
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() /
            ("fingering_particles_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
             "_" + name);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }
  /// Writes `text` to `name` and returns the path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = file(name);
    std::ofstream f(p, std::ios::binary);
    f << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// Runs `f`, expects an InputError whose message contains every one of `parts`; returns it.
inline std::string expect_input_error(const std::function<void()>& f,
                                      std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message should be one line: " << msg;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got std::exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return {};
}

inline std::filesystem::path samples() {
  return std::filesystem::path(FINGERING_SAMPLES_DIR) / "liggghts";
}

}  // namespace fingering::particles::testing
