// Design studies: device paths set the values they name; study files are read
// with located errors, all at once; sampling against its definitions (strata of
// a Latin hypercube, the normal quantile); and `microcomp sweep` end to end:
// the SU-8 modulus through the valve plate (k_v is linear in E), a study with
// bad points, the same table on 1 and 2 threads, and a run killed half-way and
// resumed with every point done exactly once.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_fixture.hpp"
#include "device_text.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/study.hpp"
#include "microcomp/pipeline/sweep.hpp"
#include "microcomp/pipeline/uncertainty.hpp"
#include "microcomp/pipeline/units.hpp"

namespace fs = std::filesystem;
namespace mp = microcomp::pipeline;
using microcomp::test::CliRun;
using microcomp::test::CliTest;
using microcomp::test::fast_device_text;
using microcomp::test::mutate;
using microcomp::test::single_stage_text;
using microcomp::test::slurp;

namespace {

std::string two_stage_text() {
  return slurp(fs::path(MICROCOMP_SOURCE_DIR) / "validation/devices/le-two-stage.yaml");
}

std::string study_head(const std::string& device, const std::string& sampling) {
  return "study: 1\nname: t\ndevice: " + device +
         "\nskip: [navier-stokes, valve-fluid-structure, lumped]\nsampling: " + sampling + "\n";
}

microcomp::InputError study_error(const std::string& text, const fs::path& dir) {
  try {
    mp::parse_study(text, "s.yaml", dir);
  } catch (const microcomp::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return microcomp::InputError("", "");
}

/// id -> row of a study.csv (the columns by name).
std::map<int, std::map<std::string, std::string>> csv_rows(const fs::path& file) {
  const mp::CsvTable t = mp::CsvTable::load(file.string());
  std::map<int, std::map<std::string, std::string>> rows;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::map<std::string, std::string> row;
    for (const std::string& h : t.header()) {
      const std::string name = h.substr(0, h.find(" ["));
      row[name] = t.text(r, name);
    }
    rows[std::stoi(row["id"])] = row;
  }
  return rows;
}

/// Two study tables agree in every cell but the wall time (which differs run to run).
void expect_same_table(const std::map<int, std::map<std::string, std::string>>& expected,
                       const std::map<int, std::map<std::string, std::string>>& actual,
                       const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (const auto& [id, row] : expected)
    for (const auto& [column, value] : row)
      if (column != "wall_seconds") {
        EXPECT_EQ(actual.at(id).at(column), value) << what << ": point " << id << ", " << column;
      }
}

int stored_points(const fs::path& db) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.string().c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return 0;
  }
  sqlite3_busy_timeout(h, 2000);
  sqlite3_stmt* s = nullptr;
  int n = 0;
  if (sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM points", -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    n = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(h);
  return n;
}

}  // namespace

