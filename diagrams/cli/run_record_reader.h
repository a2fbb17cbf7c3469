#pragma once
/// @file
/// Reads the metrics of one run record of summary.json back into numbers (the inverse of the reports'
/// writers), for `idlearn merge`.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "diagrams/controller_variant.h"
#include "diagrams/run_status.h"

namespace idlearn {

/// The fields of one run record. Every accessor throws ConfigError naming the record (`where`) and the
/// field when the field is missing or of another type.
class RunRecordReader {
 public:
  /// Reads `record`, named `where` in messages (e.g. "out/shard-1-of-2/summary.json: run 4").
  RunRecordReader(const nlohmann::ordered_json& record, std::string where);

  /// A number; null (how JSON writes a NaN or an infinity) reads as NaN.
  double Real(const std::string& field) const;
  /// An integer.
  std::int64_t Integer(const std::string& field) const;
  /// An array of numbers (null entries read as NaN); an empty array reads as an empty vector.
  Eigen::VectorXd Vector(const std::string& field) const;

  /// A boolean.
  bool Boolean(const std::string& field) const;
  /// A string.
  std::string Text(const std::string& field) const;
  /// An array of exactly N numbers (null entries read as NaN).
  template <std::size_t N>
  std::array<double, N> Array(const std::string& field) const {
    const Eigen::VectorXd values = Vector(field);
    if (values.size() != static_cast<Eigen::Index>(N)) ThrowWrongSize(field, N);
    std::array<double, N> array{};
    for (std::size_t i = 0; i < N; ++i) array[i] = values[static_cast<Eigen::Index>(i)];
    return array;
  }

  /// Reads the fields AddRunStatus() writes ("status" and, unless it is "ok", "status_tick",
  /// "status_time_sec" and "status_reason") into r.status.
  template <class Result>
  void ReadStatus(Result& r) const {
    const std::string name = Text("status");
    if (!RunStatus::ParseKind(name, r.status.kind)) ThrowBadStatus(name);
    if (r.status.ok()) return;
    r.status.tick = Integer("status_tick");
    r.status.time_sec = Real("status_time_sec");
    r.status.reason = Text("status_reason");
  }
  /// Reads the fields AddGpFlags() writes (only for a GP+CONST run).
  template <class Result>
  void ReadGpFlags(Result& r) const {
    if (r.config.variant != ControllerVariant::kGpConst) return;
    r.gp_no_accepted_updates = Boolean("gp_no_accepted_updates");
    r.gp_inert = Boolean("gp_inert");
  }

  /// Reads the fields AddRunTiming() writes (ticks, tick_median_us, tick_p99_us, tick_max_us, wall_seconds).
  template <class Result>
  void ReadTiming(Result& r) const {
    r.ticks = Integer("ticks");
    r.tick_median_us = Real("tick_median_us");
    r.tick_p99_us = Real("tick_p99_us");
    r.tick_max_us = Real("tick_max_us");
    r.wall_seconds = Real("wall_seconds");
  }

 private:
  const nlohmann::ordered_json& Field(const std::string& field) const;
  [[noreturn]] void ThrowWrongSize(const std::string& field, std::size_t size) const;
  [[noreturn]] void ThrowBadStatus(const std::string& name) const;

  const nlohmann::ordered_json& record_;
  std::string where_;
};

}  // namespace idlearn
