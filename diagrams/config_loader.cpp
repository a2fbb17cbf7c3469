#include "diagrams/config_loader.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

namespace idlearn {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A numeric range with open or closed ends, printed as e.g. "(0, 1]".
struct Range {
  double min = -kInf;
  double max = kInf;
  bool min_open = false;
  bool max_open = false;
  bool Contains(double v) const {
    return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  std::string ToString() const {
    std::ostringstream s;
    s << (min_open || min == -kInf ? "(" : "[") << (min == -kInf ? "-inf" : Format(min)) << ", "
      << (max == kInf ? "inf" : Format(max)) << (max_open || max == kInf ? ")" : "]");
    return s.str();
  }
  /// Shortest text that reads back as exactly `v` (FlattenConfig output must reproduce the run).
  static std::string Format(double v) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
    return std::string(buffer, result.ptr);
  }
};
const Range kPositive{0.0, kInf, true, false};
const Range kNonNegative{0.0, kInf, false, false};
const Range kUnitInterval{0.0, 1.0, true, false};

/// One configuration key: how to read, check, write and describe it.
struct KeySpec {
  std::string key;
  std::string allowed;  // printed range or value list
  std::string meaning;
  std::function<void(ScenarioConfig&, const YAML::Node&, const std::string& where)> set;
  std::function<std::string(const ScenarioConfig&)> get;
};

std::string Where(const std::string& source, const std::string& key) { return source + ": key '" + key + "'"; }

double ReadReal(const YAML::Node& node, const std::string& where) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + ": expected a number, got '" + (node.IsScalar() ? node.Scalar() : "a non-scalar") + "'");
  }
}

KeySpec Real(std::string key, Range range, std::string meaning, std::function<double&(ScenarioConfig&)> field) {
  const std::string allowed = range.ToString();
  return KeySpec{
      key, allowed, std::move(meaning),
      [=](ScenarioConfig& c, const YAML::Node& node, const std::string& where) {
        const double v = ReadReal(node, where);
        if (!range.Contains(v)) {
          throw ConfigError(where + ": value " + Range::Format(v) + " is outside the allowed range " + allowed);
        }
        field(c) = v;
      },
      [=](const ScenarioConfig& c) { return Range::Format(field(const_cast<ScenarioConfig&>(c))); }};
}

KeySpec Integer(std::string key, std::int64_t min, std::int64_t max, std::string meaning,
                std::function<void(ScenarioConfig&, std::int64_t)> set,
                std::function<std::int64_t(const ScenarioConfig&)> get) {
  const std::string allowed = "integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return KeySpec{key, allowed, std::move(meaning),
                 [=](ScenarioConfig& c, const YAML::Node& node, const std::string& where) {
                   const double v = ReadReal(node, where);
                   if (v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max)) {
                     throw ConfigError(where + ": value " + Range::Format(v) + " is not an " + allowed);
                   }
                   set(c, static_cast<std::int64_t>(v));
                 },
                 [=](const ScenarioConfig& c) { return std::to_string(get(c)); }};
}

KeySpec Boolean(std::string key, std::string meaning, std::function<bool&(ScenarioConfig&)> field) {
  return KeySpec{
      key, "true or false", std::move(meaning),
      [=](ScenarioConfig& c, const YAML::Node& node, const std::string& where) {
        try {
          field(c) = node.as<bool>();
        } catch (const YAML::Exception&) {
          throw ConfigError(where + ": expected true or false");
        }
      },
      [=](const ScenarioConfig& c) { return std::string(field(const_cast<ScenarioConfig&>(c)) ? "true" : "false"); }};
}

KeySpec Choice(std::string key, std::string allowed, std::string meaning,
               std::function<void(ScenarioConfig&, const std::string&)> set,
               std::function<std::string(const ScenarioConfig&)> get) {
  return KeySpec{key, allowed, std::move(meaning),
                 [=](ScenarioConfig& c, const YAML::Node& node, const std::string& where) {
                   if (!node.IsScalar()) throw ConfigError(where + ": expected one of " + allowed);
                   try {
                     set(c, node.Scalar());
                   } catch (const std::invalid_argument&) {
                     throw ConfigError(where + ": value '" + node.Scalar() + "' is not one of " + allowed);
                   }
                 },
                 get};
}