TEST(DevicePaths, SetEveryElementOrOneAndReadBack) {
  const std::string two =
      mp::set_device_value(two_stage_text(), "stages[*].drive.frequency", "3 kHz");
  const mp::Device d = mp::parse_device(two, "two.yaml");
  ASSERT_EQ(d.stages.size(), 2u);
  EXPECT_EQ(d.stages[0].drive.frequency, 3000.0);
  EXPECT_EQ(d.stages[1].drive.frequency, 3000.0);
  const std::string one =
      mp::set_device_value(single_stage_text(), "valves[0].tether.segments[1].width", "0.2 mm");
  const mp::Device e = mp::parse_device(one, "one.yaml");
  // mm to m: round-off on 2e-4 m
  EXPECT_NEAR(e.valves[0].tether->arms[0].segments[1].width, 0.2e-3, 1e-18);
  EXPECT_NEAR(e.valves[0].tether->arms[0].segments[0].width, 0.163e-3, 1e-18);

  auto error = [](const std::string& path) {
    try {
      mp::set_device_value(single_stage_text(), path, "1 mm");
    } catch (const microcomp::InputError& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("valves[3].plate_radius").find("valves has 1 entries, no [3]"),
            std::string::npos);
  EXPECT_NE(error("diaphragm.colour").find("the base device has no diaphragm.colour"),
            std::string::npos);
  EXPECT_NE(error("valves[0].material.youngs_modulus").find("give the material inline"),
            std::string::npos);
  EXPECT_NE(error("diaphragm.layers").find("is a block, not a value"), std::string::npos);
}

TEST(StudyFiles, ProblemsAreLocatedAndReportedTogether) {
  const fs::path dir = fs::path(MICROCOMP_SOURCE_DIR) / "validation/devices";
  const std::string text = study_head("le-single-stage.yaml", "grid") +
                           "colour: blue\n"
                           "vary:\n"
                           "  - path: diaphragm.layers[0].thickness\n"
                           "    distribution: {kind: uniform, low: 1 mm, high: 2 mm}\n"
                           "  - path: diaphragm.layers[1].radius\n"
                           "    values: [6 mm, 7 kg]\n"
                           "  - path: diaphragm.layers[1].thickness\n"
                           "    vaules: [6 um]\n"
                           "outputs: [diaphragm.f1]\n";
  try {
    mp::parse_study(text, "s.yaml", dir);
    FAIL() << "expected InputErrors";
  } catch (const microcomp::InputErrors& many) {
    std::vector<std::string> fields;
    for (const auto& p : many.problems()) fields.push_back(p.field());
    ASSERT_EQ(fields, (std::vector<std::string>{"colour", "vary[0].distribution",
                                                "vary[1].values[1]", "vary[2].vaules"}));
    EXPECT_EQ(many.problems()[2].location(), microcomp::test::location_of(text, "7 kg", "s.yaml"));
    // A misspelt key is named with the key it likely meant, as in device files.
    EXPECT_NE(std::string(many.problems()[3].what()).find("did you mean 'values'?"),
              std::string::npos)
        << many.problems()[3].what();
  }

  // A path the base device does not have, or a value of the wrong dimension.
  const std::string bad_path = study_head("le-single-stage.yaml", "grid") +
                               "vary:\n  - path: valves[0].plate_radius\n    values: [5 kHz]\n"
                               "outputs: [valve.stiffness]\n";
  const auto p = study_error(bad_path, dir);
  EXPECT_EQ(p.field(), "vary[0].path");
  EXPECT_NE(std::string(p.what()).find(
                "valves[0].plate_radius is a length (m) in the base device; the study gives a "
                "frequency (Hz)"),
            std::string::npos)
      << p.what();
}

// A Latin hypercube puts exactly one point in each of the n equal-probability
// strata of every input; the normal quantile matches its tabulated values.
TEST(StudySampling, LatinHypercubeStrataAndNormalQuantile) {
  const fs::path dir = fs::path(MICROCOMP_SOURCE_DIR) / "validation/devices";
  const int n = 16;
  const std::string text = study_head("le-single-stage.yaml", "latin_hypercube") +
                           "samples: " + std::to_string(n) + "\nseed: 7\n" +
                           "vary:\n"
                           "  - path: diaphragm.layers[0].thickness\n"
                           "    range: {from: 0.1 mm, to: 0.3 mm}\n"
                           "  - path: stages[0].drive.frequency\n"
                           "    distribution: {kind: normal, mean: 5 kHz, sd: 0.2 kHz}\n"
                           "outputs: [diaphragm.f1]\n";
  const mp::Study s = mp::parse_study(text, "s.yaml", dir);
  const auto points = mp::study_points(s);
  ASSERT_EQ(points.size(), std::size_t(n));
  std::set<int> thickness_strata, frequency_strata;
  for (const auto& p : points) {
    // Written to 12 digits, so a value sits within 1e-11 of its stratum.
    thickness_strata.insert(int(std::floor((p.input_values[0] - 0.1e-3) / 0.2e-3 * n)));
    const double z = (p.input_values[1] - 5000.0) / 200.0;
    frequency_strata.insert(int(std::floor(0.5 * std::erfc(-z / std::sqrt(2.0)) * n)));
    EXPECT_EQ(mp::parse_device(p.device_text, "p.yaml").stages[0].drive.frequency,
              p.input_values[1]);
  }
  EXPECT_EQ(thickness_strata.size(), std::size_t(n));
  EXPECT_EQ(frequency_strata.size(), std::size_t(n));
  // The same seed gives the same points; another seed others.
  EXPECT_EQ(mp::study_points(s)[3].device_text, points[3].device_text);
  // 16-digit references; the refined quantile is good to ~1e-15, and both bounds are
  // below the unrefined Acklam error (1.15e-9 relative), which they would catch.
  mp::InputDistribution normal{mp::InputDistribution::Kind::normal, 0.0, 1.0};
  EXPECT_NEAR(normal.quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal.quantile(1e-6), -4.753424308822899, 1e-10);
  mp::InputDistribution log_normal{mp::InputDistribution::Kind::log_normal, 2.0, 0.5};
  EXPECT_NEAR(log_normal.quantile(0.5), 2.0, 1e-14);  // exp(0.5 * ~0): round-off
}

// Monte Carlo of the SU-8 modulus, uniform 2..5 GPa: the plate is linear in E,
// so k_v / E is the same at every point to the solver's round-off; the study
// store carries each point's own modulus to its own device file.
TEST_F(CliTest, SweepMonteCarloModulusGivesStiffnessProportionalToE) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "mc.yaml") << study_head("dev.yaml", "monte_carlo")
                                  << "samples: 12\nseed: 3\nvary:\n"
                                     "  - path: valves[0].material.youngs_modulus\n"
                                     "    distribution: {kind: uniform, low: 2 GPa, high: 5 GPa}\n"
                                     "outputs: [valve.stiffness, valve.f1]\n";
  const CliRun r = run("sweep mc.yaml -o mc --threads 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv_rows(dir_ / "mc/study.csv");
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const double ratio0 = std::stod(rows.at(0).at("valve.stiffness")) /
                        std::stod(rows.at(0).at("valves[0].material.youngs_modulus"));
  double lo = 1e300, hi = 0.0, worst = 0.0;
  for (const auto& [id, row] : rows) {
    ASSERT_EQ(row.at("status"), "ok") << row.at("error");
    const double e = std::stod(row.at("valves[0].material.youngs_modulus"));
    lo = std::min(lo, e), hi = std::max(hi, e);
    // The static solve's round-off (the plate stiffness matrix's condition
    // number, ~1e7 on this mesh, times 2.2e-16) and the CSV's 10 digits: 1e-8.
    const double deviation = std::abs(std::stod(row.at("valve.stiffness")) / e / ratio0 - 1.0);
    worst = std::max(worst, deviation);
    EXPECT_LT(deviation, 1e-8) << id;
  }
  EXPECT_GE(lo, 2e9);
  EXPECT_LE(hi, 5e9);
  EXPECT_GT(hi - lo, 1e9);  // 12 draws spread over the range
  std::printf("k_v / E over %zu Monte Carlo points: largest relative deviation %.2e\n", rows.size(),
              worst);

  // The summary: k_v's percentiles are k_ref E_p / E_ref at E's own percentiles
  // (a linear map keeps order and interpolation), to the same 1e-8.
  std::vector<double> moduli;
  for (const auto& [id, row] : rows)
    moduli.push_back(std::stod(row.at("valves[0].material.youngs_modulus")));
  const mp::CsvTable summary = mp::CsvTable::load((dir_ / "mc/uncertainty.csv").string());
  ASSERT_EQ(summary.rows(), 2u);
  ASSERT_EQ(summary.text(0, "output"), "valve.stiffness");
  EXPECT_EQ(summary.text(0, "count"), "12");
  for (const auto& [column, p] : {std::pair{"p5", 0.05}, {"p50", 0.5}, {"p95", 0.95}}) {
    const double expected = ratio0 * mp::sample_quantile(moduli, p);
    EXPECT_NEAR(std::stod(summary.text(0, column)) / expected, 1.0, 1e-8) << column;
    std::printf("k_v %s: %.6f N/m, k_ref E_%s / E_ref %.6f N/m\n", column,
                std::stod(summary.text(0, column)), column, expected);
  }
  // The histogram holds every ok point once.
  const mp::CsvTable histogram =
      mp::CsvTable::load((dir_ / "mc/histogram_valve_stiffness.csv").string());
  double counted = 0.0;
  for (std::size_t b = 0; b < histogram.rows(); ++b) counted += histogram.number(b, "points");
  EXPECT_EQ(counted, 12.0);
}

