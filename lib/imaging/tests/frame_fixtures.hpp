#pragma once
// Test fixture for the frame sources: a fresh folder per test, frames whose grey level tells
// which file was read, and the message of an InputError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "fingering/core/error.hpp"

namespace fingering::imaging::test_fixtures {

namespace fs = std::filesystem;

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fingering_imaging_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A frame whose grey level encodes `value`, so the test can tell which file it read.
  fs::path write(const std::string& name, int value, cv::Size size = {32, 24}, int type = CV_8U) {
    cv::Mat img(size, type, cv::Scalar(value));
    const fs::path p = dir_ / name;
    EXPECT_TRUE(cv::imwrite(p.string(), img)) << p;
    return p;
  }
  void write_text(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  // The message of the InputError that f throws ("" when none).
  template <class F>
  static std::string error_of(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

}  // namespace fingering::imaging::test_fixtures