const std::vector<KeySpec>& Specs() {
  static const std::vector<KeySpec> specs = [] {
    std::vector<KeySpec> s;
    s.push_back(Choice(
        "scenario", "planar", "provided diagram to build",
        [](ScenarioConfig& c, const std::string& v) {
          if (v != "planar") throw std::invalid_argument(v);
          c.scenario = v;
        },
        [](const ScenarioConfig& c) { return c.scenario; }));
    s.push_back(Real("duration_sec", kPositive, "simulated time [s]",
                     [](ScenarioConfig& c) -> double& { return c.duration_sec; }));
    s.push_back(Real("control_period_sec", Range{0.0, 1.0, true, false}, "control tick [s]",
                     [](ScenarioConfig& c) -> double& { return c.control_period_sec; }));
    s.push_back(Choice(
        "variant", "NONE, CONST, GP+CONST", "controller: rbd only, + offset w, + offset w and GP Psi",
        [](ScenarioConfig& c, const std::string& v) { c.variant = ParseVariant(v); },
        [](const ScenarioConfig& c) { return VariantName(c.variant); }));
    s.push_back(Real("learning_rate", kNonNegative, "offset learning rate eta [N per m/s^2] (eq. 8)",
                     [](ScenarioConfig& c) -> double& { return c.learning_rate; }));
    s.push_back(Real("offset.smoothing", kUnitInterval, "beta of w = (1-beta) w + beta w_raw (1 = none)",
                     [](ScenarioConfig& c) -> double& { return c.offset_smoothing; }));
    s.push_back(Real("noise_std", kNonNegative, "std of Gaussian noise on measured positions [m]",
                     [](ScenarioConfig& c) -> double& { return c.noise_std; }));
    s.push_back(Integer(
        "seed", 0, std::numeric_limits<std::int32_t>::max(), "seed of all noise of the run",
        [](ScenarioConfig& c, std::int64_t v) { c.seed = v; }, [](const ScenarioConfig& c) { return c.seed; }));
    s.push_back(Real("policy.kp", kNonNegative, "tracking policy position gain [1/s^2]",
                     [](ScenarioConfig& c) -> double& { return c.policy_kp; }));
    s.push_back(Real("policy.kd", kNonNegative, "tracking policy velocity gain [1/s]",
                     [](ScenarioConfig& c) -> double& { return c.policy_kd; }));
    s.push_back(Real("model.mass_kg", kPositive, "approximate model M_hat = m I (eq. 13) [kg]",
                     [](ScenarioConfig& c) -> double& { return c.model_mass_kg; }));
    s.push_back(Real("plant.mass_kg", kPositive, "true plant M = m I (eq. 12) [kg]",
                     [](ScenarioConfig& c) -> double& { return c.plant.mass_kg; }));
    s.push_back(Boolean("plant.friction.enabled", "unmodelled friction and stiction on",
                        [](ScenarioConfig& c) -> bool& { return c.plant.enable_friction; }));
    s.push_back(Real("plant.friction.viscous", kNonNegative, "viscous coefficient b [N s/m]",
                     [](ScenarioConfig& c) -> double& { return c.plant.friction.viscous; }));
    s.push_back(Real("plant.friction.coulomb", kNonNegative, "Coulomb level Fc [N]",
                     [](ScenarioConfig& c) -> double& { return c.plant.friction.coulomb; }));
    s.push_back(Real("plant.friction.static", kNonNegative, "static (breakaway) level Fs >= Fc [N]",
                     [](ScenarioConfig& c) -> double& { return c.plant.friction.static_friction; }));
    s.push_back(Real("plant.friction.stribeck_velocity", kPositive, "Stribeck velocity vs [m/s]",
                     [](ScenarioConfig& c) -> double& { return c.plant.friction.stribeck_velocity; }));
    s.push_back(Real("plant.friction.smoothing_velocity", kPositive, "tanh smoothing velocity [m/s]",
                     [](ScenarioConfig& c) -> double& { return c.plant.friction.smoothing_velocity; }));
    s.push_back(Integer(
        "gp.window_size", 2, 1000, "N latest points in the GP window",
        [](ScenarioConfig& c, std::int64_t v) { c.gp.window_size = static_cast<int>(v); },
        [](const ScenarioConfig& c) { return c.gp.window_size; }));
    s.push_back(Integer(
        "gp.min_points", 2, 1000, "points needed before the GP predicts (<= gp.window_size)",
        [](ScenarioConfig& c, std::int64_t v) { c.gp.min_points = static_cast<int>(v); },
        [](const ScenarioConfig& c) { return c.gp.min_points; }));
    s.push_back(Real("gp.kappa", kUnitInterval, "prediction smoothing kappa (Sec. III-B)",
                     [](ScenarioConfig& c) -> double& { return c.gp.prediction_smoothing; }));
    s.push_back(Real("gp.epsilon", kUnitInterval, "hyperparameter smoothing epsilon (Sec. III-B)",
                     [](ScenarioConfig& c) -> double& { return c.gp.hyperparameters.smoothing; }));
    s.push_back(Integer(
        "gp.gradient_steps", 0, 100, "log-likelihood gradient steps per tick (0 = fixed hyperparameters)",
        [](ScenarioConfig& c, std::int64_t v) { c.gp.hyperparameters.gradient_steps = static_cast<int>(v); },
        [](const ScenarioConfig& c) { return c.gp.hyperparameters.gradient_steps; }));
    s.push_back(Real("gp.step_size", kPositive, "log-space step per unit mean log-likelihood gradient",
                     [](ScenarioConfig& c) -> double& { return c.gp.hyperparameters.step_size; }));
    const char* names[3] = {"noise_std", "signal_std", "length_scale"};
    const char* meanings[3] = {"sigma_y [N]", "sigma_f [N]", "lambda [input units]"};
    for (int i = 0; i < 3; ++i) {
      auto pick = [i](GpHyperparameters& h) -> double& {
        return i == 0 ? h.noise_std : i == 1 ? h.signal_std : h.length_scale;
      };
      s.push_back(Real(std::string("gp.initial.") + names[i], kPositive, std::string("initial ") + meanings[i],
                       [pick](ScenarioConfig& c) -> double& { return pick(c.gp.initial); }));
      s.push_back(Real(std::string("gp.lower.") + names[i], kPositive, std::string("lower bound of ") + meanings[i],
                       [pick](ScenarioConfig& c) -> double& { return pick(c.gp.hyperparameters.lower); }));
      s.push_back(Real(std::string("gp.upper.") + names[i], kPositive, std::string("upper bound of ") + meanings[i],
                       [pick](ScenarioConfig& c) -> double& { return pick(c.gp.hyperparameters.upper); }));
    }
    s.push_back(Choice(
        "integrator.kind", "arkode, cvode_adams, cvode_bdf", "SUNDIALS method for the plant",
        [](ScenarioConfig& c, const std::string& v) { c.integrator.kind = ParseIntegratorKind(v); },
        [](const ScenarioConfig& c) { return IntegratorKindName(c.integrator.kind); }));
    s.push_back(Real("integrator.relative_tolerance", Range{0.0, 1.0, true, true}, "relative tolerance",
                     [](ScenarioConfig& c) -> double& { return c.integrator.relative_tolerance; }));
    s.push_back(Real("integrator.absolute_tolerance", kPositive, "absolute tolerance [state units]",
                     [](ScenarioConfig& c) -> double& { return c.integrator.absolute_tolerance; }));
    s.push_back(Boolean("log_csv", "write a CSV log per run into the output directory",
                        [](ScenarioConfig& c) -> bool& { return c.log_csv; }));
    return s;
  }();
  return specs;
}

