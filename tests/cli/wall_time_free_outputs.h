#pragma once
/// @file
/// summary.json and table.md of a sweep with the wall-time figures removed, to compare the outputs of two
/// runs of one sweep (e.g. sharded and merged vs unsharded).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli/idlearn_program_fixture.h"

namespace idlearn::testing {

/// FOLDER/summary.json without "wall_seconds" and, in every run record, without wall_seconds,
/// tick_median_us, tick_p99_us, tick_max_us and real_time_factor.
inline nlohmann::ordered_json SummaryWithoutWallTimes(const std::filesystem::path& folder) {
  nlohmann::ordered_json root = nlohmann::ordered_json::parse(ReadFile(folder / "summary.json"));
  root.erase("wall_seconds");
  for (auto& run : root.at("runs")) {
    for (const char* field : {"wall_seconds", "tick_median_us", "tick_p99_us", "tick_max_us", "real_time_factor"}) {
      run.erase(field);
    }
  }
  return root;
}

/// FOLDER/table.md without the "real-time factor" column (the last one) of the per-run table of a KUKA
/// sweep; a planar table has no wall-time figures.
inline std::string TableWithoutWallTimes(const std::filesystem::path& folder) {
  std::istringstream lines(ReadFile(folder / "table.md"));
  std::string line, out;
  bool runs_table = false;
  while (std::getline(lines, line)) {
    if (line.rfind("## ", 0) == 0) runs_table = line == "## Runs";
    if (runs_table && line.size() > 1 && line.front() == '|' && line.back() == '|') {
      line = line.substr(0, line.rfind('|', line.size() - 2) + 1);
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace idlearn::testing
