#include "diagrams/cli/merge_command.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "diagrams/cli/atomic_file.h"
#include "diagrams/cli/output_folder.h"
#include "diagrams/cli/scenario_kind.h"
#include "diagrams/cli/unfinished_runs.h"
#include "diagrams/config_error.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;

/// The first field (dotted path) in which `a` and `b` differ, with both values; empty if they are equal.
std::string FirstDifference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b, const std::string& path) {
  if (a == b) return "";
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      const std::string field = path.empty() ? key : path + "." + key;
      if (!b.contains(key)) return "field '" + field + "' is missing in one of them";
      const std::string difference = FirstDifference(value, b.at(key), field);
      if (!difference.empty()) return difference;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return "field '" + (path.empty() ? key : path + "." + key) + "' is missing in one of them";
    }
  }
  return "field '" + path + "' is " + a.dump() + " in one and " + b.dump() + " in the other";
}

/// The scenario kind named `name` that can merge, else ConfigError naming `where`.
const ScenarioKind& MergingKind(const std::string& name, const std::string& where) {
  std::string names;
  for (const ScenarioKind& kind : ScenarioKinds()) {
    if (kind.merge == nullptr) continue;
    if (kind.name == name) return kind;
    names += (names.empty() ? "" : ", ") + kind.name;
  }
  throw ConfigError(where + ": field 'kind': '" + name + "' is not a scenario kind with sweeps (" + names + ")");
}

/// The text of `path`; std::runtime_error naming it if it cannot be read.
std::string ReadText(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error("cannot read " + path.string());
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

}  // namespace

CLI::App* AddMergeCommand(CLI::App& app, MergeRequest& request) {
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Combine the output folders of the N shards of one sweep (`idlearn run --shard K/N`) into the summary.json "
      "and table.md of the whole sweep; write DIR/summary.json and DIR/table.md");
  merge->add_option("folders", request.folders, "The output folders of all N shards (each once, in any order)")
      ->required();
  merge->add_option("--out", request.out_dir, "Output directory (default: out/<scenario name>)");
  merge->footer(
      "The merged files equal those of an unsharded run of the sweep except for the wall-time figures "
      "(wall_seconds, tick_*_us, real_time_factor: each run's are the ones its shard measured; the top-level "
      "wall_seconds is the sum of the shards'; the KUKA table's real-time factor column). The shards' per-run CSV logs "
      "are copied into DIR. Exit code 2, "
      "nothing written, for folders of different sweeps, a missing or repeated shard, or overlapping runs; exit code 3 "
      "if a run's record has a status other than ok (the records keep their status).");
  return merge;
}

MergedSweep CollectShards(const std::vector<ShardSummary>& shards) {
  if (shards.empty()) throw ConfigError("merge: no shard folders given");
  const ShardSummary& first = shards.front();
  const int count = first.shard().count();
  std::map<int, const ShardSummary*> by_index;
  std::map<std::size_t, const ShardSummary*> by_run;
  for (const ShardSummary& shard : shards) {
    if (&shard != &first) {
      const std::string difference = FirstDifference(first.SweepDescription(), shard.SweepDescription(), "");
      if (!difference.empty()) {
        throw ConfigError(
            fmt::format("{}: not a shard of the same sweep as {}: {}", shard.folder(), first.folder(), difference));
      }
    }
    if (shard.shard().count() != count) {
      throw ConfigError(fmt::format("{}: shard {} of a sweep split into {} shards, but {} is shard {} of {}",
                                    shard.folder(), shard.shard().ToString(), shard.shard().count(), first.folder(),
                                    first.shard().ToString(), count));
    }
    const auto [slot, inserted] = by_index.emplace(shard.shard().index(), &shard);
    if (!inserted) {
      throw ConfigError(
          fmt::format("{} and {} are both shard {}", slot->second->folder(), shard.folder(), shard.shard().ToString()));
    }
    for (const std::size_t run : shard.run_indices()) {
      const auto [owner, fresh] = by_run.emplace(run, &shard);
      if (!fresh) {
        throw ConfigError(
            fmt::format("{}: run {} is also in {} (overlapping shards)", shard.folder(), run, owner->second->folder()));
      }
      if (run >= shard.sweep_runs()) {
        throw ConfigError(
            fmt::format("{}: run {} is outside the sweep's runs [0, {})", shard.folder(), run, shard.sweep_runs()));
      }
      if (!shard.shard().Contains(run)) {
        throw ConfigError(
            fmt::format("{}: run {} does not belong to shard {} (shard K holds the runs i with "
                        "i mod {} = K - 1)",
                        shard.folder(), run, shard.shard().ToString(), count));
      }
    }
  }
  for (int index = 1; index <= count; ++index) {
    if (by_index.count(index) == 0) {
      std::string given;
      for (const auto& [k, shard] : by_index)
        given += fmt::format("{}{} ({})", given.empty() ? "" : ", ", k, shard->folder());
      throw ConfigError(fmt::format("merge: shard {}/{} is missing (given: shards {})", index, count, given));
    }
  }
  for (std::size_t run = 0; run < first.sweep_runs(); ++run) {
    if (by_run.count(run) == 0) {
      const SweepShard owner(static_cast<int>(run % count) + 1, count);
      throw ConfigError(fmt::format("{}: run {} of shard {} is missing", by_index.at(owner.index())->folder(), run,
                                    owner.ToString()));
    }
  }
  MergedSweep sweep;
  sweep.kind = first.kind();
  sweep.name = first.name();
  sweep.source = first.path();
  sweep.config = first.config();
  sweep.axes = first.axes();
  for (const ShardSummary& shard : shards) sweep.wall_seconds += shard.wall_seconds();
  for (const auto& [run, shard] : by_run) {
    const auto& indices = shard->run_indices();
    const std::size_t position =
        static_cast<std::size_t>(std::find(indices.begin(), indices.end(), run) - indices.begin());
    sweep.records.push_back(shard->runs().at(position));
    sweep.record_sources.push_back(fmt::format("{}: run {}", shard->path(), run));
  }
  return sweep;
}

