// Test fixture for the microcomp program: runs it in a scratch folder and
// captures exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "device_text.hpp"

namespace microcomp::test {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("microcomp-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun run(const std::string& args) const {
    const std::string cmd =
        "cd '" + dir_.string() + "' && '" MICROCOMP_EXE "' " + args + " >stdout.txt 2>stderr.txt";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    return r;
  }

  /// Writes le-single-stage.yaml with one substitution as dev.yaml; returns
  /// "dev.yaml:L:C" of `needle` in the written file.
  std::string write_device(const std::string& from, const std::string& to,
                           const std::string& needle) const {
    const std::string text =
        microcomp::test::mutate(microcomp::test::single_stage_text(), from, to);
    std::ofstream(dir_ / "dev.yaml") << text;
    return microcomp::test::location_of(text, needle, "dev.yaml");
  }

  void expect_input_error(const CliRun& r, const std::string& location_prefix,
                          const std::string& field) const {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_NE(r.err.find(location_prefix), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(field), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "no results folder after bad input";
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos);
  }

  fs::path dir_;
};

}  // namespace microcomp::test
