#include "diagrams/cli/shard_summary.h"

#include <fstream>
#include <sstream>
#include <utility>

#include "diagrams/config_error.h"

namespace idlearn {
namespace {

/// root[key] of type `is_type` (described as `expected`), else ConfigError naming `where` and the key.
template <class IsType>
const nlohmann::ordered_json& Member(const nlohmann::ordered_json& object, const std::string& key,
                                     const std::string& where, IsType is_type, const std::string& expected) {
  const auto it = object.find(key);
  if (it == object.end()) throw ConfigError(where + ": field '" + key + "' is missing");
  if (!is_type(*it)) throw ConfigError(where + ": field '" + key + "': expected " + expected);
  return *it;
}

bool IsString(const nlohmann::ordered_json& v) { return v.is_string(); }
bool IsObject(const nlohmann::ordered_json& v) { return v.is_object(); }
bool IsArray(const nlohmann::ordered_json& v) { return v.is_array(); }
bool IsCount(const nlohmann::ordered_json& v) { return v.is_number_unsigned(); }
bool IsNumber(const nlohmann::ordered_json& v) { return v.is_number() || v.is_null(); }

}  // namespace

ShardSummary ShardSummary::Read(const std::string& folder) {
  const std::string path = folder + "/summary.json";
  std::ifstream stream(path);
  if (!stream) throw ConfigError(folder + ": no readable summary.json (not the output folder of `idlearn run`)");
  std::stringstream text;
  text << stream.rdbuf();
  nlohmann::ordered_json root = nlohmann::ordered_json::parse(text.str(), nullptr, false);
  if (root.is_discarded() || !root.is_object()) throw ConfigError(path + ": not a JSON object");
  if (!root.contains("shard")) {
    throw ConfigError(path +
                      ": not the summary of a shard (no field 'shard'; write shards with `idlearn run --shard K/N`)");
  }
  const nlohmann::ordered_json& shard = Member(root, "shard", path, IsObject, "an object {\"index\", \"count\"}");
  const auto index = Member(shard, "index", path + ": shard", IsCount, "an integer").get<std::size_t>();
  const auto count = Member(shard, "count", path + ": shard", IsCount, "an integer").get<std::size_t>();
  if (count < 1 || count > 1000000000 || index < 1 || index > count) {
    throw ConfigError(path + ": shard " + std::to_string(index) + "/" + std::to_string(count) +
                      ": expected 1 <= index <= count");
  }
  ShardSummary summary(folder, std::move(root), SweepShard(static_cast<int>(index), static_cast<int>(count)));
  const nlohmann::ordered_json& r = summary.root_;
  summary.kind_ = Member(r, "kind", path, IsString, "a scenario kind").get<std::string>();
  summary.name_ = Member(r, "scenario", path, IsString, "the scenario's name").get<std::string>();
  summary.wall_seconds_ =
      Member(r, "wall_seconds", path, IsNumber, "a number").is_null() ? 0.0 : r.at("wall_seconds").get<double>();
  for (const auto& [key, value] : Member(r, "config", path, IsObject, "an object of key: value").items()) {
    if (!value.is_string()) throw ConfigError(path + ": config key '" + key + "': expected its value as text");
    summary.config_.emplace_back(key, value.get<std::string>());
  }
  const nlohmann::ordered_json& sweep = Member(r, "sweep", path, IsObject, "an object {\"axes\", \"runs\"}");
  summary.sweep_runs_ = Member(sweep, "runs", path + ": sweep", IsCount, "an integer").get<std::size_t>();
  for (const auto& axis : Member(sweep, "axes", path + ": sweep", IsArray, "an array of axes")) {
    const std::string where = path + ": sweep axis";
    if (!axis.is_object()) throw ConfigError(where + ": expected an object {\"key\", \"values\"}");
    SweepAxis parsed{Member(axis, "key", where, IsString, "a key").get<std::string>(), {}};
    for (const auto& value : Member(axis, "values", where, IsArray, "an array of values")) {
      if (!value.is_string()) throw ConfigError(where + " '" + parsed.key + "': expected its values as text");
      parsed.values.push_back(value.get<std::string>());
    }
    summary.axes_.push_back(std::move(parsed));
  }
  for (const auto& run : Member(r, "runs", path, IsArray, "an array of run records")) {
    if (!run.is_object()) throw ConfigError(path + ": runs: expected run records (objects)");
    summary.run_indices_.push_back(
        Member(run, "run", path + ": run record", IsCount, "the run's index in the sweep").get<std::size_t>());
  }
  return summary;
}

nlohmann::ordered_json ShardSummary::SweepDescription() const {
  nlohmann::ordered_json description = root_;
  description.erase("wall_seconds");
  description.erase("shard");
  description.erase("runs");
  return description;
}

}  // namespace idlearn
