#pragma once
// A folder of the running test's own: PREFIX-PID-TEST under the system's temporary folder (the
// pid keeps two runs apart, the test's name two tests of one run), and TestDir, such a folder
// created for a test, written into and removed after it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace pb::test {

// test_dir_path("pb-e2e") -> /tmp/pb-e2e-4242-TheTestsName; `sep` between the parts.
inline std::filesystem::path test_dir_path(const std::string& prefix, const std::string& sep = "-") {
  return std::filesystem::temp_directory_path() /
         (prefix + sep + std::to_string(::getpid()) + sep +
          ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

struct TestDir {
  // keep_if_asked: left in place when PB_KEEP is set, to be looked at after a failure.
  explicit TestDir(const std::string& prefix, bool keep_if_asked = false)
      : dir(test_dir_path(prefix)), keep_if_asked_(keep_if_asked) {
    std::filesystem::create_directories(dir);
  }
  ~TestDir() {
    if (!(keep_if_asked_ && std::getenv("PB_KEEP"))) std::filesystem::remove_all(dir);
  }
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }

  std::filesystem::path dir;

 private:
  bool keep_if_asked_;
};

}  // namespace pb::test
