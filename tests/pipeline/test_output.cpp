// How results reach the disk: a results folder appears whole or not at all
// (also when the process is killed at any step of the commit), replaces only
// what microcomp made, refuses a bad location before any work, and a failed
// write is an error naming the file.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/units.hpp"

namespace mp = microcomp::pipeline;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("microcomp-output-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& folder) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++n;
  return n;
}

/// Commits a result holding data.txt = content.
void commit_result(const fs::path& target, const std::string& content,
                   mp::CommitTesting testing = {}) {
  mp::ResultsDirectory d(target, {.option = "-o", .command = "test"}, std::move(testing));
  mp::write_file(d.path("data.txt"), content);
  d.commit();
}

/// The folder is a complete result: its manifest parses, lists every file with
/// the size it has, and data.txt holds one of the expected contents. Returns it.
std::string complete_result_content(const fs::path& folder) {
  EXPECT_TRUE(mp::is_microcomp_result(folder)) << folder;
  const auto manifest = nlohmann::json::parse(slurp(folder / "manifest.json"));
  std::size_t listed = 0;
  for (const auto& f : manifest["files"]) {
    ++listed;
    EXPECT_EQ(fs::file_size(folder / f["name"].get<std::string>()), f["bytes"].get<std::size_t>());
  }
  EXPECT_EQ(listed + 1, entries(folder)) << "every file but the manifest is listed";
  return slurp(folder / "data.txt");
}

/// The InputError message of constructing a results folder at `target`.
std::string refusal(const fs::path& target, bool force = false) {
  try {
    mp::ResultsDirectory d(target, {.option = "-o", .command = "test", .force = force});
  } catch (const microcomp::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ResultsDirectory, AppearsOnlyOnCommitAndReplacesItsOwnResultWhole) {
  const fs::path root = fresh_dir("atomic");
  const fs::path target = root / "out";
  {
    mp::ResultsDirectory d(target, {.command = "test"});
    mp::write_file(d.path("a.txt"), "first");
    EXPECT_FALSE(fs::exists(target));
    d.commit();
  }
  EXPECT_EQ(slurp(target / "a.txt"), "first");
  commit_result(target, "second");
  EXPECT_EQ(complete_result_content(target), "second");
  EXPECT_FALSE(fs::exists(target / "a.txt"));  // replaced whole, not merged
  {
    mp::ResultsDirectory d(target, {.command = "test"});
    mp::write_file(d.path("data.txt"), "abandoned");
  }  // no commit: e.g. an exception during the run
  EXPECT_EQ(complete_result_content(target), "second");
  EXPECT_EQ(entries(root), 1u);  // no work folder left behind
  fs::remove_all(root);
}

TEST(ResultsDirectory, ManifestNamesProgramCommandAndEveryFile) {
  const fs::path root = fresh_dir("manifest");
  commit_result(root / "out", "12345");
  const auto m = nlohmann::json::parse(slurp(root / "out/manifest.json"));
  EXPECT_EQ(m["program"], "microcomp");
  EXPECT_EQ(m["command"], "test");
  ASSERT_EQ(m["files"].size(), 1u);
  EXPECT_EQ(m["files"][0]["name"], "data.txt");
  EXPECT_EQ(m["files"][0]["bytes"], 5);
  fs::remove_all(root);
}

TEST(ResultsDirectory, KilledWhileWritingLeavesNothingThatLooksFinished) {
  const fs::path root = fresh_dir("killed");
  const fs::path target = root / "out";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    mp::ResultsDirectory d(target, {.command = "test"});
    mp::write_file(d.path("parameters.json"), "{\"half\": ");
    ::kill(::getpid(), SIGKILL);  // killed mid-way: no destructor, no commit
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(target));
  for (const auto& e : fs::directory_iterator(root))  // what is left is hidden and partial
    EXPECT_EQ(e.path().filename().string().rfind(".out.partial-", 0), 0u) << e.path();
  commit_result(target, "next");  // the next run clears the dead run's leftovers
  EXPECT_EQ(entries(root), 1u);
  fs::remove_all(root);
}

