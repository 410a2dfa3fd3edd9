// A full disk at every size: each command writes its result onto a tmpfs of
// a few sizes from almost nothing to room to spare, and afterwards there is
// either a complete committed result (every listed file as long as listed,
// every file of its kind whole: JSON parses, CSV rows full, VTU closed, PNG with
// its IEND chunk, SVG closed) or none at all, with exit 3 (or 2) and a one-line
// message naming the file that could not be written.
//
// The tmpfs is mounted in this test process's own mount namespace (root only);
// elsewhere the file-size limit of the process (RLIMIT_FSIZE) makes the writes
// fail instead.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.hpp"
#include "device_text.hpp"

namespace fs = std::filesystem;
using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::slurp;

namespace {

constexpr std::uintmax_t kPage = 4096;  // tmpfs allocates whole pages

/// Bytes a folder's (or file's) content takes on tmpfs: each file in whole pages.
std::uintmax_t footprint(const fs::path& p) {
  const auto pages = [](std::uintmax_t bytes) { return (bytes + kPage - 1) / kPage * kPage; };
  if (fs::is_regular_file(p)) return pages(fs::file_size(p));
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(p))
    if (e.is_regular_file()) total += pages(e.file_size());
  return total;
}

/// Why the file is not whole for its kind, or "" if it is.
std::string incomplete_because(const fs::path& file) {
  const std::string text = slurp(file);
  const std::string ext = file.extension().string();
  const std::string tail = text.substr(text.size() - std::min<std::size_t>(text.size(), 16));
  if (ext == ".json") {
    if (!nlohmann::json::accept(text)) return "JSON does not parse";
  } else if (ext == ".csv") {
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    const auto commas = std::count(line.begin(), line.end(), ',');
    while (std::getline(in, line))
      if (std::count(line.begin(), line.end(), ',') != commas) return "a CSV row is cut";
    if (text.empty() || text.back() != '\n') return "the CSV ends mid-line";
  } else if (ext == ".vtu") {
    if (!text.ends_with("</VTKFile>\n")) return "the VTU is not closed";
  } else if (ext == ".png") {
    if (tail.find("IEND") == std::string::npos) return "the PNG has no IEND chunk";
  } else if (ext == ".svg") {
    if (tail.find("</svg>") == std::string::npos) return "the SVG is not closed";
  } else if (ext == ".gp") {
    if (text.empty() || text.back() != '\n') return "the script ends mid-line";
  }
  return "";
}

}  // namespace

class FullDiskTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    tmpfs_ = ::geteuid() == 0 && ::unshare(CLONE_NEWNS) == 0 &&
             ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0;
    std::cout << (tmpfs_ ? "full disk: a tmpfs of each size\n"
                         : "full disk: RLIMIT_FSIZE of each size (no mount permitted)\n");
  }

  /// Runs `args` (which write below "disk/") with `bytes` of room; the result
  /// is checked before the room goes away. Returns true if a result was committed.
  bool run_with_room(const std::string& args, const std::string& output, std::uintmax_t bytes) {
    SCOPED_TRACE(::testing::Message() << "room " << bytes << " bytes: " << args);
    const fs::path disk = dir_ / "disk";
    fs::create_directories(disk);
    std::string command = args;
    if (tmpfs_) {
      const std::string size = "size=" + std::to_string(bytes);
      EXPECT_EQ(::mount("tmpfs", disk.c_str(), "tmpfs", 0, size.c_str()), 0);
    } else {
      command = "--version >/dev/null; trap '' XFSZ; prlimit --fsize=" + std::to_string(bytes) +
                " '" MICROCOMP_EXE "' " + args;
    }
    const CliRun r = run(command);
    const fs::path target = disk / output;
    const bool committed = fs::exists(target);
    if (committed)
      expect_complete(r, target);
    else
      expect_nothing_committed(r, disk);
    if (tmpfs_) {
      EXPECT_EQ(::umount2(disk.c_str(), MNT_DETACH), 0);
    }
    fs::remove_all(disk);
    return committed;
  }

  void expect_complete(const CliRun& r, const fs::path& target) const {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    if (fs::is_regular_file(target)) {  // a single-file result
      EXPECT_EQ(incomplete_because(target), "");
      return;
    }
    const auto manifest = nlohmann::json::parse(slurp(target / "manifest.json"));
    std::size_t listed = 0;
    for (const auto& f : manifest["files"]) {
      const fs::path file = target / f["name"].get<std::string>();
      ++listed;
      EXPECT_EQ(fs::file_size(file), f["bytes"].get<std::uintmax_t>()) << file;
      EXPECT_EQ(incomplete_because(file), "") << file;
    }
    std::size_t present = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(target)) ++present;
    EXPECT_EQ(present, listed + 1) << "every file is in the manifest";
  }

  void expect_nothing_committed(const CliRun& r, const fs::path& disk) const {
    EXPECT_TRUE(r.exit_code == 3 || r.exit_code == 2) << r.exit_code << ": " << r.err;
    ASSERT_FALSE(r.err.empty());
    // Warnings of the computation may come first; the error is one line, the last.
    const std::string last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
    EXPECT_NE(last.find("microcomp: "), std::string::npos) << r.err;
    EXPECT_TRUE(last.find("No space left on device") != std::string::npos ||
                last.find("File too large") != std::string::npos ||
                last.find("file size limit") != std::string::npos)
        << last;
    EXPECT_NE(last.find("disk/"), std::string::npos) << "names the file: " << last;
    std::size_t left = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(disk)) ++left;
    EXPECT_EQ(left, 0u) << "no work files left behind";
  }

  /// The command at each fraction of its result's footprint, and with room to
  /// spare: the smallest room commits nothing, the largest commits it whole.
  void sweep(const std::string& args, const std::string& output,
             const std::vector<double>& fractions) {
    const CliRun reference = run(args);  // on the real disk, for the footprint
    ASSERT_EQ(reference.exit_code, 0) << reference.err;
    const std::uintmax_t full = footprint(dir_ / "disk" / output);
    fs::remove_all(dir_ / "disk");
    std::vector<bool> committed;
    for (double f : fractions)
      committed.push_back(
          run_with_room(args, output, std::max<std::uintmax_t>(kPage, f * full) / kPage * kPage));
    committed.push_back(run_with_room(args, output, 2 * full + 16 * kPage));
    EXPECT_FALSE(committed.front()) << "the smallest room holds no result";
    EXPECT_TRUE(committed.back()) << "room to spare holds the whole result";
    std::cout << args << ": footprint " << full << " bytes; committed at";
    for (std::size_t k = 0; k < fractions.size(); ++k)
      std::cout << " " << fractions[k] << "x:" << (committed[k] ? "yes" : "no");
    std::cout << " 2x:" << (committed.back() ? "yes" : "no") << "\n";
  }

  bool tmpfs_ = false;
};

TEST_F(FullDiskTest, Extract) {
  sweep("extract -o disk/out -q --no-navier-stokes", "out", {0.02, 0.35, 0.7, 0.95});
}

TEST_F(FullDiskTest, Mesh) { sweep("mesh -o disk/out", "out", {0.02, 0.2, 0.4, 0.6, 0.8, 0.98}); }

TEST_F(FullDiskTest, Fit) {
  sweep("fit leak '" MICROCOMP_SOURCE_DIR "/validation/examples/fit/leak.csv' -o disk/out", "out",
        {0.02, 0.3, 0.6, 0.9});
}

TEST_F(FullDiskTest, LossFactors) {
  sweep("loss-factors --heights '10 um' --pressures '1 kPa' '2 kPa' -q -o disk/out", "out",
        {0.02, 0.3, 0.6, 0.9});
}

TEST_F(FullDiskTest, SimulateTrace) {
  sweep("simulate --cycles 1 --samples 200 --trace disk/trace.csv", "trace.csv",
        {0.02, 0.3, 0.6, 0.9});
}