const std::vector<std::string> kSweepAxes = {"variant", "learning_rate", "noise_std", "seed"};
const std::vector<std::string> kFileKeys = {"name", "threads"};

const KeySpec* FindSpec(const std::string& key) {
  for (const KeySpec& spec : Specs()) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

std::string JoinKeys() {
  std::string keys;
  for (const auto& key : ValidConfigKeys()) keys += (keys.empty() ? "" : ", ") + key;
  return keys;
}

/// Flattens nested maps into (dotted key, leaf node) pairs; sequences are leaves.
void Flatten(const YAML::Node& node, const std::string& prefix, std::vector<std::pair<std::string, YAML::Node>>& out,
             const std::string& source) {
  if (node.IsMap()) {
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      Flatten(item.second, prefix.empty() ? key : prefix + "." + key, out, source);
    }
  } else if (node.IsNull() && prefix.empty()) {
    // empty document
  } else {
    if (prefix.empty()) throw ConfigError(source + ": the top level must be a map of keys");
    out.emplace_back(prefix, node);
  }
}

class Loader {
 public:
  Loader(ScenarioFile& file, std::string source) : file_(file), source_(std::move(source)) {}

  void Apply(const std::string& key, const YAML::Node& value) {
    const std::string where = Where(source_, key);
    if (key == "name") {
      if (!value.IsScalar()) throw ConfigError(where + ": expected a single name");
      file_.name = value.as<std::string>();
    } else if (key == "threads") {
      const double v = ReadReal(value, where);
      if (v != std::floor(v) || v < 0 || v > 256) throw ConfigError(where + ": value must be an integer in [0, 256]");
      file_.threads = static_cast<int>(v);
    } else if (key.rfind("sweep.", 0) == 0) {
      ApplySweep(key.substr(6), value, where);
    } else if (const KeySpec* spec = FindSpec(key)) {
      if (!value.IsScalar()) throw ConfigError(where + ": expected a single value (" + spec->allowed + ")");
      spec->set(file_.base, value, where);
    } else {
      throw ConfigError(source_ + ": unknown key '" + key + "'; valid keys: " + JoinKeys());
    }
  }

