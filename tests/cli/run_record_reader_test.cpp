// RunRecordReader: the metrics of a summary.json run record, with errors naming the record and the field.

#include "diagrams/cli/run_record_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "diagrams/config_error.h"

namespace idlearn {
namespace {

const nlohmann::ordered_json kRecord = nlohmann::ordered_json::parse(
    R"({"run": 4, "error": 0.25, "diverged": null, "count": 7, "per_joint": [1.5, null, -2], "none": [],
        "text": "x"})");

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunRecordReaderTest, ReadsNumbersIntegersAndVectorsWithNullAsNaN) {
  const RunRecordReader record(kRecord, "s/summary.json: run 4");
  EXPECT_EQ(record.Real("error"), 0.25);
  EXPECT_TRUE(std::isnan(record.Real("diverged")));
  EXPECT_EQ(record.Real("count"), 7.0);
  EXPECT_EQ(record.Integer("count"), 7);
  const Eigen::VectorXd per_joint = record.Vector("per_joint");
  ASSERT_EQ(per_joint.size(), 3);
  EXPECT_EQ(per_joint[0], 1.5);
  EXPECT_TRUE(std::isnan(per_joint[1]));
  EXPECT_EQ(per_joint[2], -2.0);
  EXPECT_EQ(record.Vector("none").size(), 0);
}

TEST(RunRecordReaderTest, MissingOrMistypedFieldsNameTheRecordAndTheField) {
  const RunRecordReader record(kRecord, "s/summary.json: run 4");
  EXPECT_EQ(ErrorOf([&] { record.Real("absent"); }), "s/summary.json: run 4: field 'absent' is missing");
  EXPECT_EQ(ErrorOf([&] { record.Real("text"); }), "s/summary.json: run 4: field 'text': expected a number");
  EXPECT_EQ(ErrorOf([&] { record.Integer("error"); }), "s/summary.json: run 4: field 'error': expected an integer");
  EXPECT_EQ(ErrorOf([&] { record.Vector("count"); }),
            "s/summary.json: run 4: field 'count': expected an array of numbers");
  EXPECT_EQ(ErrorOf([] { RunRecordReader(nlohmann::ordered_json::array(), "r"); }),
            "r: expected a run record (a JSON object)");
}

}  // namespace
}  // namespace idlearn
