// End-to-end tests of what `idlearn run` refuses while loading a scenario: each refusal is exit code 2 with a
// message naming the file or the key, before any output folder is made.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli/idlearn_program_fixture.h"
#include "tests/cli/nested_yaml_aliases.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;
using testing::Invocation;
using ScenarioLoadingCliTest = testing::IdlearnProgramTest;

/// Writes `text` to the scratch file `name` and returns its path.
std::string WriteScenario(const fs::path& scratch, const std::string& name, const std::string& text) {
  const fs::path path = scratch / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

/// Expects `r` to be a usage error whose message holds every one of `parts`.
void ExpectRefused(const Invocation& r, const std::vector<std::string>& parts, const std::string& label) {
  EXPECT_EQ(r.exit_code, 2) << label << ": " << r.err;
  for (const std::string& part : parts) EXPECT_NE(r.err.find(part), std::string::npos) << label << ": " << r.err;
}

TEST_F(ScenarioLoadingCliTest, KeysGivenTwiceAreUsageErrorsNamingTheKeyAndBothLines) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> files = {
      {"scenario: planar\nseed: 1\nseed: 1\n", {"key 'seed' is given twice, at lines 2 and 3"}},
      {"scenario: planar\ngp:\n  window_size: 20\nseed: 1\ngp:\n  kappa: 0.2\n",
       {"key 'gp' is given twice, at lines 2 and 5"}},
      {"scenario: planar\ngp:\n  lower:\n    noise_std: 1\n    noise_std: 2\n",
       {"key 'gp.lower.noise_std' is given twice, at lines 4 and 5"}},
      {"scenario: planar\ngp: {window_size: 5}\ngp.window_size: 6\n",
       {"key 'gp.window_size' is given twice, at lines 2 and 3"}},
  };
  int index = 0;
  std::set<std::string> written;
  for (const auto& [yaml, parts] : files) {
    const std::string name = "twice_" + std::to_string(index++) + ".yaml";
    written.insert(name);
    const std::string path = WriteScenario(scratch_, name, yaml);
    std::vector<std::string> expected = parts;
    expected.push_back(path);
    ExpectRefused(Invoke({"run", path, "--quiet"}), expected, yaml);
  }
  // Overriding a key of the file is what --set is for; overriding it twice is an error.
  const std::string path = WriteScenario(scratch_, "once.yaml", "scenario: planar\nduration_sec: 0.05\nseed: 1\n");
  written.insert("once.yaml");
  ExpectRefused(Invoke({"run", path, "--set", "seed=2", "--set", "seed=3", "--quiet"}),
                {"--set", "key 'seed' is overridden twice", "seed=2", "seed=3"}, "--set twice");
  EXPECT_EQ(Entries(scratch_), written);  // no output folder
  const Invocation once = Invoke({"run", path, "--set", "seed=2", "--quiet", "--out", (scratch_ / "o").string()});
  EXPECT_EQ(once.exit_code, 0) << once.err;
}

TEST_F(ScenarioLoadingCliTest, NestedAliasesAreAUsageErrorNamingTheAlias) {
  const std::string yaml =
      testing::NestedAliases(9, true, "scenario: planar\n");  // 0.8 KB that would expand to 10^9 strings
  ASSERT_LT(yaml.size(), 1200u);
  const std::string path = WriteScenario(scratch_, "laughs.yaml", yaml);
  ExpectRefused(Invoke({"run", path, "--quiet"}), {path, "line 3", "alias '*l0'", "map or a list"}, "laughs");
  EXPECT_EQ(Entries(scratch_), (std::set<std::string>{"laughs.yaml"}));
}

TEST_F(ScenarioLoadingCliTest, TextThatIsNotUtf8IsAUsageErrorNamingTheFileAndTheByte) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"scenario: planar\nname: ab\xff\n", "byte offset 25 (line 2, column 9): byte 0xff"},
      {"scenario: planar\nname: \xe2\x82x\n", "byte offset 23 (line 2, column 7): the 3-byte sequence"},
      {"scenario: planar\nname: \xc0\xaf\n", "byte offset 23 (line 2, column 7): byte 0xc0 starts an overlong"},
      {"scenario: planar\nname: \xe0\x80\xaf\n", "is an overlong encoding"},
  };
  std::set<std::string> written;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string name = "bad_utf8_" + std::to_string(i) + ".yaml";
    written.insert(name);
    const std::string path = WriteScenario(scratch_, name, files[i].first);
    // Without --out the name would give the output folder: nothing may be written before the refusal.
    ExpectRefused(Invoke({"run", path, "--quiet"}), {path, "not UTF-8 text", files[i].second}, name);
  }
  ExpectRefused(Invoke({"run", "planar_single", "--set", "name=x\xff", "--quiet"}),
                {"--set 'name=x\\xff'", "not UTF-8 text", "byte offset 6"}, "--set");
  EXPECT_EQ(Entries(scratch_), written);
  // Valid UTF-8 runs (the default folder is the name made a safe folder name).
  const std::string path = WriteScenario(scratch_, "valid.yaml",
                                         "scenario: planar\nname: \"\xc3\x9c"
                                         "berpr\xc3\xbc"
                                         "fung\"\nduration_sec: 0.05\n");
  const Invocation valid = Invoke({"run", path, "--quiet"});
  ASSERT_EQ(valid.exit_code, 0) << valid.err;
  EXPECT_TRUE(fs::exists(scratch_ / "out" / "__berpr__fung" / "summary.json"));
}

TEST_F(ScenarioLoadingCliTest, StringsWhereNumbersAreExpectedAreUsageErrorsSayingWhatWasExpected) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> overrides = {
      {"gp.window_size=abc", {"key 'gp.window_size'", "expected an integer in [2, 1000], got 'abc'"}},
      {"learning_rate=\"0.1\"", {"key 'learning_rate'", "expected a number in [0, inf)", "quoted string \"0.1\""}},
      {"duration_sec=1e400", {"key 'duration_sec'", "expected a number in (0, inf), got '1e400'", "too large"}},
      {"duration_sec=0x10", {"key 'duration_sec'", "expected a number in (0, inf), got '0x10'", "decimal"}},
      {"seed=1.5", {"key 'seed'", "expected an integer in [0, 2147483647], got '1.5'"}},
      {"gp.window_size=12abc", {"key 'gp.window_size'", "expected an integer in [2, 1000], got '12abc'"}},
      {"learning_rate=[0.1]", {"key 'learning_rate'", "expected a single value (a number in [0, inf))", "[0.1]"}},
      {"sweep.learning_rate=[0.1, abc]", {"key 'sweep.learning_rate' entry 1", "a number in [0, inf), got 'abc'"}},
  };
  for (const auto& [item, parts] : overrides) {
    std::vector<std::string> expected = parts;
    expected.push_back("--set");
    ExpectRefused(Invoke({"run", "planar_single", "--set", item, "--quiet"}), expected, item);
  }
  // The same in a file names the file.
  const std::string path = WriteScenario(scratch_, "quoted.yaml", "scenario: planar\nlearning_rate: \"0.1\"\n");
  ExpectRefused(Invoke({"run", path, "--quiet"}), {path, "key 'learning_rate'", "quoted string \"0.1\""}, path);
  EXPECT_EQ(Entries(scratch_), (std::set<std::string>{"quoted.yaml"}));
}

}  // namespace
}  // namespace idlearn