 private:
  void ApplySweep(const std::string& axis, const YAML::Node& value, const std::string& where) {
    const KeySpec* spec = FindSpec(axis);
    bool is_axis = false;
    for (const auto& a : kSweepAxes) is_axis = is_axis || a == axis;
    if (!is_axis || spec == nullptr) {
      throw ConfigError(source_ + ": unknown sweep axis 'sweep." + axis +
                        "'; valid axes: sweep.variant, "
                        "sweep.learning_rate, sweep.noise_std, sweep.seed");
    }
    std::vector<YAML::Node> items;
    if (value.IsSequence()) {
      for (const auto& item : value) items.push_back(item);
    } else if (value.IsScalar()) {
      items.push_back(value);
    }
    if (items.empty()) throw ConfigError(where + ": expected a non-empty list of values (" + spec->allowed + ")");
    SweepSpec& sweep = file_.sweep;
    if (axis == "variant") sweep.variants.clear();
    if (axis == "learning_rate") sweep.learning_rates.clear();
    if (axis == "noise_std") sweep.noise_stds.clear();
    if (axis == "seed") sweep.seeds.clear();
    for (std::size_t i = 0; i < items.size(); ++i) {
      ScenarioConfig probe = file_.base;
      spec->set(probe, items[i], where + " entry " + std::to_string(i));
      if (axis == "variant") sweep.variants.push_back(probe.variant);
      if (axis == "learning_rate") sweep.learning_rates.push_back(probe.learning_rate);
      if (axis == "noise_std") sweep.noise_stds.push_back(probe.noise_std);
      if (axis == "seed") sweep.seeds.push_back(probe.seed);
    }
  }

