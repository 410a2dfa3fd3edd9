// Progress on a terminal: the program run under a pseudo terminal (so stderr is a
// tty, as for a user) prints its point counter; read back from the terminal.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli_fixture.hpp"
#include "microcomp/pipeline/progress.hpp"

namespace {

using microcomp::test::CliRun;

class CliProgress : public microcomp::test::CliTest {
 protected:
  /// Runs the program with stdin, stdout and stderr on a pseudo terminal; returns
  /// everything the terminal received and the exit code.
  CliRun run_in_terminal(const std::string& args) const {
    int master = -1;
    const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(127);
      const std::string cmd = "'" MICROCOMP_EXE "' " + args;
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    CliRun r;
    if (pid < 0) return r;
    char buffer[4096];
    while (true) {
      const ssize_t n = ::read(master, buffer, sizeof buffer);
      if (n > 0) {
        r.out.append(buffer, static_cast<std::size_t>(n));
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        break;  // EIO once the child has closed the terminal
      }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(master);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
  }
};

// Two gap heights x two pressure drops: four Navier-Stokes points, each counted
// once, in order, the count out of the table's four.
TEST_F(CliProgress, TheLossFactorTableCountsItsPointsOnATerminal) {
  const CliRun r =
      run_in_terminal("loss-factors --heights '10 um' '20 um' --pressures '1 kPa' '2 kPa' -o out");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (int k = 1; k <= 4; ++k)
    EXPECT_NE(
        r.out.find("[loss factors (Navier-Stokes)] points: point " + std::to_string(k) + "/4"),
        std::string::npos)
        << "point " << k << " of 4 not shown:\n"
        << r.out;
  EXPECT_EQ(r.out.find("point 5/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ETA"), std::string::npos) << "no estimate while points remain";
}

// Not a terminal (a pipe, a log file): no progress at all, so logs stay clean.
TEST_F(CliProgress, NoCounterWhenStderrIsNotATerminal) {
  const CliRun r = run("loss-factors --heights '10 um' --pressures '1 kPa' '2 kPa' -o out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("point 1/"), std::string::npos) << r.err;
}

// The clock runs from begin() over every point of a stage (validate's groups are
// points of one stage): shown times never go back, and the ETA is the rate of the
// points done times the points left.
TEST(Progress, OneClockPerStageAndAnEstimateFromTheRate) {
  std::FILE* stream = std::tmpfile();
  ASSERT_NE(stream, nullptr);
  microcomp::pipeline::Progress progress(true, stream);
  progress.begin("validate", 4);
  const auto count = progress.counter();
  for (int g = 0; g <= 4; ++g) {
    count(g, 4);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
  }
  progress.end();
  std::rewind(stream);
  std::string text;
  for (int c = std::fgetc(stream); c != EOF; c = std::fgetc(stream)) text.push_back(char(c));
  std::fclose(stream);
  const std::regex line(R"(\[validate\] point (\d)/4  ([0-9.]+) s(  ETA ([0-9.]+) s)?)");
  std::vector<double> shown;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ(std::stoi((*it)[1]), static_cast<int>(shown.size()));
    shown.push_back(std::stod((*it)[2]));
    const int done = std::stoi((*it)[1]);
    if (done > 0 && done < 4) {
      ASSERT_TRUE((*it)[4].matched) << text;
      // 0.15 s per point so far, 4 - done left; 0.1 s printed digits + scheduling.
      EXPECT_NEAR(std::stod((*it)[4]), 0.15 * (4 - done), 0.1 + 0.05 * (4 - done)) << text;
    }
  }
  ASSERT_EQ(shown.size(), 5u) << text;
  for (std::size_t k = 1; k < shown.size(); ++k) EXPECT_GE(shown[k], shown[k - 1]) << text;
  // 4 x 0.15 s slept = 0.6 s, less half of the 0.1 s printed digit
  EXPECT_GE(shown.back(), 0.55) << "four 0.15 s points on one clock";
}

}  // namespace
