#include "diagrams/cli/run_record_reader.h"

#include <cmath>
#include <utility>

#include "diagrams/config_error.h"

namespace idlearn {
namespace {

/// A number or null (NaN); false for anything else.
bool ReadNumber(const nlohmann::ordered_json& value, double& number) {
  if (value.is_null()) {
    number = std::nan("");
    return true;
  }
  if (!value.is_number()) return false;
  number = value.get<double>();
  return true;
}

}  // namespace

RunRecordReader::RunRecordReader(const nlohmann::ordered_json& record, std::string where)
    : record_(record), where_(std::move(where)) {
  if (!record_.is_object()) throw ConfigError(where_ + ": expected a run record (a JSON object)");
}

const nlohmann::ordered_json& RunRecordReader::Field(const std::string& field) const {
  const auto it = record_.find(field);
  if (it == record_.end()) throw ConfigError(where_ + ": field '" + field + "' is missing");
  return *it;
}

double RunRecordReader::Real(const std::string& field) const {
  double number = 0.0;
  if (!ReadNumber(Field(field), number)) throw ConfigError(where_ + ": field '" + field + "': expected a number");
  return number;
}

std::int64_t RunRecordReader::Integer(const std::string& field) const {
  const nlohmann::ordered_json& value = Field(field);
  if (!value.is_number_integer()) throw ConfigError(where_ + ": field '" + field + "': expected an integer");
  return value.get<std::int64_t>();
}

bool RunRecordReader::Boolean(const std::string& field) const {
  const nlohmann::ordered_json& value = Field(field);
  if (!value.is_boolean()) throw ConfigError(where_ + ": field '" + field + "': expected true or false");
  return value.get<bool>();
}

std::string RunRecordReader::Text(const std::string& field) const {
  const nlohmann::ordered_json& value = Field(field);
  if (!value.is_string()) throw ConfigError(where_ + ": field '" + field + "': expected a string");
  return value.get<std::string>();
}

void RunRecordReader::ThrowWrongSize(const std::string& field, std::size_t size) const {
  throw ConfigError(where_ + ": field '" + field + "': expected an array of " + std::to_string(size) + " numbers");
}

void RunRecordReader::ThrowBadStatus(const std::string& name) const {
  throw ConfigError(where_ + ": field 'status': '" + name + "' is not one of ok, diverged, failed");
}

Eigen::VectorXd RunRecordReader::Vector(const std::string& field) const {
  const nlohmann::ordered_json& value = Field(field);
  if (!value.is_array()) throw ConfigError(where_ + ": field '" + field + "': expected an array of numbers");
  Eigen::VectorXd vector(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!ReadNumber(value[i], vector[static_cast<Eigen::Index>(i)])) {
      throw ConfigError(where_ + ": field '" + field + "' entry " + std::to_string(i) + ": expected a number");
    }
  }
  return vector;
}

}  // namespace idlearn