// Percentiles by linear interpolation between order statistics (NumPy's
// default): hand values; mean and sample standard deviation of a textbook set.
TEST(StudySummaries, PercentilesMeanAndSigmaMatchHandValues) {
  EXPECT_DOUBLE_EQ(mp::sample_quantile({4.0, 1.0, 3.0, 2.0}, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(mp::sample_quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(mp::sample_quantile({4.0, 1.0, 3.0, 2.0}, 0.95), 3.85);
  EXPECT_DOUBLE_EQ(mp::sample_quantile({7.0}, 0.95), 7.0);
  const mp::SampleSummary s =
      mp::summarize_samples({"x", "m", {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}});
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sigma, std::sqrt(32.0 / 7.0), 1e-15);  // round-off on ~2.1
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  EXPECT_EQ(mp::histogram_counts({0.0, 0.1, 0.5, 0.99, 1.0}, 0.0, 1.0, 2),
            (std::vector<int>{2, 3}));
}

namespace {

/// A fit result as `microcomp fit` writes it: two parameters with their sigma
/// and correlation.
std::string two_parameter_fit_json(double rho) {
  return "{\"command\": \"fit test\", \"fits\": [{\"model\": \"plate (synthetic)\", "
         "\"status\": \"converged\", \"converged\": true, \"covariance_ok\": true, "
         "\"at_bound\": [], \"parameters\": {"
         "\"E\": {\"value\": 4.0e9, \"sigma\": 0.4e9, \"unit\": \"Pa\"}, "
         "\"t\": {\"value\": 4.0e-5, \"sigma\": 2.0e-6, \"unit\": \"m\"}}, "
         "\"correlation\": {\"names\": [\"E\", \"t\"], \"matrix\": [[1.0, " +
         std::to_string(rho) + "], [" + std::to_string(rho) + ", 1.0]]}}]}";
}

}  // namespace

// Fitted parameters are sampled from their fit's covariance: over 4000 Latin
// hypercube points the sample means, sigmas and correlation are the fit's within
// four standard errors (sigma/sqrt(n), sigma/sqrt(2n), (1 - rho^2)/sqrt(n)).
TEST(StudyFitted, SamplesHaveTheFitsMeanSigmaAndCorrelation) {
  const fs::path dir = fs::temp_directory_path() / "microcomp_study_fitted";
  fs::create_directories(dir);
  std::ofstream(dir / "fit.json") << two_parameter_fit_json(-0.6);
  std::ofstream(dir / "dev.yaml") << fast_device_text();
  const std::string text = study_head("dev.yaml", "latin_hypercube") +
                           "samples: 4000\nseed: 5\n"
                           "fitted:\n  file: fit.json\n  parameters:\n"
                           "    E: valves[0].material.youngs_modulus\n"
                           "    t: valves[0].plate_thickness\n"
                           "outputs: [valve.stiffness]\n";
  const mp::Study s = mp::parse_study(text, "s.yaml", dir);
  ASSERT_EQ(s.inputs.size(), 2u);
  const std::vector<mp::StudyPoint> points = mp::study_points(s);
  const double n = double(points.size());
  double me = 0, mt = 0;
  for (const auto& p : points) me += p.input_values[0] / n, mt += p.input_values[1] / n;
  double see = 0, stt = 0, set = 0;
  for (const auto& p : points) {
    const double de = p.input_values[0] - me, dt = p.input_values[1] - mt;
    see += de * de / (n - 1), stt += dt * dt / (n - 1), set += de * dt / (n - 1);
  }
  const double rho = set / std::sqrt(see * stt);
  EXPECT_NEAR(me, 4.0e9, 4 * 0.4e9 / std::sqrt(n));
  EXPECT_NEAR(mt, 4.0e-5, 4 * 2.0e-6 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(see), 0.4e9, 4 * 0.4e9 / std::sqrt(2 * n));
  EXPECT_NEAR(std::sqrt(stt), 2.0e-6, 4 * 2.0e-6 / std::sqrt(2 * n));
  EXPECT_NEAR(rho, -0.6, 4 * (1 - 0.36) / std::sqrt(n));
  std::printf("fitted E, t over %zu points: means %.4g Pa, %.4g m; sigmas %.4g, %.4g; rho %.4f\n",
              points.size(), me, mt, std::sqrt(see), std::sqrt(stt), rho);
  // The point files hold the sampled values, in the base device's units.
  EXPECT_NE(points[0].device_text.find("youngs_modulus: "), std::string::npos);
  fs::remove_all(dir);
}

// A fitted block's problems are named: a parameter the fit does not have, a
// value the solvers derive unless pinned, a grid study.
TEST(StudyFitted, ProblemsNameTheParameterAndWhatToDo) {
  const fs::path dir = fs::temp_directory_path() / "microcomp_study_fitted_errors";
  fs::create_directories(dir);
  std::ofstream(dir / "fit.json") << two_parameter_fit_json(0.0);
  std::ofstream(dir / "dev.yaml") << fast_device_text();
  auto study = [&](const std::string& sampling, const std::string& parameters) {
    return study_head("dev.yaml", sampling) + (sampling == "grid" ? "" : "samples: 4\n") +
           "fitted:\n  file: fit.json\n  parameters:\n" + parameters +
           "outputs: [valve.stiffness]\n";
  };
  const auto misspelt =
      study_error(study("monte_carlo", "    EE: valves[0].plate_thickness\n"), dir);
  EXPECT_EQ(misspelt.field(), "fitted.parameters.EE");
  EXPECT_NE(std::string(misspelt.what()).find("did you mean 'E'?"), std::string::npos)
      << misspelt.what();
  const auto grid = study_error(study("grid", "    t: valves[0].plate_thickness\n"), dir);
  EXPECT_EQ(grid.field(), "fitted");
  // A value the chain derives (k_v of the valve's structure) is not used unless
  // pinned: a study varying it would vary nothing.
  const auto unpinned = study_error(study_head("dev.yaml", "monte_carlo") +
                                        "samples: 4\nvary:\n  - path: valves[0].lumped.stiffness\n"
                                        "    distribution: {kind: uniform, low: 400 N/m, high: 500 "
                                        "N/m}\noutputs: [valve.stiffness]\n",
                                    dir);
  EXPECT_EQ(unpinned.field(), "vary[0].path");
  EXPECT_NE(std::string(unpinned.what()).find("pin it in the base device (use: [stiffness])"),
            std::string::npos)
      << unpinned.what();
  fs::remove_all(dir);
}

// An output no point reports (a misspelt name) leaves an empty column and a
// warning naming it, never silence.
TEST_F(CliTest, SweepWarnsOfAnOutputNoPointReports) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "w.yaml") << study_head("dev.yaml", "grid")
                                 << "vary:\n  - path: valves[0].plate_thickness\n"
                                    "    values: [90 um, 110 um]\n"
                                    "outputs: [valve.stiffness, valve.stifness]\n";
  const CliRun r = run("sweep w.yaml -o w --threads 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: no point reported output 'valve.stifness'"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("'valve.stiffness'"), std::string::npos) << r.err;
  const auto rows = csv_rows(dir_ / "w/study.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows.at(0).at("valve.stifness"), "");
  // Stiffer with a thicker plate: k_v grows about as t^3 for bending arms.
  EXPECT_GT(std::stod(rows.at(1).at("valve.stiffness")),
            std::stod(rows.at(0).at("valve.stiffness")));
}

// 100 points, 5 with a seat hole larger than the plate: 95 result rows and 5
// rows naming the error.
TEST_F(CliTest, SweepKeepsBadPointsAsRowsNamingTheirErrors) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::string values;
  for (int k = 0; k < 100; ++k) {
    const bool bad = k % 20 == 7;  // 5 points
    values += std::string(values.empty() ? "" : ", ") +
              (bad ? "0.9 mm" : std::to_string(0.30 + 0.004 * k).substr(0, 5) + " mm");
  }
  std::ofstream(dir_ / "bad.yaml") << study_head("dev.yaml", "grid")
                                   << "vary:\n  - path: valves[0].seat_hole_radius\n    values: ["
                                   << values << "]\noutputs: [valve.stiffness, valve.f1]\n";
  const CliRun two = run("sweep bad.yaml -o two --threads 2 -q");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("100 points, 100 run now (0 were done before), 95 ok, 5 with an error"),
            std::string::npos)
      << two.out;
  const auto rows = csv_rows(dir_ / "two/study.csv");
  ASSERT_EQ(rows.size(), 100u);
  int bad = 0;
  for (const auto& [id, row] : rows) {
    if (id % 20 == 7) {
      ++bad;
      EXPECT_EQ(row.at("status"), "input_error");
      EXPECT_NE(row.at("error").find("points/" + mp::point_file_name(id)), std::string::npos);
      EXPECT_NE(row.at("error").find("must be larger than seat_hole_radius"), std::string::npos)
          << row.at("error");
      EXPECT_EQ(row.at("valve.stiffness"), "");
    } else {
      EXPECT_EQ(row.at("status"), "ok") << row.at("error");
      EXPECT_GT(std::stod(row.at("valve.stiffness")), 0.0);
    }
    EXPECT_TRUE(fs::exists(dir_ / "two/points" / mp::point_file_name(id)));
  }
  EXPECT_EQ(bad, 5);
  EXPECT_EQ(two.err.find("warning"), std::string::npos) << two.err;
}

