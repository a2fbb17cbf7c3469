#include "diagrams/planar/planar_scenario.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/signal_logger.h"
#include "blocks/framework/simulator.h"
#include "diagrams/planar/planar_config.h"

namespace idlearn {
namespace {

constexpr double kPi = 3.14159265358979323846;

PlanarConfig Config(ControllerVariant variant, double learning_rate, double noise_std, std::int64_t seed = 1) {
  PlanarConfig c;
  c.variant = variant;
  c.learning_rate = learning_rate;
  c.noise_std = noise_std;
  c.seed = seed;
  return c;
}

/// The documented figure eight x = 0.4 sin(2 pi 0.2 t), y = 0.2 sin(2 pi 0.4 t) and its derivatives.
struct Reference {
  Eigen::Vector2d q, qdot, qdd;
};
Reference FigureEight(double t) {
  const double wx = 2.0 * kPi * 0.2, wy = 2.0 * kPi * 0.4;
  Reference r;
  r.q = {0.4 * std::sin(wx * t), 0.2 * std::sin(wy * t)};
  r.qdot = {0.4 * wx * std::cos(wx * t), 0.2 * wy * std::cos(wy * t)};
  r.qdd = {-0.4 * wx * wx * std::sin(wx * t), -0.2 * wy * wy * std::sin(wy * t)};
  return r;
}

/// A CSV log with a header row, by column name.
struct Csv {
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns.find(name);
    if (it == columns.end()) throw std::invalid_argument("no column '" + name + "'");
    return it->second;
  }
};
Csv ParseCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line, cell;
  std::vector<std::string> names;
  std::getline(in, line);
  std::istringstream header(line);
  while (std::getline(header, cell, ',')) names.push_back(cell);
  Csv csv;
  for (const auto& name : names) csv.columns[name];
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream row(line);
    std::size_t c = 0;
    while (std::getline(row, cell, ',')) csv.columns[names.at(c++)].push_back(std::stod(cell));
    if (c != names.size())
      throw std::runtime_error("row " + std::to_string(csv.rows) + " has " + std::to_string(c) + " cells, header " +
                               std::to_string(names.size()));
    ++csv.rows;
  }
  return csv;
}