// A kill at every state of the commit, with the atomic exchange and with the
// two-rename fallback: at once afterwards the old or the new result is there and
// complete (the fallback's one gap, old moved aside, is undone by the next run),
// and after the next run's start no leftover remains.
TEST(ResultsDirectory, KillAtEveryCommitStepLeavesOldOrNewComplete) {
  using mp::CommitStep;
  for (const bool exchange : {true, false}) {
    for (const CommitStep kill_at :
         {CommitStep::files_synced, CommitStep::locked, CommitStep::swapped, CommitStep::renamed,
          CommitStep::removing_old, CommitStep::done}) {
      SCOPED_TRACE(::testing::Message() << (exchange ? "exchange" : "two renames") << ", step "
                                        << static_cast<int>(kill_at));
      const fs::path root = fresh_dir("kill-step");
      const fs::path target = root / "out";
      commit_result(target, "old");
      const pid_t child = ::fork();
      ASSERT_GE(child, 0);
      if (child == 0) {
        commit_result(target, "new",
                      {.at_step =
                           [kill_at](CommitStep s) {
                             if (s == kill_at) ::kill(::getpid(), SIGKILL);
                           },
                       .without_exchange = !exchange});
        ::_exit(0);
      }
      int status = 0;
      ::waitpid(child, &status, 0);
      const bool reached = WIFSIGNALED(status);
      EXPECT_EQ(reached, exchange ? kill_at != CommitStep::renamed : true);
      // The new result is in place from the exchange, or from the fallback's second rename.
      const bool new_visible = kill_at >= (exchange ? CommitStep::swapped : CommitStep::renamed);
      const std::string expected = new_visible ? "new" : "old";
      if (!exchange && kill_at == CommitStep::swapped)
        EXPECT_FALSE(fs::exists(target));  // the fallback's window: the old result is aside
      else
        EXPECT_EQ(complete_result_content(target), expected);
      {  // the next run starts: leftovers of the dead one are cleared or put back
        mp::ResultsDirectory next(target, {.command = "test"});
      }
      EXPECT_EQ(complete_result_content(target), expected);
      EXPECT_EQ(entries(root), 1u);
      fs::remove_all(root);
    }
  }
}

TEST(ResultsDirectory, ConcurrentCommitsIntoOneFolderTakeTurns) {
  const fs::path root = fresh_dir("concurrent");
  const fs::path target = root / "out";
  constexpr int kRuns = 40;
  pid_t children[2];
  for (int c = 0; c < 2; ++c) {
    children[c] = ::fork();
    ASSERT_GE(children[c], 0);
    if (children[c] == 0) {
      int failures = 0;
      for (int k = 0; k < kRuns; ++k) {
        try {
          commit_result(target, "run " + std::to_string(c) + "." + std::to_string(k));
        } catch (const std::exception&) {
          ++failures;
        }
      }
      ::_exit(failures);
    }
  }
  for (pid_t child : children) {
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "commits that failed";
  }
  const std::string last = complete_result_content(target);
  EXPECT_TRUE(last == "run 0." + std::to_string(kRuns - 1) ||
              last == "run 1." + std::to_string(kRuns - 1))
      << last;
  EXPECT_EQ(entries(root), 1u);
  fs::remove_all(root);
}

