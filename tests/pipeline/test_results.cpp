// Results layout: parameters.json has the documented schema, a NaN never gets
// in, and a results folder appears only when complete — also when the process
// is killed mid-way.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "microcomp/pipeline/progress.hpp"
#include "microcomp/pipeline/results.hpp"

namespace mp = microcomp::pipeline;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("microcomp-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
}  // namespace

TEST(ParametersJson, DocumentedSchema) {
  mp::ParameterSet set;
  set.add("stage1.theoretical_pressure_ratio",
          {1.95, "-", "Eq. 4-1", std::nullopt, {{"n", 1.401}}});
  set.add("valve.stiffness", {473.0, "N/m", "fit", 4.0, {}});
  const auto doc = set.to_json("dev", "0.1.0");
  EXPECT_EQ(doc["device"], "dev");
  EXPECT_EQ(doc["version"], "0.1.0");
  const auto& p = doc["parameters"]["stage1.theoretical_pressure_ratio"];
  EXPECT_DOUBLE_EQ(p["value"].get<double>(), 1.95);
  EXPECT_EQ(p["unit"], "-");
  EXPECT_EQ(p["model"], "Eq. 4-1");
  EXPECT_TRUE(p["sigma"].is_null());
  EXPECT_DOUBLE_EQ(p["settings"]["n"].get<double>(), 1.401);
  EXPECT_DOUBLE_EQ(doc["parameters"]["valve.stiffness"]["sigma"].get<double>(), 4.0);
}

TEST(ParametersJson, RejectsNanAndDuplicates) {
  mp::ParameterSet set;
  EXPECT_THROW(set.add("x", {std::nan(""), "-", "m", std::nullopt, {}}), std::logic_error);
  set.add("y", {1.0, "-", "m", std::nullopt, {}});
  EXPECT_THROW(set.add("y", {2.0, "-", "m", std::nullopt, {}}), std::logic_error);
}

TEST(ResultsDirectoryIsAtomic, AppearsOnlyOnCommitAndReplacesOld) {
  const fs::path root = fresh_dir("atomic");
  const fs::path target = root / "out";
  {
    mp::ResultsDirectory d(target);
    std::ofstream(d.path("a.txt")) << "first";
    EXPECT_FALSE(fs::exists(target));
    d.commit();
  }
  EXPECT_TRUE(fs::exists(target / "a.txt"));
  {
    mp::ResultsDirectory d(target);
    std::ofstream(d.path("b.txt")) << "second";
    d.commit();
  }
  EXPECT_TRUE(fs::exists(target / "b.txt"));
  EXPECT_FALSE(fs::exists(target / "a.txt"));  // replaced whole, not merged
  {
    mp::ResultsDirectory d(target);
    std::ofstream(d.path("c.txt")) << "abandoned";
  }  // no commit: e.g. an exception during the run
  EXPECT_TRUE(fs::exists(target / "b.txt"));
  EXPECT_FALSE(fs::exists(target / "c.txt"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root)) ++entries;
  EXPECT_EQ(entries, 1u);  // no temporary folder left behind
  fs::remove_all(root);
}

TEST(ResultsDirectoryIsAtomic, KilledProcessLeavesNoFinishedLookingFolder) {
  const fs::path root = fresh_dir("killed");
  const fs::path target = root / "out";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    mp::ResultsDirectory d(target);
    std::ofstream(d.path("parameters.json")) << "{\"half\": ";
    ::kill(::getpid(), SIGKILL);  // killed mid-way: no destructor, no commit
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(target));
  // What is left is hidden and says it is partial.
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.rfind(".out.partial-", 0), 0u) << name;
  }
  // The next run clears the dead process's leftovers.
  {
    mp::ResultsDirectory d(target);
    d.commit();
  }
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root)) ++entries;
  EXPECT_EQ(entries, 1u);
  fs::remove_all(root);
}

TEST(ProgressReporter, PrintsStagePointAndEtaWhenEnabledOnly) {
  std::FILE* f = std::tmpfile();
  mp::Progress p(true, f);
  p.begin("curve", 4);
  p.update(1);
  p.end();
  std::rewind(f);
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  const std::string out(buf, n);
  EXPECT_NE(out.find("[curve] point 1/4"), std::string::npos) << out;
  EXPECT_NE(out.find("ETA"), std::string::npos) << out;
  std::fclose(f);

  std::FILE* g = std::tmpfile();
  mp::Progress quiet(false, g);
  quiet.begin("curve", 4);
  quiet.update(1);
  EXPECT_EQ(std::ftell(g), 0L);
  std::fclose(g);
}