int RunMergeCommand(const MergeRequest& request, std::ostream& out) {
  std::vector<ShardSummary> shards;
  for (const std::string& folder : request.folders) shards.push_back(ShardSummary::Read(folder));
  const MergedSweep sweep = CollectShards(shards);
  const std::string out_dir = request.out_dir.empty() ? DefaultOutputFolder(sweep.name) : request.out_dir;
  for (const ShardSummary& shard : shards) {
    std::error_code error;
    if (fs::exists(out_dir) && fs::equivalent(out_dir, shard.folder(), error)) {
      throw ConfigError("--out " + out_dir + ": is the shard folder " + shard.folder() +
                        " (its summary.json would be overwritten); choose another folder");
    }
  }
  const MergedReport report = MergingKind(sweep.kind, sweep.source).merge(sweep);

  // The report code must reproduce every shard's record and the sweep's description exactly.
  nlohmann::ordered_json merged = nlohmann::ordered_json::parse(report.summary_json);
  nlohmann::ordered_json expected = shards.front().root();
  expected.erase("shard");
  expected["wall_seconds"] = merged.at("wall_seconds");
  expected["runs"] = sweep.records;
  const std::string difference = FirstDifference(expected, merged, "");
  if (!difference.empty()) {
    throw std::runtime_error("merge: the merged summary does not reproduce the shards' summaries (" + difference +
                             "); were the shards written by another version of idlearn?");
  }

  std::vector<std::pair<fs::path, std::string>> files;
  const std::regex run_log(R"(run([0-9]+)_.*\.csv)");
  for (const ShardSummary& shard : shards) {
    for (const auto& entry : fs::directory_iterator(shard.folder())) {
      std::smatch match;
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && std::regex_match(name, match, run_log) &&
          shard.shard().Contains(std::stoul(match[1].str()))) {
        files.emplace_back(entry.path(), name);
      }
    }
  }
  fs::create_directories(out_dir);
  for (const auto& [from, name] : files) WriteFileAtomically(out_dir + "/" + name, ReadText(from));
  WriteFileAtomically(out_dir + "/summary.json", report.summary_json);
  WriteFileAtomically(out_dir + "/table.md", report.table_md);
  out << report.table_md
      << fmt::format("\nMerged {} shards ({} runs): {}/summary.json, {}/table.md\n", shards.size(),
                     sweep.records.size(), out_dir, out_dir);
  if (report.unfinished_runs > 0) {
    out << fmt::format("{} of {} runs did not finish (see table.md); exit code {}\n", report.unfinished_runs,
                       sweep.records.size(), kExitRunsDidNotFinish);
    return kExitRunsDidNotFinish;
  }
  return 0;
}

}  // namespace idlearn