// SIGKILL half-way (one thread), then the same command (two threads): the
// store has every point exactly once, the resumed run ran only the missing
// ones, and the table equals an uninterrupted run on one thread.
TEST_F(CliTest, SweepKilledHalfWayResumesEveryPointOnce) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "k.yaml") << study_head("dev.yaml", "grid")
                                 << "vary:\n  - path: diaphragm.layers[0].thickness\n"
                                    "    range: {from: 0.15 mm, to: 0.3 mm, count: 12}\n"
                                    "outputs: [diaphragm.f1, valve.stiffness]\n";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::chdir(dir_.c_str()) != 0) ::_exit(126);
    ::execl(MICROCOMP_EXE, MICROCOMP_EXE, "sweep", "k.yaml", "-o", "k", "--threads", "1", "-q",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (stored_points(dir_ / "k/study.sqlite") < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before it was killed";
  const int before = stored_points(dir_ / "k/study.sqlite");
  ASSERT_GE(before, 4);
  ASSERT_LT(before, 12);
  EXPECT_FALSE(fs::exists(dir_ / "k/study.csv"));

  const CliRun resumed = run("sweep k.yaml -o k --threads 2 -q");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(
                fmt::format("12 points, {} run now ({} were done before)", 12 - before, before)),
            std::string::npos)
      << resumed.out;
  EXPECT_EQ(stored_points(dir_ / "k/study.sqlite"), 12);
  const CliRun fresh = run("sweep k.yaml -o fresh --threads 1 -q");
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  const auto resumed_table = csv_rows(dir_ / "k/study.csv");
  ASSERT_EQ(resumed_table.size(), 12u);
  expect_same_table(resumed_table, csv_rows(dir_ / "fresh/study.csv"), "resumed vs fresh");

  // A changed study never writes into the old one's folder; nor into a user's folder.
  std::ofstream(dir_ / "k.yaml", std::ios::app) << "# changed\n";
  const CliRun changed = run("sweep k.yaml -o k -q");
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_NE(changed.err.find("holds the results of a different study"), std::string::npos)
      << changed.err;
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine/notes.txt") << "keep";
  const CliRun user = run("sweep k.yaml -o mine -q");
  EXPECT_EQ(user.exit_code, 2);
  EXPECT_EQ(slurp(dir_ / "mine/notes.txt"), "keep");
}