  ScenarioFile& file_;
  std::string source_;
};

/// Checks that involve several keys.
void ValidateCombination(const ScenarioFile& file, const std::string& source) {
  const ScenarioConfig& c = file.base;
  if (c.gp.min_points > c.gp.window_size) {
    throw ConfigError(source + ": key 'gp.min_points' (" + std::to_string(c.gp.min_points) +
                      ") must be in [2, gp.window_size = " + std::to_string(c.gp.window_size) + "]");
  }
  if (c.plant.friction.static_friction < c.plant.friction.coulomb) {
    throw ConfigError(source + ": key 'plant.friction.static' must be >= plant.friction.coulomb");
  }
  const double ticks = c.duration_sec / c.control_period_sec;
  if (ticks > 1e8) throw ConfigError(source + ": duration_sec / control_period_sec must be <= 1e8 ticks");
  const auto& lo = c.gp.hyperparameters.lower;
  const auto& hi = c.gp.hyperparameters.upper;
  const auto& in = c.gp.initial;
  auto check = [&](const char* name, double l, double v, double h) {
    if (l > h) throw ConfigError(source + ": key 'gp.lower." + name + "' must be <= gp.upper." + name);
    if (v < l || v > h) {
      throw ConfigError(source + ": key 'gp.initial." + std::string(name) + "' (" + Range::Format(v) +
                        ") must lie in [gp.lower, gp.upper] = [" + Range::Format(l) + ", " + Range::Format(h) + "]");
    }
  };
  check("noise_std", lo.noise_std, in.noise_std, hi.noise_std);
  check("signal_std", lo.signal_std, in.signal_std, hi.signal_std);
  check("length_scale", lo.length_scale, in.length_scale, hi.length_scale);
}

}  // namespace

ScenarioFile LoadScenarioFile(const std::string& yaml_text, const std::string& source,
                              const std::vector<std::string>& overrides) {
  ScenarioFile file;
  std::vector<std::pair<std::string, YAML::Node>> entries;
  try {
    Flatten(YAML::Load(yaml_text), "", entries, source);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  Loader loader(file, source);
  for (const auto& [key, node] : entries) loader.Apply(key, node);
  Loader override_loader(file, "--set");
  for (const std::string& item : overrides) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError("--set '" + item + "': expected key=value; valid keys: " + JoinKeys());
    }
    YAML::Node value;
    try {
      value = YAML::Load(item.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError("--set '" + item + "': value is not valid YAML: " + e.what());
    }
    override_loader.Apply(item.substr(0, eq), value);
  }
  ValidateCombination(file, source);
  return file;
}

std::vector<std::string> ValidConfigKeys() {
  std::vector<std::string> keys = kFileKeys;
  for (const KeySpec& spec : Specs()) keys.push_back(spec.key);
  for (const auto& axis : kSweepAxes) keys.push_back("sweep." + axis);
  return keys;
}

std::string DescribeConfigKeys() {
  std::ostringstream out;
  const ScenarioConfig defaults;
  out << "  name                                 label of the scenario in reports\n"
      << "  threads                              worker threads, integer in [0, 256] (0 = all cores)\n";
  for (const KeySpec& spec : Specs()) {
    out << "  " << spec.key << std::string(spec.key.size() < 37 ? 37 - spec.key.size() : 1, ' ') << spec.meaning << "; "
        << spec.allowed << ", default " << spec.get(defaults) << "\n";
  }
  out << "  sweep.variant | sweep.learning_rate | sweep.noise_std | sweep.seed\n"
      << "                                       lists of values; every combination is one run\n";
  return out.str();
}

std::vector<std::pair<std::string, std::string>> FlattenConfig(const ScenarioConfig& config) {
  std::vector<std::pair<std::string, std::string>> values;
  for (const KeySpec& spec : Specs()) values.emplace_back(spec.key, spec.get(config));
  return values;
}

}  // namespace idlearn
