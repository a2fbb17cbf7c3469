#pragma once
/// @file
/// The summary.json of one shard of a sweep (`idlearn run --shard K/N`), read back for `idlearn merge`.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/sweep_shard.h"

namespace idlearn {

/// A shard's summary: which sweep it belongs to, which shard it is and its runs' records.
class ShardSummary {
 public:
  /// Reads FOLDER/summary.json. Throws ConfigError naming the folder if there is none, if it is not JSON,
  /// if it is not the summary of a shard (no "shard" section: a whole sweep, or written before sharding
  /// existed) or if a field is missing or malformed (naming the field).
  static ShardSummary Read(const std::string& folder);

  const std::string& folder() const { return folder_; }
  /// FOLDER/summary.json.
  std::string path() const { return folder_ + "/summary.json"; }
  const nlohmann::ordered_json& root() const { return root_; }
  /// The scenario kind ("kind").
  const std::string& kind() const { return kind_; }
  /// The scenario's name ("scenario").
  const std::string& name() const { return name_; }
  /// Shard K of N ("shard").
  const SweepShard& shard() const { return shard_; }
  /// Number of runs of the whole sweep ("sweep.runs").
  std::size_t sweep_runs() const { return sweep_runs_; }
  /// The base configuration ("config"), key -> value text, in file order.
  const std::vector<std::pair<std::string, std::string>>& config() const { return config_; }
  /// The sweep's axes ("sweep.axes").
  const std::vector<SweepAxis>& axes() const { return axes_; }
  /// The run records ("runs"), in file order.
  const nlohmann::ordered_json& runs() const { return root_.at("runs"); }
  /// The index in the whole sweep of each record ("run" of each record), in file order.
  const std::vector<std::size_t>& run_indices() const { return run_indices_; }
  /// The shard's sweep wall time ("wall_seconds") [s].
  double wall_seconds() const { return wall_seconds_; }
  /// The summary without what differs between the shards of one sweep ("wall_seconds", "shard", "runs"):
  /// equal for all shards of one sweep.
  nlohmann::ordered_json SweepDescription() const;

 private:
  ShardSummary(std::string folder, nlohmann::ordered_json root, SweepShard shard)
      : folder_(std::move(folder)), root_(std::move(root)), shard_(shard) {}

  std::string folder_;
  nlohmann::ordered_json root_;
  std::string kind_, name_;
  SweepShard shard_;
  std::size_t sweep_runs_ = 0;
  std::vector<std::pair<std::string, std::string>> config_;
  std::vector<SweepAxis> axes_;
  std::vector<std::size_t> run_indices_;
  double wall_seconds_ = 0.0;
};

}  // namespace idlearn
