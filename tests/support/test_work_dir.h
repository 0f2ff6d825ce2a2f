#pragma once
// Where a test writes: a folder of its own under the build tree (TUMBLER_TEST_WORK_DIR, set for
// every test target by tests/CMakeLists.txt), named after the test, made fresh on the test's
// first use, removed when the test passes and kept when it fails, to be looked at.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>

#ifndef TUMBLER_TEST_WORK_DIR
#error "TUMBLER_TEST_WORK_DIR: the build-tree folder the tests write under"
#endif

namespace tumbler::test {

/// `<TUMBLER_TEST_WORK_DIR>/<suite>.<test>`; a parametrized test's '/' becomes '_'.
inline std::filesystem::path work_dir_of(const ::testing::TestInfo& t) {
  std::string name = std::string(t.test_suite_name()) + "." + t.name();
  std::replace(name.begin(), name.end(), '/', '_');
  return std::filesystem::path(TUMBLER_TEST_WORK_DIR) / name;
}

/// Removes the folder of every test that passed.
class RemovePassedTestsWorkDirs : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& t) override {
    if (t.result() != nullptr && t.result()->Passed()) {
      std::error_code ignored;
      std::filesystem::remove_all(work_dir_of(t), ignored);
    }
  }
};
inline const bool kRemovePassedTestsWorkDirs =
    (::testing::UnitTest::GetInstance()->listeners().Append(new RemovePassedTestsWorkDirs), true);

/// The running test's folder, emptied on the test's first call.
inline std::filesystem::path test_work_dir() {
  static std::string made_for;
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      t ? work_dir_of(*t) : std::filesystem::path(TUMBLER_TEST_WORK_DIR) / "outside_a_test";
  if (made_for != dir.string()) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    made_for = dir.string();
  }
  return dir;
}

/// A file (or folder) in the running test's folder.
inline std::string test_file(const std::string& name) {
  return (test_work_dir() / name).string();
}

/// The running test's folder as an object, for tests that pass it around.
class TestWorkDir {
 public:
  TestWorkDir() : path_(test_work_dir()) {}
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace tumbler::test
