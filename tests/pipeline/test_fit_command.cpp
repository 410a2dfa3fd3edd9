// `microcomp fit`: the example CSVs of validation/examples/fit (made by
// make_examples.py from known parameters + 1% noise) are refitted through the
// command, and bad files give InputErrors that name the file and row/header.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/pipeline/fit_command.hpp"

namespace mp = microcomp::pipeline;
namespace fs = std::filesystem;

namespace {

std::string example(const std::string& name) {
  return std::string(MICROCOMP_SOURCE_DIR) + "/validation/examples/fit/" + name;
}

mp::FitCommandArgs args(const std::string& kind, const std::string& data) {
  mp::FitCommandArgs a;
  a.kind = kind;
  a.data = data;
  return a;
}

const microcomp::fit::Estimate& find(const mp::NamedFit& f, const std::string& name) {
  return f.result.estimate(name);
}

// True value within 3 sigma (covariance coverage) and within rel (a few sigma of the
// example's noise).
void expect_recovered(const microcomp::fit::Estimate& e, double truth, double rel) {
  EXPECT_LT(std::abs(e.value - truth), 3.0 * e.sigma) << e.name << " = " << e.value;
  EXPECT_LT(std::abs(e.value - truth), rel * std::abs(truth)) << e.name << " = " << e.value;
}

fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() /
                     ("microcomp-fit-test-" + tag + "-" +
                      std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(FitCommand, LossFactorsExampleRecoversTable3_7Factors) {
  mp::FitCommandArgs a = args("loss-factors", example("loss_factors.csv"));
  const auto out = mp::run_fit(a);
  ASSERT_EQ(out.fits.size(), 3u);  // 10, 20, 30 um
  ASSERT_TRUE(out.all_converged);
  const double xi1[] = {0.97, 0.78, 0.59}, xi2[] = {7.11, 7.11, 9.59};  // make_examples.py
  for (int k = 0; k < 3; ++k) {
    // 3%: 15 points at 1% noise, unweighted: sigma(xi) ~0.5..1%.
    expect_recovered(find(out.fits[k], "xi1"), xi1[k], 0.03);
    expect_recovered(find(out.fits[k], "xi2"), xi2[k], 0.03);
  }
  EXPECT_EQ(out.curve.rows.size(), 45u);
}

TEST(FitCommand, RingDownExampleRecoversZetaFrequencyMass) {
  const auto out = mp::run_fit(args("ring-down", example("ring_down.csv")));
  ASSERT_TRUE(out.all_converged);
  const auto& f = out.fits.front();
  expect_recovered(find(f, "zeta"), 0.095, 0.02);  // ~4.5 sigma (1% noise, 401 samples)
  expect_recovered(find(f, "f"), 4000.0, 0.02);    // f is determined more tightly than zeta
  // m_eff from the device's k_v = 473 N/m (Eq. 3-36): 473 / (2 pi 4 kHz)^2.
  expect_recovered(find(f, "m_eff"), 473.0 / std::pow(2.0 * std::numbers::pi * 4000.0, 2), 0.02);
  ASSERT_FALSE(f.cross_checks.empty());
  // Log decrement of noisy extrema: within 5% of the fitted zeta (1% noise on
  // peaks that fall to 5% of the first).
  EXPECT_NEAR(f.cross_checks[1].value / find(f, "zeta").value, 1.0, 0.05);
}

TEST(FitCommand, LeakExampleRecoversTable3_8Beta) {
  const auto out = mp::run_fit(args("leak", example("leak.csv")));
  ASSERT_TRUE(out.all_converged);
  const double beta = 0.147 * (1.2929e-6 / 60.0) / 1000.0;  // 0.147 sccm/kPa in kg/(s Pa)
  // 20 points at 1% full-scale noise: sigma_beta / beta ~ 0.37%, so 2% is ~5 sigma
  expect_recovered(find(out.fits.front(), "beta"), beta, 0.02);
}

TEST(FitCommand, ValveCurveExampleSelectsTwoRegimeModel) {
  const auto out = mp::run_fit(args("valve-curve", example("valve_curve.csv")));
  ASSERT_EQ(out.fits.size(), 3u);
  const auto& two = out.fits[2];
  ASSERT_TRUE(two.result.converged) << two.result.message;
  expect_recovered(find(two, "h0"), 7e-6, 0.02);
  expect_recovered(find(two, "p_lift"), 2e3, 0.05);  // the kink is set by ~4 points near it
  expect_recovered(find(two, "xi"), 0.9, 0.03);
  // The generating model fits to the noise; the single-regime models do not.
  EXPECT_LT(two.result.residual_rms, 0.5 * out.fits[0].result.residual_rms);
  EXPECT_LT(two.result.residual_rms, 0.5 * out.fits[1].result.residual_rms);
}

TEST(FitCommand, WritesJsonAndCurveAndPrintsTable) {
  const fs::path dir = temp_dir("out");
  mp::FitCommandArgs a = args("leak", example("leak.csv"));
  a.output = (dir / "leak").string();
  a.offset = true;
  std::ostringstream printed;
  EXPECT_EQ(mp::run_fit_command(a, printed, printed), 0);
  EXPECT_NE(printed.str().find("beta"), std::string::npos);
  EXPECT_NE(printed.str().find("sccm/kPa"), std::string::npos);
  std::ifstream in(dir / "leak" / "fit.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  const auto direct = mp::run_fit(a);
  const auto& beta = j["fits"][0]["parameters"]["beta"];
  // The file holds the same numbers as the in-memory result (full precision JSON).
  EXPECT_DOUBLE_EQ(beta["value"].get<double>(), find(direct.fits[0], "beta").value);
  EXPECT_DOUBLE_EQ(beta["sigma"].get<double>(), find(direct.fits[0], "beta").sigma);
  EXPECT_EQ(beta["unit"], "kg/(s Pa)");
  EXPECT_TRUE(j["fits"][0]["converged"].get<bool>());
  EXPECT_EQ(j["fits"][0]["correlation"]["matrix"].size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "leak" / "fit_curve.csv"));
  fs::remove_all(dir);
}

TEST(FitCommand, BadFilesNameFileAndRow) {
  const fs::path dir = temp_dir("bad");
  auto expect_error = [](const std::string& kind, const std::string& path, const std::string& field,
                         const std::string& location) {
    try {
      mp::run_fit(args(kind, path));
      ADD_FAILURE() << "accepted " << path;
    } catch (const microcomp::InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.location(), location) << e.what();
    }
  };
  // NaN and Inf in a row: file:row N (1-based data row).
  auto p = write_file(dir, "nan.csv",
                      "back_pressure [kPa],leak_flow [sccm]\n1,0.1\n2,nan\n3,0.4\n4,0.6\n");
  expect_error("leak", p, "leak_flow", p + ":row 2");
  p = write_file(dir, "inf.csv", "back_pressure [kPa],leak_flow [sccm]\n1,0.1\ninf,0.2\n3,0.4\n");
  expect_error("leak", p, "back_pressure", p + ":row 2");
  // A missing column, reported at the column in its place with the name it lacks.
  p = write_file(dir, "missing.csv", "back_pressure [kPa],flow [sccm]\n1,0.1\n2,0.2\n");
  expect_error("leak", p, "flow", p + ":header");
  p = write_file(dir, "absent.csv", "back_pressure [kPa]\n1\n2\n");
  expect_error("leak", p, "leak_flow", p + ":header");
  // A unit that is not a pressure / not a flow.
  p = write_file(dir, "unit.csv", "back_pressure [um],leak_flow [sccm]\n1,0.1\n2,0.2\n");
  expect_error("leak", p, "back_pressure", p + ":header");
  p = write_file(dir, "unit2.csv", "pressure [kPa],flow [kPa]\n1,0.1\n2,0.2\n3,0.3\n");
  expect_error("valve-curve", p, "flow", p + ":header");
  // Fewer points than parameters: the fit's error, located at the file.
  p = write_file(dir, "short.csv", "flow [mL/min],pressure_drop [kPa]\n10,1\n");
  expect_error("loss-factors", p, "points", p);
  // A negative flow in row 3 is reported at that row.
  p = write_file(dir, "neg.csv", "flow [mL/min],pressure_drop [kPa]\n10,1\n20,2\n-30,3\n40,4\n");
  expect_error("loss-factors", p, "points[2].volume_flow", p + ":row 3");
  fs::remove_all(dir);
}

// The mount: the edge stiffness whose plate-FE f1 is Table 3-5's measured 4.3 kHz,
// checked by an independent FE solve on that stiffness (bisection to 1e-9 in log
// k: f1 to ~1e-10), between the pinned and clamped discs; and a frequency no
// rotational mount can give is bad input.
TEST(FitCommand, MountExampleGivesTheMeasuredInAirResonance) {
  const auto out = mp::run_fit(args("mount", example("diaphragm_resonance.csv")));
  ASSERT_TRUE(out.all_converged);
  const mp::NamedFit& f = out.fits.front();
  const double k = find(f, "edge_rotational_stiffness").value;
  microcomp::fem::Laminate lam = microcomp::fem::seed_piezo_disc();  // the built-in disc
  lam.edge = microcomp::fem::EdgeCondition::elastic;
  lam.edge_rotational_stiffness = k;
  microcomp::fem::ModalOptions mo;
  mo.count = 1;
  EXPECT_NEAR(microcomp::fem::AxisymmetricPlate(lam).solve_modes(mo).frequency.front(), 4300.0,
              1e-8 * 4300.0);  // 100x the bisection's 1e-10 in f1
  EXPECT_GT(find(f, "edge_rotational_stiffness").sigma, 0.0);
  const double pinned = f.cross_checks[1].value, clamped = f.cross_checks[0].value;
  EXPECT_LT(pinned, 4300.0);
  EXPECT_GT(clamped, 4300.0);
  const fs::path d = temp_dir("mount");
  EXPECT_THROW(mp::run_fit(args("mount", write_file(d, "f.csv", "frequency [kHz]\n5.5\n"))),
               microcomp::InputError);
  fs::remove_all(d);
}

// CSV reading: a UTF-8 byte-order mark is dropped, UTF-16 is refused by name, a
// misspelt column gets its nearest name, a negative sigma is an error, text
// after a [unit] is not ignored, and a cell that reads as inf or nan is refused.
TEST(FitCommandCsv, EncodingColumnsAndSigmasAreChecked) {
  const auto dir = std::filesystem::temp_directory_path() / "microcomp-test-fit-csv";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto run_on = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    mp::FitCommandArgs a;
    a.kind = "leak";
    a.data = (dir / name).string();
    try {
      mp::run_fit(a);
    } catch (const microcomp::InputError& e) {
      return std::string(e.what());
    }
    return std::string("ok");
  };
  const std::string rows = "1,0.1\n2,0.2\n3,0.4\n4,0.6\n";
  const std::string header = "back_pressure [kPa],leak_flow [sccm]\n";
  EXPECT_EQ(run_on("bom.csv", "\xEF\xBB\xBF" + header + rows), "ok");
  EXPECT_NE(run_on("utf16.csv", std::string("\xFF\xFE"
                                            "b\0a\0",
                                            6))
                .find("UTF-16"),
            std::string::npos);
  const std::string typo = run_on("typo.csv", "back_pressure [kPa],leak_flw [sccm]\n" + rows);
  EXPECT_NE(typo.find("did you mean 'leak_flow'"), std::string::npos) << typo;
  const std::string neg = run_on("neg.csv",
                                 "back_pressure [kPa],leak_flow [sccm],leak_flow_sigma [sccm]\n"
                                 "1,0.1,-0.01\n2,0.2,0.01\n3,0.4,0.01\n4,0.6,0.01\n");
  EXPECT_NE(neg.find("must be > 0"), std::string::npos) << neg;
  const std::string after =
      run_on("after.csv", "back_pressure [kPa] x,leak_flow [sccm]\n0,0\n5,1\n");
  EXPECT_NE(after.find("text after the [unit]"), std::string::npos) << after;
  for (const char* cell : {"inf", "nan", "1e400"}) {
    const std::string bad = run_on("nonfinite.csv", header + rows + "5," + cell + "\n");
    EXPECT_NE(bad.find("expected a finite number, got '" + std::string(cell) + "'"),
              std::string::npos)
        << bad;
    EXPECT_NE(bad.find("row 5"), std::string::npos) << bad;
  }
  std::filesystem::remove_all(dir);
}
