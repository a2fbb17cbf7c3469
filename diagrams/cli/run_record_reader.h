#pragma once
/// @file
/// Reads the metrics of one run record of summary.json back into numbers (the inverse of the reports'
/// writers), for `idlearn merge`.

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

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

  const nlohmann::ordered_json& record_;
  std::string where_;
};

}  // namespace idlearn