TEST(ResultsDirectory, NeverReplacesWhatMicrocompDidNotMake) {
  const fs::path root = fresh_dir("foreign");
  // An existing file: refused, --force or not, and left as it was.
  std::ofstream(root / "notes.txt") << "my notes";
  EXPECT_NE(refusal(root / "notes.txt").find("is a file"), std::string::npos);
  EXPECT_NE(refusal(root / "notes.txt", true).find("is a file"), std::string::npos);
  EXPECT_EQ(slurp(root / "notes.txt"), "my notes");
  // A folder of someone's files: refused without --force, replaced with it.
  fs::create_directories(root / "mydir/sub");
  std::ofstream(root / "mydir/thesis.tex") << "\\chapter{}";
  std::ofstream(root / "mydir/sub/data.bin") << "bytes";
  const std::string message = refusal(root / "mydir");
  EXPECT_NE(message.find("--force"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
  EXPECT_EQ(slurp(root / "mydir/thesis.tex"), "\\chapter{}");
  EXPECT_EQ(slurp(root / "mydir/sub/data.bin"), "bytes");
  EXPECT_EQ(refusal(root / "mydir", true), "");
  EXPECT_EQ(slurp(root / "mydir/thesis.tex"), "\\chapter{}") << "untouched until the commit";
  // An empty folder is taken; a symbolic link is not followed or replaced.
  fs::create_directory(root / "empty");
  commit_result(root / "empty", "x");
  EXPECT_EQ(complete_result_content(root / "empty"), "x");
  fs::create_directory_symlink(root / "mydir", root / "link");
  EXPECT_NE(refusal(root / "link").find("symbolic link"), std::string::npos);
  EXPECT_TRUE(fs::is_symlink(root / "link"));
  fs::remove_all(root);
}

TEST(ResultsDirectory, RefusesBadLocationsBeforeAnyWork) {
  const fs::path root = fresh_dir("locations");
  std::ofstream(root / "notes.txt") << "my notes";
  EXPECT_NE(refusal(root / "notes.txt/out").find("is a file, not a folder"), std::string::npos);
  EXPECT_NE(refusal(root / "notes.txt/a/b").find("is a file, not a folder"), std::string::npos);
  EXPECT_EQ(slurp(root / "notes.txt"), "my notes");
  EXPECT_NE(refusal("").find("empty"), std::string::npos);
  const fs::path cwd = fs::current_path();
  fs::current_path(root);
  EXPECT_NE(refusal(".").find("current folder"), std::string::npos);
  EXPECT_NE(refusal("./").find("current folder"), std::string::npos);
  EXPECT_NE(refusal("..").find("current folder"), std::string::npos);
  EXPECT_NE(refusal(root).find("current folder"), std::string::npos);
  fs::current_path(cwd);
  EXPECT_NE(refusal("/").find("not a place"), std::string::npos);
  EXPECT_NE(refusal(root / std::string(250, 'n')).find("too long"), std::string::npos);
  fs::path deep = root;
  for (int k = 0; k < 40; ++k) deep /= std::string(100, 'd');
  EXPECT_NE(refusal(deep).find("too long"), std::string::npos);
  EXPECT_EQ(entries(root), 1u) << "nothing was created";
  fs::remove_all(root);
}

// An unwritable parent folder is found by making the work folder, before any
// work. Root may write anywhere, so the test drops to an unprivileged user.
TEST(ResultsDirectory, UnwritableParentIsAnInputError) {
  const fs::path root = fresh_dir("unwritable");
  fs::create_directory(root / "locked");
  fs::permissions(root / "locked", fs::perms::owner_read | fs::perms::owner_exec |
                                       fs::perms::group_read | fs::perms::group_exec |
                                       fs::perms::others_read | fs::perms::others_exec);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(10);
    const std::string message = refusal(root / "locked/out");
    ::_exit(message.find("Permission denied") != std::string::npos ? 0 : 11);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: cannot drop privileges, 11: not refused";
  EXPECT_EQ(entries(root / "locked"), 0u);
  fs::permissions(root / "locked", fs::perms::owner_all);
  fs::remove_all(root);
}

TEST(ResultFile, ReplacesItsOwnTableRefusesOthersAndFolders) {
  const fs::path root = fresh_dir("file");
  const fs::path trace = root / "trace.csv";
  const mp::OutputOptions options{.option = "--trace", .command = "simulate"};
  for (const char* content : {"time [s],p [Pa]\n0,1\n", "time [s],p [Pa]\n0,2\n"}) {
    mp::ResultFile f(trace, "time [s]", options);
    mp::write_file(f.path(), content);
    EXPECT_NE(slurp(trace), content);
    f.commit();
    EXPECT_EQ(slurp(trace), content);
  }
  EXPECT_EQ(entries(root), 1u);
  std::ofstream(root / "mine.csv") << "a,b\n1,2\n";
  const auto refused = [&](const fs::path& p, bool force) {
    try {
      mp::OutputOptions o = options;
      o.force = force;
      mp::ResultFile f(p, "time [s]", o);
    } catch (const microcomp::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(root / "mine.csv", false).find("--force"), std::string::npos);
  EXPECT_EQ(refused(root / "mine.csv", true), "");
  EXPECT_EQ(slurp(root / "mine.csv"), "a,b\n1,2\n") << "not replaced without a commit";
  fs::create_directories(root / "dir/sub");
  std::ofstream(root / "dir/sub/keep.txt") << "keep";
  EXPECT_NE(refused(root / "dir", true).find("is a folder"), std::string::npos);
  EXPECT_EQ(slurp(root / "dir/sub/keep.txt"), "keep");
  EXPECT_EQ(entries(root), 3u) << "no hidden sibling left by the refusals";
  fs::remove_all(root);
}

// A full disk: a private tmpfs of 64 KiB in this process's own mount namespace
// (root only; elsewhere the size limit of the process does the same to a file).
TEST(WriteFile, FullDiskIsAWriteErrorNamingTheFile) {
  const fs::path root = fresh_dir("full");
  const std::string big(256 * 1024, 'x');
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const bool tmpfs = ::geteuid() == 0 && ::unshare(CLONE_NEWNS) == 0 &&
                       ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0 &&
                       ::mount("tmpfs", root.c_str(), "tmpfs", 0, "size=64k") == 0;
    if (!tmpfs) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{64 * 1024, 64 * 1024};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    try {
      mp::write_file(root / "big.vtu", big);
    } catch (const microcomp::WriteError& e) {
      const bool names_file = std::string(e.what()).find("big.vtu") != std::string::npos;
      const bool says_why = !e.reason().empty();
      ::_exit(names_file && says_why ? 0 : 12);
    }
    ::_exit(13);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "12: message lacks the file or reason, 13: no error";
  fs::remove_all(root);
}

// FIPS 180-4 / NIST example vectors: "abc", the empty message, and the 448-bit one.
TEST(Sha256, MatchesTheNistExampleDigests) {
  EXPECT_EQ(mp::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(mp::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(mp::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// A one-point curve carries a visible note; a log axis over less than a decade is
// drawn linear; the engineering unit follows the data's magnitude.
TEST(Plot, DegenerateDataIsNotedAndShortLogAxesAreLinear) {
  const auto dir = std::filesystem::temp_directory_path() / "microcomp-test-plot";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "one.csv") << "back_pressure [Pa],flow [kg/s]\n0,3e-7\n";
  std::ofstream(dir / "ratio.csv") << "stages [-],ratio [-]\n1,1.04\n2,1.2\n3,1.5\n";
  mp::render_plot({"one", "one.csv", "t", "back pressure [Pa]", "flow [kg/s]", {{"m", 1, 2}}}, dir);
  mp::render_plot({"ratio", "ratio.csv", "t", "stages", "ratio", {{"r", 1, 2}}, false, true}, dir);
  std::stringstream one, ratio;
  one << std::ifstream(dir / "one.gp").rdbuf();
  ratio << std::ifstream(dir / "ratio.gp").rdbuf();
  EXPECT_NE(one.str().find("note: one point only"), std::string::npos) << one.str();
  EXPECT_NE(one.str().find("set ylabel \"flow [sccm]\""), std::string::npos) << one.str();
  EXPECT_EQ(ratio.str().find("set logscale y"), std::string::npos) << ratio.str();
  EXPECT_EQ(ratio.str().find("note:"), std::string::npos) << ratio.str();
  std::filesystem::remove_all(dir);
}

// Each ladder step against the unit parser: the factor is SI per display unit.
TEST(Plot, DisplayUnitsFollowTheMagnitudeAndConvertExactly) {
  struct Case {
    const char* si;
    double max_abs;
    const char* unit;
  };
  for (const Case& c :
       {Case{"m", 4e-6, "um"}, Case{"m", 12.5e-3, "mm"}, Case{"m", 3e-8, "nm"},
        Case{"Pa", 500.0, "Pa"}, Case{"Pa", 15e3, "kPa"}, Case{"Hz", 5800.0, "kHz"},
        Case{"s", 3e-3, "ms"}, Case{"m^3/s", 1e-9, "uL/min"}, Case{"m^3/s", 3e-8, "mL/min"},
        Case{"kg/s", 6e-7, "sccm"}, Case{"m/V", 5e-8, "nm/V"}, Case{"-", 2.0, "-"}}) {
    const mp::DisplayUnit d = mp::display_unit(c.si, c.max_abs);
    EXPECT_EQ(d.unit, c.unit) << c.si << " " << c.max_abs;
    if (std::string(c.si) == "-") continue;
    // two tables of the same unit factors: round-off of a product and a quotient
    EXPECT_NEAR(d.factor * mp::parse_unit(d.unit).value / mp::parse_unit(c.si).value, 1.0, 1e-12)
        << c.si << " -> " << d.unit;
  }
}
