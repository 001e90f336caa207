// Helpers shared by the test suites: temporary folders, files, data paths.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace hvc::testing {

// The folder holding the test binary (a bundle's bin/ on the GPU host).
inline std::filesystem::path executable_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path();
}

// The fixtures folder, found wherever the tests run rather than only at the source path they
// were compiled from: $HVCAST_TEST_DATA_DIR, else test-data/ beside the binary (a bundle),
// else the source tree's tests/data.
inline std::string test_data_dir() {
  if (const char* env = std::getenv("HVCAST_TEST_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::filesystem::path beside = executable_dir() / "test-data";
  if (std::filesystem::is_directory(beside)) return beside.string();
  return HVCAST_TEST_DATA_DIR;
}

inline std::string test_data(const std::string& rel) { return test_data_dir() + "/" + rel; }

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("hvcast-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace hvc::testing
