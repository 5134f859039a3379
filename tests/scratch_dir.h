// A per-test scratch directory for GoogleTest fixtures: created empty in SetUp, removed in
// TearDown. Derived fixtures name the directory with ScratchPath(test info).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace roverhm {

class ScratchDirTest : public ::testing::Test {
 protected:
  // The directory of the current test; called once per test from SetUp.
  virtual std::filesystem::path ScratchPath(const ::testing::TestInfo& info) const = 0;
  void SetUp() override {
    dir_ = ScratchPath(*::testing::UnitTest::GetInstance()->current_test_info());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

}  // namespace roverhm
