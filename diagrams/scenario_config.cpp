#include "diagrams/scenario_config.h"

#include <stdexcept>

namespace idlearn {

std::string VariantName(ControllerVariant variant) {
  switch (variant) {
    case ControllerVariant::kNone:
      return "NONE";
    case ControllerVariant::kConst:
      return "CONST";
    case ControllerVariant::kGpConst:
      return "GP+CONST";
  }
  return "?";
}

ControllerVariant ParseVariant(const std::string& name) {
  if (name == "NONE") return ControllerVariant::kNone;
  if (name == "CONST") return ControllerVariant::kConst;
  if (name == "GP+CONST") return ControllerVariant::kGpConst;
  throw std::invalid_argument("unknown variant '" + name + "'; allowed: NONE, CONST, GP+CONST");
}

std::vector<ScenarioConfig> ExpandSweep(const ScenarioFile& file) {
  const ScenarioConfig& base = file.base;
  const SweepSpec& s = file.sweep;
  const auto variants = s.variants.empty() ? std::vector<ControllerVariant>{base.variant} : s.variants;
  const auto noises = s.noise_stds.empty() ? std::vector<double>{base.noise_std} : s.noise_stds;
  const auto rates = s.learning_rates.empty() ? std::vector<double>{base.learning_rate} : s.learning_rates;
  const auto seeds = s.seeds.empty() ? std::vector<std::int64_t>{base.seed} : s.seeds;
  std::vector<ScenarioConfig> runs;
  for (ControllerVariant variant : variants) {
    for (double noise : noises) {
      for (double rate : rates) {
        for (std::int64_t seed : seeds) {
          ScenarioConfig run = base;
          run.variant = variant;
          run.noise_std = noise;
          run.learning_rate = rate;
          run.seed = seed;
          runs.push_back(run);
        }
      }
    }
  }
  return runs;
}

}  // namespace idlearn