/// Mean over rows and both joints of |a[j] - b[j]|, or of |a[j]| without `b`.
double MeanAbs(const Csv& csv, const std::string& a, const std::string& b = "") {
  double sum = 0.0;
  for (int j = 0; j < 2; ++j) {
    const auto& x = csv[a + "[" + std::to_string(j) + "]"];
    for (std::size_t k = 0; k < csv.rows; ++k) {
      sum += std::abs(b.empty() ? x[k] : x[k] - csv[b + "[" + std::to_string(j) + "]"][k]);
    }
  }
  return sum / (2.0 * static_cast<double>(csv.rows));
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

/// Runs `config` with its CSV log streamed into `csv`.
PlanarRunResult RunLogged(const PlanarConfig& config, std::string& csv) {
  std::ostringstream stream;
  const PlanarRunResult result = PlanarScenario(config).Run(&stream);
  csv = stream.str();
  return result;
}

TEST(PlanarScenarioTest, SameSeedReproducesEveryMetricAndAnotherSeedChangesTheNoise) {
  PlanarConfig config = Config(ControllerVariant::kGpConst, 0.5, 1e-4, 3);
  config.log_csv = true;
  std::string csv_a, csv_b, csv_c;
  const PlanarRunResult a = RunLogged(config, csv_a);
  const PlanarRunResult b = RunLogged(config, csv_b);
  EXPECT_TRUE(SameBits(a.tracking_error_position, b.tracking_error_position));
  EXPECT_TRUE(SameBits(a.tracking_error_acceleration, b.tracking_error_acceleration));
  EXPECT_TRUE(SameBits(a.mean_abs_offset, b.mean_abs_offset));
  EXPECT_TRUE(SameBits(a.mean_abs_gp_feedforward, b.mean_abs_gp_feedforward));
  EXPECT_TRUE(SameBits(a.max_abs_position_error, b.max_abs_position_error));
  EXPECT_EQ(a.rejected_samples, b.rejected_samples);
  EXPECT_EQ(a.jitter_recoveries, b.jitter_recoveries);
  EXPECT_EQ(a.accepted_hyperparameter_updates, b.accepted_hyperparameter_updates);
  EXPECT_EQ(a.rejected_hyperparameter_updates, b.rejected_hyperparameter_updates);
  EXPECT_EQ(a.ticks, b.ticks);
  EXPECT_EQ(a.integrator_steps, b.integrator_steps);
  EXPECT_EQ(csv_a, csv_b);  // the whole trajectory, not only its means

  config.seed = 4;
  const PlanarRunResult c = RunLogged(config, csv_c);
  EXPECT_NE(c.tracking_error_position, a.tracking_error_position);
  EXPECT_NE(csv_c, csv_a);
  // The same seed on a fresh scenario object again reproduces run a (no state leaks between runs).
  config.seed = 3;
  const PlanarScenario scenario(config);
  const PlanarRunResult first = scenario.Run();
  const PlanarRunResult second = scenario.Run();
  EXPECT_TRUE(SameBits(first.tracking_error_position, a.tracking_error_position));
  EXPECT_TRUE(SameBits(second.tracking_error_position, a.tracking_error_position));
}

TEST(PlanarScenarioTest, WithoutFeedbackTheWrongModelDriftsAndTheOffsetFixesIt) {
  // Fig. 1: M_hat = 2.5 I for the true 5 I plus unknown friction; no feedback terms.
  const PlanarRunResult none = PlanarScenario(Config(ControllerVariant::kNone, 0.5, 0.0)).Run();
  const PlanarRunResult constant = PlanarScenario(Config(ControllerVariant::kConst, 0.5, 0.0)).Run();
  EXPECT_EQ(none.mean_abs_offset, 0.0);
  EXPECT_EQ(none.mean_abs_gp_feedforward, 0.0);
  EXPECT_GT(constant.mean_abs_offset, 0.0);
  EXPECT_EQ(constant.mean_abs_gp_feedforward, 0.0);
  // NONE drifts: its error is of the order of the figure (amplitudes 0.4 m and 0.2 m).
  EXPECT_GT(none.max_abs_position_error, 0.1);
  EXPECT_GT(none.tracking_error_position, 0.03);
  // The adaptive offset tracks better by a wide margin.
  EXPECT_LT(constant.tracking_error_position * 5.0, none.tracking_error_position)
      << "CONST " << constant.tracking_error_position << " NONE " << none.tracking_error_position;
  EXPECT_LT(constant.max_abs_position_error, none.max_abs_position_error);
  EXPECT_TRUE(std::isfinite(none.tracking_error_position));
  EXPECT_TRUE(std::isfinite(constant.tracking_error_position));
}

TEST(PlanarScenarioTest, GpHalvesTheTrackingErrorAndReducesTheOffsetAtLowNoise) {
  // The paper's claim (Table I at 1e-5: 0.018 vs 0.057; Fig. 2: smaller |w| with the GP).
  const PlanarRunResult constant = PlanarScenario(Config(ControllerVariant::kConst, 0.5, 1e-5)).Run();
  const PlanarRunResult gp = PlanarScenario(Config(ControllerVariant::kGpConst, 0.5, 1e-5)).Run();
  ASSERT_GT(constant.tracking_error_position, 0.0);
  EXPECT_LT(gp.tracking_error_position / constant.tracking_error_position, 0.5)
      << "GP+CONST " << gp.tracking_error_position << " CONST " << constant.tracking_error_position;
  EXPECT_LT(gp.mean_abs_offset, constant.mean_abs_offset);
  EXPECT_GT(gp.mean_abs_gp_feedforward, 0.0);
  EXPECT_GT(gp.accepted_hyperparameter_updates + gp.rejected_hyperparameter_updates, 0);
}

TEST(PlanarScenarioTest, MetricsAreTheMeansOfTheLoggedSignals) {
  PlanarConfig config = Config(ControllerVariant::kGpConst, 0.3, 1e-4, 2);
  config.log_csv = true;
  std::string text;
  const PlanarRunResult result = RunLogged(config, text);
  ASSERT_FALSE(text.empty());
  Csv csv = ParseCsv(text);
  // Rows of ticks 0..500: the 500 control ticks of 5 s at 100 Hz and the state after the last one.
  ASSERT_EQ(csv.rows, 501u);
  EXPECT_NEAR(csv["time_sec"].back(), 5.0, 1e-12);
  EXPECT_EQ(result.ticks, 500);
  // The metrics average over the control ticks: drop the final state's row.
  for (auto& [name, values] : csv.columns) values.pop_back();
  csv.rows = 500;
  const auto& time = csv["time_sec"];
  for (std::size_t k = 0; k < csv.rows; ++k) ASSERT_NEAR(time[k], 0.01 * k, 1e-9) << "row " << k;

  // The log has 10 significant digits: compare to ~1e-9 relative.
  const double position_error = MeanAbs(csv, "q_ref", "q");
  EXPECT_NEAR(result.tracking_error_position, position_error, 1e-9 * (1.0 + position_error));
  double max_error = 0.0;
  for (int j = 0; j < 2; ++j) {
    const std::string i = "[" + std::to_string(j) + "]";
    for (std::size_t k = 0; k < csv.rows; ++k) {
      max_error = std::max(max_error, std::abs(csv["q_ref" + i][k] - csv["q" + i][k]));
    }
  }
  EXPECT_NEAR(result.max_abs_position_error, max_error, 1e-9 * (1.0 + max_error));
  const double offset = MeanAbs(csv, "w");
  EXPECT_GT(offset, 0.0);
  EXPECT_NEAR(result.mean_abs_offset, offset, 1e-8 * (1.0 + offset));
  const double psi = MeanAbs(csv, "psi");
  EXPECT_GT(psi, 0.0);
  EXPECT_NEAR(result.mean_abs_gp_feedforward, psi, 1e-8 * (1.0 + psi));
  // Acceleration error pairs qdd_actual of tick k with qdd_desired of tick k-1.
  double sum = 0.0;
  for (int j = 0; j < 2; ++j) {
    const std::string i = "[" + std::to_string(j) + "]";
    for (std::size_t k = 1; k < csv.rows; ++k)
      sum += std::abs(csv["qdd_desired" + i][k - 1] - csv["qdd_actual" + i][k]);
  }
  const double acceleration_error = sum / (2.0 * static_cast<double>(csv.rows - 1));
  EXPECT_NEAR(result.tracking_error_acceleration, acceleration_error, 1e-8 * (1.0 + acceleration_error));
  // The reference column is the documented figure eight at every tick.
  for (std::size_t k = 0; k < csv.rows; ++k) {
    const Reference ref = FigureEight(time[k]);
    ASSERT_NEAR(csv["q_ref[0]"][k], ref.q[0], 1e-9) << "row " << k;
    ASSERT_NEAR(csv["q_ref[1]"][k], ref.q[1], 1e-9) << "row " << k;
  }
}

TEST(PlanarScenarioTest, StartIsConsistentWithTheReference) {
  PlanarConfig config = Config(ControllerVariant::kConst, 0.5, 0.0);
  config.log_csv = true;
  std::string text;
  RunLogged(config, text);
  const Csv csv = ParseCsv(text);
  ASSERT_GT(csv.rows, 2u);
  const Reference ref = FigureEight(0.0);
  for (int j = 0; j < 2; ++j) {
    const std::string i = "[" + std::to_string(j) + "]";
    EXPECT_EQ(csv["q" + i][0], ref.q[j]) << "joint " << j;
    EXPECT_EQ(csv["q" + i][0], csv["q_ref" + i][0]) << "joint " << j;
    EXPECT_NEAR(csv["qdot" + i][0], ref.qdot[j], 1e-9) << "joint " << j;
    EXPECT_NEAR(csv["qdd_actual" + i][0], ref.qdd[j], 1e-9) << "joint " << j;
    // No learning signal at tick 0, so the offset starts at 0.
    EXPECT_EQ(csv["w" + i][0], 0.0) << "joint " << j;
  }

  // The estimator's own view of tick 0 (full precision, straight from the Context).
  const PlanarScenario scenario(config);
  Simulator simulator(scenario.diagram());
  scenario.SetInitialConditions(simulator.context());
  const Block& estimator = scenario.diagram().GetBlock("finite_difference");
  Eigen::Vector2d qdot0, qdd0;
  bool seen = false;
  simulator.AddMonitor([&](const Context& context) {
    if (context.tick() != 0) return;
    qdot0 = context.output(estimator.output("qdot"));
    qdd0 = context.output(estimator.output("qdd_actual"));
    seen = true;
  });
  simulator.Initialize();
  simulator.Step();
  ASSERT_TRUE(seen);
  constexpr double kDt = 0.01;
  // Backward difference of a motion with constant acceleration: qdot(0) - qdd(0) dt / 2.
  EXPECT_LT((qdot0 - (ref.qdot - 0.5 * kDt * ref.qdd)).cwiseAbs().maxCoeff(), 1e-9) << qdot0.transpose();
  EXPECT_LT((qdd0 - ref.qdd).cwiseAbs().maxCoeff(), 1e-9) << qdd0.transpose();
}

TEST(PlanarScenarioTest, VariantsContainOnlyTheirLearnedTerms) {
  const PlanarScenario none(Config(ControllerVariant::kNone, 0.5, 1e-4));
  EXPECT_EQ(none.offset_adapter(), nullptr);
  EXPECT_EQ(none.error_model(), nullptr);
  EXPECT_THROW(none.diagram().GetBlock("offset"), std::invalid_argument);
  EXPECT_THROW(none.diagram().GetBlock("gp"), std::invalid_argument);

  const PlanarScenario constant(Config(ControllerVariant::kConst, 0.5, 1e-4));
  ASSERT_NE(constant.offset_adapter(), nullptr);
  EXPECT_EQ(constant.error_model(), nullptr);
  EXPECT_EQ(&constant.diagram().GetBlock("offset"), constant.offset_adapter());
  EXPECT_THROW(constant.diagram().GetBlock("gp"), std::invalid_argument);

  const PlanarScenario gp(Config(ControllerVariant::kGpConst, 0.5, 1e-4));
  ASSERT_NE(gp.offset_adapter(), nullptr);
  ASSERT_NE(gp.error_model(), nullptr);
  EXPECT_EQ(&gp.diagram().GetBlock("gp"), gp.error_model());
  EXPECT_EQ(gp.error_model()->params().window_size, PlanarConfig().gp.window_size);

  EXPECT_EQ(constant.diagram().num_blocks(), none.diagram().num_blocks() + 1);
  EXPECT_EQ(gp.diagram().num_blocks(), none.diagram().num_blocks() + 2);
}

TEST(PlanarScenarioTest, NormalRunRejectsNoSamples) {
  const PlanarRunResult result = PlanarScenario(Config(ControllerVariant::kGpConst, 0.5, 1e-4)).Run();
  EXPECT_EQ(result.rejected_samples, 0);
  EXPECT_TRUE(std::isfinite(result.tracking_error_position));
  EXPECT_GT(result.integrator_steps, 0);
}

TEST(PlanarScenarioTest, InvalidParametersAreRejectedAtConstruction) {
  PlanarConfig config = Config(ControllerVariant::kGpConst, 0.5, 1e-4);
  config.gp.window_size = 1;
  config.gp.min_points = 1;
  EXPECT_THROW(PlanarScenario{config}, std::invalid_argument);

  config = Config(ControllerVariant::kGpConst, 0.5, 1e-4);
  config.gp.min_points = config.gp.window_size + 1;
  EXPECT_THROW(PlanarScenario{config}, std::invalid_argument);

  EXPECT_THROW(PlanarScenario{Config(ControllerVariant::kConst, -0.1, 1e-4)}, std::invalid_argument);
  EXPECT_THROW(PlanarScenario{Config(ControllerVariant::kNone, 0.5, -1e-4)}, std::invalid_argument);

  config = Config(ControllerVariant::kConst, 0.5, 1e-4);
  config.offset_smoothing = 0.0;
  EXPECT_THROW(PlanarScenario{config}, std::invalid_argument);

  config = Config(ControllerVariant::kNone, 0.5, 1e-4);
  config.control_period_sec = 0.0;
  EXPECT_THROW(PlanarScenario{config}, std::invalid_argument);

  EXPECT_NO_THROW(PlanarScenario{Config(ControllerVariant::kGpConst, 0.0, 0.0)});
}

TEST(PlanarScenarioTest, DecilesAreTheMeanErrorOverEachTenthOfTheLoggedTicks) {
  PlanarConfig config = Config(ControllerVariant::kGpConst, 0.3, 1e-4, 2);
  config.duration_sec = 1.23;  // 123 ticks: tenths of 12 or 13 ticks
  config.log_csv = true;
  std::string text;
  const PlanarRunResult result = RunLogged(config, text);
  ASSERT_TRUE(result.status.ok()) << result.status.reason;
  ASSERT_EQ(result.ticks, 123);

  // The full log at full precision: the same diagram, start and seed, recorded in memory.
  const PlanarScenario scenario(config);
  SimulatorOptions options;
  options.integrator = config.integrator;
  Simulator simulator(scenario.diagram(), options);
  scenario.SetInitialConditions(simulator.context());
  SignalLogger log(200);
  log.AddSignal(scenario.diagram().GetBlock("reference").output("q_ref"), "q_ref");
  log.AddSignal(scenario.plant().output("q"), "q");
  simulator.AddMonitor([&log](const Context& context) { log.Record(context); });
  simulator.Initialize();
  for (int k = 0; k < 123; ++k) simulator.Step();
  const auto q_ref = log.Signal("q_ref");
  const auto q = log.Signal("q");
  const Csv csv = ParseCsv(text);
  std::array<double, 10> sums{}, csv_sums{};
  std::array<int, 10> counts{};
  for (int k = 0; k < 123; ++k) {
    const int tenth = 10 * k / 123;
    for (int j = 0; j < 2; ++j) {
      const std::string i = "[" + std::to_string(j) + "]";
      sums[tenth] += std::abs(q_ref(k, j) - q(k, j));
      csv_sums[tenth] += std::abs(csv["q_ref" + i][k] - csv["q" + i][k]);
      ++counts[tenth];
    }
  }
  double weighted = 0.0;
  for (int t = 0; t < 10; ++t) {
    ASSERT_GE(counts[t], 24) << t;
    const double expected = sums[t] / counts[t];
    EXPECT_NEAR(result.tracking_error_position_by_decile[t], expected, 1e-12 * expected) << "tenth " << t;
    EXPECT_NEAR(result.tracking_error_position_by_decile[t], csv_sums[t] / counts[t], 1e-8 * expected) << t;
    weighted += result.tracking_error_position_by_decile[t] * counts[t];
  }
  // The tenths partition the ticks: their weighted mean is the run's mean.
  EXPECT_NEAR(weighted / 246.0, result.tracking_error_position, 1e-12 * result.tracking_error_position);
}

}  // namespace
}  // namespace idlearn
