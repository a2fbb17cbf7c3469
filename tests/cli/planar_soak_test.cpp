// The provided long-run scenario planar_soak, shortened to 120 s: run by the `idlearn` program; the error
// per tenth of the run in each record (tracking_error_position_by_decile) is checked against the same
// means computed here from the run's per-tick CSV log.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/idlearn_program_fixture.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;
using testing::Invocation;

/// Mean of |q_ref - q| over the joints and ticks of each tenth of a run, from its CSV log (rows 0..ticks;
/// the last row is the state after the last tick, which the run's metrics leave out).
struct LoggedRun {
  bool has_gp = false;  ///< the log has a psi column (GP+CONST)
  std::size_t ticks = 0;
  std::array<double, 10> error_by_tenth{};
};

LoggedRun ReadLoggedRun(const fs::path& csv_path) {
  std::ifstream csv(csv_path);
  std::string line;
  std::getline(csv, line);
  std::map<std::string, std::size_t> column;
  {
    std::stringstream header(line);
    std::string name;
    for (std::size_t i = 0; std::getline(header, name, ','); ++i) column[name] = i;
  }
  LoggedRun run;
  run.has_gp = column.count("psi[0]") == 1;
  const std::size_t q_ref[2] = {column.at("q_ref[0]"), column.at("q_ref[1]")};
  const std::size_t q[2] = {column.at("q[0]"), column.at("q[1]")};
  std::vector<double> error;  // per row, mean over the two joints
  std::vector<double> values;
  while (std::getline(csv, line)) {
    values.clear();
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) values.push_back(std::stod(cell));
    error.push_back(
        0.5 * (std::abs(values.at(q_ref[0]) - values.at(q[0])) + std::abs(values.at(q_ref[1]) - values.at(q[1]))));
  }
  if (error.empty()) return run;
  run.ticks = error.size() - 1;
  for (std::size_t tenth = 0; tenth < 10; ++tenth) {
    const std::size_t begin = tenth * run.ticks / 10, end = (tenth + 1) * run.ticks / 10;
    double sum = 0.0;
    for (std::size_t k = begin; k < end; ++k) sum += error[k];
    run.error_by_tenth[tenth] = sum / static_cast<double>(end - begin);
  }
  return run;
}

class PlanarSoakTest : public testing::IdlearnProgramTest {
 protected:
  /// Runs planar_soak with `overrides` and log_csv into a fresh folder; returns the CONST and the
  /// GP+CONST run (in that order).
  std::array<LoggedRun, 2> Run(const std::string& folder, const std::vector<std::string>& overrides) {
    const fs::path out = scratch_ / folder;
    std::vector<std::string> arguments = {"run",     "planar_soak", "--set",     "log_csv=true",
                                          "--quiet", "--out",       out.string()};
    for (const std::string& key_value : overrides) {
      arguments.push_back("--set");
      arguments.push_back(key_value);
    }
    const Invocation r = Invoke(arguments);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::array<LoggedRun, 2> runs;
    int found = 0;
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.path().extension() != ".csv") continue;
      const LoggedRun run = ReadLoggedRun(entry.path());
      runs[run.has_gp ? 1 : 0] = run;
      found += run.has_gp ? 10 : 1;
    }
    EXPECT_EQ(found, 11) << "expected one CONST and one GP+CONST log in " << out;
    // The records' deciles equal the CSV's to its 10 significant digits, and every run is ok.
    const nlohmann::json summary = nlohmann::json::parse(testing::ReadFile(out / "summary.json"));
    EXPECT_EQ(summary.at("runs").size(), 2u);
    for (const nlohmann::json& record : summary.at("runs")) {
      const std::string variant = record.at("variant").get<std::string>();
      SCOPED_TRACE(variant);
      EXPECT_EQ(record.at("status").get<std::string>(), "ok");
      const LoggedRun& logged = runs[variant == "GP+CONST" ? 1 : 0];
      const nlohmann::json& deciles = record.at("tracking_error_position_by_decile");
      EXPECT_EQ(deciles.size(), 10u);
      for (std::size_t tenth = 0; tenth < 10 && tenth < deciles.size(); ++tenth) {
        const double recorded = deciles[tenth].get<double>();
        EXPECT_NEAR(recorded, logged.error_by_tenth[tenth], 1e-6 * logged.error_by_tenth[tenth])
            << "tenth " << tenth + 1;
      }
    }
    return runs;
  }
};

std::string Tenths(const LoggedRun& run) {
  std::ostringstream text;
  for (double e : run.error_by_tenth) text << e << " ";
  return text.str();
}

TEST_F(PlanarSoakTest, ShortSoakErrorStaysFlatAndTheGpIsBetterInEveryTenth) {
  const std::array<LoggedRun, 2> runs = Run("soak", {"duration_sec=120"});
  const LoggedRun& constant = runs[0];
  const LoggedRun& gp = runs[1];
  ASSERT_EQ(constant.ticks, 12000u);  // 120 s at 100 Hz
  ASSERT_EQ(gp.ticks, 12000u);
  for (const LoggedRun* run : {&constant, &gp}) {
    SCOPED_TRACE(run->has_gp ? "GP+CONST" : "CONST");
    EXPECT_LE(run->error_by_tenth[9], 1.5 * run->error_by_tenth[1]) << Tenths(*run);
    for (double e : run->error_by_tenth) EXPECT_TRUE(std::isfinite(e) && e > 0.0) << Tenths(*run);
  }
  for (std::size_t tenth = 0; tenth < 10; ++tenth) {
    EXPECT_LE(gp.error_by_tenth[tenth], constant.error_by_tenth[tenth])
        << "tenth " << tenth + 1 << "; GP+CONST " << Tenths(gp) << "; CONST " << Tenths(constant);
  }
}

TEST_F(PlanarSoakTest, WithoutStateFeedbackTheSameRunDrifts) {
  // The check above can fail: with the paper's pure feedforward policy (kp = kd = 0) nothing pulls the
  // position back, and the error of the last tenth is several times that of the second.
  const std::array<LoggedRun, 2> runs = Run("drift", {"duration_sec=60", "policy.kp=0", "policy.kd=0"});
  for (const LoggedRun& run : runs) {
    SCOPED_TRACE(run.has_gp ? "GP+CONST" : "CONST");
    ASSERT_EQ(run.ticks, 6000u);
    EXPECT_GT(run.error_by_tenth[9], 3.0 * run.error_by_tenth[1]) << Tenths(run);
  }
}

}  // namespace
}  // namespace idlearn
