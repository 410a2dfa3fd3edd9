// Test fixture for the microcomp program: runs it in a scratch folder and
// captures exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "device_text.hpp"
#include "microcomp/pipeline/units.hpp"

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

/// "name [unit]" -> "unit" ("" without brackets; "-" is dimensionless too).
inline std::string bracket_unit(const std::string& label) {
  const auto open = label.rfind('[');
  if (open == std::string::npos || label.empty() || label.back() != ']') return "";
  const std::string unit = label.substr(open + 1, label.size() - open - 2);
  return unit == "-" ? "" : unit;
}

/// Reads back one gnuplot script of a results folder: every series' CSV exists and
/// has the plotted columns; each axis label's unit has the dimension of the CSV
/// column's SI unit, and the script's scale factor is the ratio of the two units
/// (by the unit parser, independently of the plot code); a rescaled axis reads in
/// [0.1, 1e4). Returns the number of series checked.
inline int check_plot_script(const fs::path& script) {
  namespace mp = microcomp::pipeline;
  std::ifstream in(script);
  EXPECT_TRUE(in.good()) << script;
  std::string line, x_label, y_label, plot_line;
  static const std::regex label(R"re(set ([xy])label "(.*)")re");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, label)) (m[1] == "x" ? x_label : y_label) = m[2];
    if (line.rfind("plot ", 0) == 0 && plot_line.empty()) plot_line = line;
  }
  EXPECT_FALSE(plot_line.empty()) << script << ": no plot command";
  static const std::regex series(
      R"re("([^"]+)" using \(\$(\d+)\*([^)]+)\):\(\$(\d+)\*([^)]+)\))re");
  int checked = 0;
  for (auto it = std::sregex_iterator(plot_line.begin(), plot_line.end(), series);
       it != std::sregex_iterator(); ++it, ++checked) {
    const fs::path csv = script.parent_path() / (*it)[1].str();
    EXPECT_TRUE(fs::exists(csv)) << script << ": " << csv;
    std::ifstream data(csv);
    std::string header;
    std::getline(data, header);
    std::vector<std::string> columns;
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
    std::vector<std::vector<double>> values(columns.size());
    for (std::string row; std::getline(data, row);) {
      std::stringstream rs(row);
      std::size_t c = 0;
      for (std::string cell; std::getline(rs, cell, ',') && c < values.size(); ++c)
        values[c].push_back(std::strtod(cell.c_str(), nullptr));
    }
    for (int axis = 0; axis < 2; ++axis) {
      const std::size_t column = std::stoul((*it)[axis == 0 ? 2 : 4]) - 1;
      const double factor = std::stod((*it)[axis == 0 ? 3 : 5]);
      EXPECT_LT(column, columns.size()) << script << ": column " << column + 1 << " of " << csv;
      if (column >= columns.size()) continue;
      const std::string si = bracket_unit(columns[column]);
      const std::string shown = bracket_unit(axis == 0 ? x_label : y_label);
      const mp::Quantity si_unit = mp::parse_unit(si), shown_unit = mp::parse_unit(shown);
      EXPECT_TRUE(si_unit.dimension == shown_unit.dimension)
          << script << ": axis [" << shown << "] plots column '" << columns[column] << "'";
      // the script prints the factor with {:g}: 6 digits, 5e-6 relative
      EXPECT_NEAR(factor / (si_unit.value / shown_unit.value), 1.0, 1e-5)
          << script << ": " << si << " -> " << shown;
      double peak = 0.0;
      for (double v : values[column])
        if (std::isfinite(v)) peak = std::max(peak, std::abs(v) * factor);
      if (factor != 1.0 && peak > 0.0) {  // units chosen to read 1..1000, a decade of slack
        EXPECT_GE(peak, 0.1) << script << ": axis [" << shown << "] reads below 0.1";
        EXPECT_LT(peak, 1e4) << script << ": axis [" << shown << "] reads 1e4 or more";
      }
    }
  }
  EXPECT_GT(checked, 0) << script;
  return checked;
}

/// Every gnuplot script in a folder, read back; returns the script names.
inline std::vector<std::string> check_plot_scripts(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".gp") {
      check_plot_script(e.path());
      names.push_back(e.path().stem().string());
    }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace microcomp::test