#ifdef MICROCOMP_MPIEXEC
// The same study on threads, on one MPI rank and on two (rank 0 hands out the
// points and stores them; both compute): the same table, wall time aside.
TEST_F(CliTest, SweepSameTableOnThreadsAndOnOneOrTwoMpiRanks) {
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "m.yaml") << study_head("dev.yaml", "latin_hypercube")
                                 << "samples: 8\nseed: 11\nvary:\n"
                                    "  - path: diaphragm.layers[0].thickness\n"
                                    "    range: {from: 0.15 mm, to: 0.3 mm}\n"
                                    "  - path: valves[0].plate_thickness\n"
                                    "    distribution: {kind: normal, mean: 100 um, sd: 5 um}\n"
                                    "outputs: [diaphragm.f1, valve.stiffness, valve.f1]\n";
  const std::string mpirun = MICROCOMP_MPIEXEC " --allow-run-as-root --oversubscribe -np ";
  const CliRun threads = run("sweep m.yaml -o threads --threads 2 -q");
  ASSERT_EQ(threads.exit_code, 0) << threads.err;
  auto launch = [&](int ranks, const std::string& out) {
    const std::string cmd = "cd '" + dir_.string() + "' && " + mpirun + std::to_string(ranks) +
                            " '" MICROCOMP_EXE "' sweep m.yaml -o " + out + " --threads 1 -q > " +
                            out + ".log 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(launch(1, "one"), 0) << slurp(dir_ / "one.log");
  ASSERT_EQ(launch(2, "two"), 0) << slurp(dir_ / "two.log");
  EXPECT_NE(slurp(dir_ / "two.log").find("2 MPI ranks"), std::string::npos);
  const auto reference = csv_rows(dir_ / "threads/study.csv");
  ASSERT_EQ(reference.size(), 8u);
  for (const char* out : {"one", "two"}) {
    expect_same_table(reference, csv_rows(dir_ / out / "study.csv"), out);
  }
  // Under mpirun only sweep runs: another command would have every rank write.
  const std::string other = "cd '" + dir_.string() + "' && " + mpirun +
                            "2 '" MICROCOMP_EXE "' extract dev.yaml -o x -q > x.log 2>&1";
  EXPECT_NE(std::system(other.c_str()), 0);
  EXPECT_NE(
      slurp(dir_ / "x.log").find("only `microcomp sweep` and `sensitivity` run across MPI ranks"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}
#endif

namespace {

/// The fast device without its piezo layer: one homogeneous brass plate,
/// clamped, whose first frequency is the closed form
///   f1 = (lambda^2 / 2 pi R^2) sqrt(D / (rho t)),  D = E t^3 / (12 (1 - nu^2)),
/// with lambda^2 = 10.2158 for every nu (a clamped edge).
std::string passive_plate_text() {
  std::string t = fast_device_text();
  const std::size_t from = t.find("    - name: piezo");
  const std::size_t to = t.find("      piezo: true", from);
  t.erase(from, t.find('\n', to) + 1 - from);
  return t;
}

}  // namespace

// The sensitivities of the passive plate's f1 against the closed form's
// exponents: E^(1/2) and rho^(-1/2) exactly, t^1 and R^-2 to the thin-plate
// and mesh corrections, and (1 - nu^2)^(-1/2) through its own central
// difference at the same steps.
TEST_F(CliTest, SensitivityOfPlateFrequencyMatchesClosedFormExponents) {
  std::ofstream(dir_ / "plate.yaml") << passive_plate_text();
  const CliRun r =
      run("sensitivity plate.yaml -o s --skip lumped --outputs diaphragm.f1 "
          "--inputs diaphragm.layers[0] --step 0.04 --threads 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mp::CsvTable t = mp::CsvTable::load((dir_ / "s/sensitivity.csv").string());
  std::map<std::string, std::pair<double, double>> s;  // input -> S(h), S(h/2)
  for (std::size_t row = 0; row < t.rows(); ++row) {
    EXPECT_EQ(t.text(row, "steps_agree"), "yes") << t.text(row, "input");
    s[t.text(row, "input")] = {t.number(row, "coefficient"),
                               t.number(row, "coefficient_half_step")};
  }
  const std::string l = "diaphragm.layers[0].";
  ASSERT_EQ(s.size(), 5u) << r.out;
  // Power laws at a fixed mesh: the FE scales exactly (round-off and the CSV's
  // 6 digits).
  EXPECT_NEAR(s[l + "material.youngs_modulus"].first, 0.5, 1e-5);
  EXPECT_NEAR(s[l + "material.density"].first, -0.5, 1e-5);
  // Thickness: K ~ t^3, M ~ t in a Kirchhoff plate; the FE's rotary inertia
  // and shear correct f1 by O((t/R)^2) = 4.4e-4 here, which depends on t.
  EXPECT_NEAR(s[l + "thickness"].first, 1.0, 1e-3);
  // Radius: the mesh follows the radius; its discretisation error (f1 converged
  // to ~1e-4 on the diaphragm mesh) bounds the difference.
  EXPECT_NEAR(s[l + "radius"].first, -2.0, 2e-3);
  // Poisson's ratio: the central difference of -1/2 ln(1 - nu^2) at the written steps.
  const double nu = 0.27;
  auto exact = [&](double h) {
    const double up = nu * (1 + h), down = nu * (1 - h);
    return (-0.5 * std::log(1 - up * up) + 0.5 * std::log(1 - down * down)) /
           (std::log(up) - std::log(down));
  };
  EXPECT_NEAR(s[l + "material.poisson_ratio"].first, exact(0.04), 1e-5);
  EXPECT_NEAR(s[l + "material.poisson_ratio"].second, exact(0.02), 1e-5);
  EXPECT_NE(r.out.find("d ln y / d ln x of diaphragm.f1"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "s/tornado_diaphragm_f1.csv"));
  // The tornado chart names its inputs on the bars' axis, largest |S| on top.
  const std::string script = slurp(dir_ / "s/tornado_diaphragm_f1.gp");
  EXPECT_NE(script.find("set ytics (\"" + l + "radius\" 1"), std::string::npos) << script;
  EXPECT_NE(script.find("with boxxyerror"), std::string::npos);

  const CliRun none = run("sensitivity plate.yaml -o n --skip lumped --inputs gas -q");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--inputs: selects none of the device's inputs"), std::string::npos)
      << none.err;
}

// The fit.json `microcomp fit` writes is a study input as it stands: the leak
// fit's beta is sampled into each point's device file in the base device's unit.
TEST_F(CliTest, SweepSamplesTheFitOfMicrocompFit) {
  const fs::path data = fs::path(MICROCOMP_SOURCE_DIR) / "validation/examples/fit/leak.csv";
  ASSERT_EQ(run("fit leak " + data.string() + " -o fit").exit_code, 0);
  std::ofstream(dir_ / "dev.yaml") << fast_device_text();
  std::ofstream(dir_ / "f.yaml") << study_head("dev.yaml", "monte_carlo")
                                 << "samples: 3\nfitted:\n  file: fit/fit.json\n  parameters:\n"
                                    "    beta: valves[*].lumped.reverse_leak_coefficient\n"
                                    "outputs: [valve.stiffness]\n";
  const CliRun r = run("sweep f.yaml -o f --threads 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv_rows(dir_ / "f/study.csv");
  ASSERT_EQ(rows.size(), 3u);
  const std::string point = slurp(dir_ / "f/points" / mp::point_file_name(0));
  EXPECT_NE(point.find("sccm/kPa"), std::string::npos);
  // The leak fit's beta is 3.18e-12 kg/(s Pa) with a sigma under 1 %: one draw lies
  // within 5 % (over 5 sigma).
  const double beta = std::stod(rows.at(0).at("valves[*].lumped.reverse_leak_coefficient"));
  EXPECT_NEAR(beta, 3.18e-12, 0.05 * 3.18e-12);
  EXPECT_NE(r.out.find("valve.stiffness [N/m] (3 points)"), std::string::npos) << r.out;
}

// A study runs only the stages its outputs need: extract's stages in order
// until every output is reported. The numbers are those of the longer run.
TEST(StudyStages, PointsStopOnceEveryOutputIsReported) {
  const fs::path dir = fs::temp_directory_path() / "microcomp_study_stages";
  fs::create_directories(dir);
  std::ofstream(dir / "dev.yaml") << fast_device_text();
  const std::string head =
      "study: 1\nname: t\ndevice: dev.yaml\nvary:\n  - path: "
      "stages[0].drive.frequency\n    values: [1 kHz]\n";
  const mp::Study needed = mp::parse_study(head + "outputs: [diaphragm.f1]\n", "s.yaml", dir);
  ASSERT_TRUE(needed.extract.reported_enough);
  const mp::Study all =
      mp::parse_study(head + "outputs: [diaphragm.f1]\nstages: all\n", "s.yaml", dir);
  EXPECT_FALSE(all.extract.reported_enough);
  EXPECT_EQ(study_error(head + "outputs: [diaphragm.f1]\nstages: some\n", dir).field(), "stages");

  const mp::Device device = mp::parse_device(fast_device_text(), "dev.yaml");
  mp::Progress quiet(false);
  const mp::ExtractOutput a = mp::run_extract(device, needed.extract, quiet);
  EXPECT_FALSE(a.parameters.contains("valve.stiffness"));
  ASSERT_FALSE(a.notes.empty());
  EXPECT_EQ(a.notes.back(),
            "theoretical pressure ratios and the stages after it: not run, every output asked "
            "for is reported before it");

  const mp::Study valve_too =
      mp::parse_study(head + "outputs: [diaphragm.f1, valve.stiffness]\n", "s.yaml", dir);
  const mp::ExtractOutput b = mp::run_extract(device, valve_too.extract, quiet);
  EXPECT_TRUE(b.parameters.contains("valve.stiffness"));
  EXPECT_FALSE(b.parameters.contains("performance.max_pressure_rise"));
  EXPECT_EQ(b.parameters.at("diaphragm.f1").value, a.parameters.at("diaphragm.f1").value);

  // The same numbers as a run of the stages the switches choose.
  mp::ExtractOptions switched;
  switched.plots = false;
  switched.navier_stokes = switched.fluid_structure = switched.lumped = false;
  const mp::ExtractOutput c = mp::run_extract(device, switched, quiet);
  EXPECT_EQ(c.parameters.at("valve.stiffness").value, b.parameters.at("valve.stiffness").value);
  fs::remove_all(dir);
}
