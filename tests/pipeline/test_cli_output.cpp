// The program never destroys what the user did not ask it to replace: a device
// name is a name, not a path; an output location that cannot hold a result is
// refused at once (exit 2, one line) with the user's files intact; concurrent
// runs into one folder end with one complete result.
//
// "At once" is visible in the output: the built-in device's computation always
// prints warnings on stderr, so a single stderr line means nothing was computed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_fixture.hpp"
#include "device_text.hpp"

namespace fs = std::filesystem;
using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::slurp;

namespace {

/// Writes file with content, making its folders.
void put(const fs::path& file, const std::string& content) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << content;
}

std::size_t count_lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

}  // namespace

class CliOutputTest : public CliTest {
 protected:
  /// exit 2, one line on stderr that contains `says`, nothing on stdout.
  void expect_refused(const CliRun& r, const std::string& says) const {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << "one line, before any computation: " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
};

// A device name that would be a path: refused at load with its file:line:col,
// for every command that names a default output after the device.
TEST_F(CliOutputTest, DeviceNameThatIsAPathIsRefusedAtLoad) {
  put(dir_ / "victim/keep.txt", "victim's file");
  put(dir_ / "results/other/keep.txt", "another device's results");
  const std::string abs = (dir_ / "victim").string();
  for (const std::string& bad : {std::string("../victim"), std::string("victim/x"), abs,
                                 std::string("\"\""), std::string(".hidden")}) {
    std::string where = write_device("name: le-single-stage", "name: " + bad, "name: " + bad);
    where = where.substr(0, where.rfind(':') + 1);  // "dev.yaml:LINE:", the column is the value's
    for (const char* command : {"extract", "mesh", "loss-factors", "simulate"}) {
      SCOPED_TRACE(std::string(command) + " with name " + bad);
      const CliRun r = run(std::string(command) + " dev.yaml");
      expect_refused(r, where);
      EXPECT_NE(r.err.find(": name: "), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(slurp(dir_ / "victim/keep.txt"), "victim's file");
  EXPECT_EQ(slurp(dir_ / "results/other/keep.txt"), "another device's results");
  EXPECT_FALSE(fs::exists(dir_ / "results/le-single-stage"));
}

TEST_F(CliOutputTest, ExistingFileIsNeverReplacedByAFolder) {
  put(dir_ / "notes.txt", "my notes");
  expect_refused(run("extract -o notes.txt"), "is a file");
  expect_refused(run("extract -o notes.txt --force"), "is a file");
  expect_refused(run("mesh -o notes.txt --force"), "is a file");
  EXPECT_EQ(slurp(dir_ / "notes.txt"), "my notes");
}

TEST_F(CliOutputTest, FolderOfOtherFilesNeedsForce) {
  put(dir_ / "mydir/thesis.tex", "\\chapter{Results}");
  put(dir_ / "mydir/sub/data.bin", "measured");
  for (const char* command :
       {"extract -o mydir", "validate -o mydir", "mesh -o mydir",
        "fit leak '" MICROCOMP_SOURCE_DIR "/validation/examples/fit/leak.csv' -o mydir",
        "loss-factors -o mydir"})
    expect_refused(run(command), "--force");
  EXPECT_EQ(slurp(dir_ / "mydir/thesis.tex"), "\\chapter{Results}");
  EXPECT_EQ(slurp(dir_ / "mydir/sub/data.bin"), "measured");
  // Asked for, the folder is replaced whole by a result; a rerun then needs no --force.
  ASSERT_EQ(run("mesh -o mydir --force").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "mydir/thesis.tex"));
  EXPECT_TRUE(fs::exists(dir_ / "mydir/manifest.json"));
  EXPECT_EQ(run("mesh -o mydir").exit_code, 0);
}

TEST_F(CliOutputTest, LocationsThatCannotHoldAResultAreRefusedAtOnce) {
  put(dir_ / "notes.txt", "my notes");
  expect_refused(run("extract -o ."), "current folder");
  expect_refused(run("extract -o .."), "current folder");
  expect_refused(run("extract -o notes.txt/out"), "is a file, not a folder");
  expect_refused(run("extract -o " + std::string(300, 'x')), "too long");
  std::string deep = "d";
  while (deep.size() < 4200) deep += "/" + std::string(200, 'd');
  expect_refused(run("extract -o " + deep), "too long");
  EXPECT_EQ(slurp(dir_ / "notes.txt"), "my notes");
}

// Root writes anywhere, so the unwritable folder is a read-only tmpfs mounted in
// a private mount namespace; without root, a folder without write permission.
TEST_F(CliOutputTest, UnwritableOutputFolderIsRefusedAtOnce) {
  fs::create_directory(dir_ / "ro");
  std::string prefix;
  if (::geteuid() == 0)
    prefix = "unshare -m sh -c 'mount -t tmpfs -o ro,size=64k tmpfs ro && exec \"$0\" \"$@\"' ";
  else
    fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const CliRun r = run("--version >/dev/null; " + prefix + "'" MICROCOMP_EXE "' extract -o ro/out");
  expect_refused(r, "ro");
  EXPECT_TRUE(r.err.find("Read-only file system") != std::string::npos ||
              r.err.find("Permission denied") != std::string::npos)
      << r.err;
  fs::permissions(dir_ / "ro", fs::perms::owner_all);
}

TEST_F(CliOutputTest, TraceOntoAFolderOrAForeignFileIsRefused) {
  put(dir_ / "DIR/keep.txt", "keep");
  expect_refused(run("simulate --trace DIR"), "is a folder");
  expect_refused(run("simulate --trace DIR --force"), "is a folder");
  EXPECT_EQ(slurp(dir_ / "DIR/keep.txt"), "keep");
  put(dir_ / "table.csv", "a,b\n1,2\n");
  expect_refused(run("simulate --trace table.csv"), "--force");
  expect_refused(
      run("phase-map '" MICROCOMP_SOURCE_DIR "/validation/devices/le-two-stage.yaml' -o table.csv"),
      "--force");
  EXPECT_EQ(slurp(dir_ / "table.csv"), "a,b\n1,2\n");
  // Its own trace is replaced by a rerun; another file only when asked.
  ASSERT_EQ(run("simulate --cycles 1 --samples 20 --trace t.csv").exit_code, 0);
  ASSERT_EQ(run("simulate --cycles 1 --samples 30 --trace t.csv").exit_code, 0);
  EXPECT_EQ(count_lines(slurp(dir_ / "t.csv")), 32u);
  ASSERT_EQ(run("simulate --cycles 1 --samples 20 --trace table.csv --force").exit_code, 0);
  EXPECT_EQ(count_lines(slurp(dir_ / "table.csv")), 22u);
}

// simulate draws its trace beside it (pressures and lifts against time, axes in
// the columns' units) and replaces its own pictures on a rerun, never a picture
// that microcomp did not write.
TEST_F(CliOutputTest, SimulateDrawsBesideItsTraceAndKeepsPicturesNotItsOwn) {
  const std::string simulate = "simulate --no-navier-stokes -q --cycles 1 --samples 20 ";
  ASSERT_EQ(run(simulate + "--trace t.csv").exit_code, 0);
  EXPECT_GE(microcomp::test::check_plot_script(dir_ / "t_pressure.gp"), 1);
  EXPECT_EQ(microcomp::test::check_plot_script(dir_ / "t_lift.gp"), 2);  // inlet and outlet
  const auto first = fs::last_write_time(dir_ / "t_lift.gp");
  ASSERT_EQ(run(simulate + "--trace t.csv").exit_code, 0);
  EXPECT_GE(fs::last_write_time(dir_ / "t_lift.gp"), first);
  put(dir_ / "u_lift.png", "someone's picture");
  const CliRun r = run(simulate + "--trace u.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "u_lift.png"), "someone's picture");
  EXPECT_FALSE(fs::exists(dir_ / "u_lift.gp"));
  EXPECT_NE(r.err.find("u_lift.{gp,png,svg}: not written by microcomp"), std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "u_pressure.gp"));
  ASSERT_EQ(run(simulate + "--no-plots --trace v.csv").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "v_pressure.gp"));
}

// Pairs of runs started together into one folder: both finish (the commits take
// turns), and the folder holds one complete result.
TEST_F(CliOutputTest, ConcurrentRunsIntoOneFolderEndWithOneCompleteResult) {
  constexpr int kPairs = 100;
  int failed_runs = 0;
  for (int pair = 0; pair < kPairs; ++pair) {
    pid_t runs[2];
    for (int k = 0; k < 2; ++k) {
      runs[k] = ::fork();
      ASSERT_GE(runs[k], 0);
      if (runs[k] == 0) {
        const std::string err = (dir_ / ("err" + std::to_string(k))).string();
        if (::chdir(dir_.c_str()) != 0) ::_exit(126);
        ::execl("/bin/sh", "sh", "-c",
                ("exec '" MICROCOMP_EXE "' mesh -o out >/dev/null 2>'" + err + "'").c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
      }
    }
    for (int k = 0; k < 2; ++k) {
      int status = 0;
      ::waitpid(runs[k], &status, 0);
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      if (code != 0) {
        ++failed_runs;
        ADD_FAILURE() << "pair " << pair << " run " << k << ": exit " << code << ": "
                      << slurp(dir_ / ("err" + std::to_string(k)));
      }
    }
    if (failed_runs > 3) break;
  }
  const auto manifest = nlohmann::json::parse(slurp(dir_ / "out/manifest.json"));
  for (const auto& f : manifest["files"])
    EXPECT_EQ(fs::file_size(dir_ / "out" / f["name"].get<std::string>()),
              f["bytes"].get<std::uintmax_t>());
  EXPECT_TRUE(nlohmann::json::accept(slurp(dir_ / "out/mesh_quality.json")));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << e.path();
}
