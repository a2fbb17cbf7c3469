#include "diagrams/cli/scenario_document.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "diagrams/config_error.h"
#include "tests/allocation_counter.h"
#include "tests/cli/nested_yaml_aliases.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using ::idlearn::testing::Lacks;
using ::idlearn::testing::MessagePart;

/// Passes if reading `yaml` (named "test.yaml") with `overrides` throws ConfigError naming every one of `parts`.
::testing::AssertionResult Refused(const std::string& yaml, const std::vector<std::string>& overrides,
                                   std::initializer_list<MessagePart> parts) {
  return ::idlearn::testing::ThrowsWithMessage<ConfigError>([&] { ReadScenarioDocument(yaml, "test.yaml", overrides); },
                                                            parts);
}

/// The dotted keys of `document`, in order.
std::vector<std::string> Keys(const ScenarioDocument& document) {
  std::vector<std::string> keys;
  for (const ScenarioEntry& entry : document.entries) keys.push_back(entry.key);
  return keys;
}

/// "<key>: [*a, *a, ...]" with `uses` aliases of the anchor `&a <value>` given first.
std::string AliasedList(const std::string& value, int uses) {
  std::string yaml = "value: &a " + value + "\nsweep:\n  seed: [";
  for (int i = 0; i < uses; ++i) yaml += i ? ", *a" : "*a";
  return yaml + "]\n";
}

TEST(ScenarioDocumentTest, EntriesAreTheFlattenedLeavesInFileOrderThenTheOverrides) {
  const ScenarioDocument document =
      ReadScenarioDocument("name: t\ngp:\n  window_size: 5\n  lower: {noise_std: 1}\nsweep:\n  seed: [1, 2]\n",
                           "test.yaml", {"gp.window_size=7", "sweep.gp.kappa=[0.1, 0.2]"});
  EXPECT_EQ(Keys(document), (std::vector<std::string>{"name", "gp.window_size", "gp.lower.noise_std", "sweep.seed",
                                                      "gp.window_size", "sweep.gp.kappa"}));
  const ScenarioEntry& seed = document.entries[3];
  EXPECT_TRUE(seed.is_list);
  EXPECT_EQ(seed.values, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(seed.source, "test.yaml");
  EXPECT_EQ(seed.line, 6);
  EXPECT_EQ(document.entries[1].line, 3);
  EXPECT_EQ(document.entries[4].source, "--set");  // an override of a key of the file is allowed
  EXPECT_EQ(document.entries[4].line, 0);
  EXPECT_EQ(document.entries[5].values, (std::vector<std::string>{"0.1", "0.2"}));
  EXPECT_TRUE(ReadScenarioDocument("", "test.yaml").entries.empty());
  EXPECT_TRUE(ReadScenarioDocument("# only a comment\n", "test.yaml").entries.empty());
}

TEST(ScenarioDocumentTest, AKeyGivenTwiceAtAnyLevelIsRefusedNamingItAndBothLines) {
  EXPECT_TRUE(Refused("a: 1\na: 1\n", {}, {"test.yaml", "key 'a' is given twice", "lines 1 and 2"}));
  // A second map under the same key is a duplicate even if its sub-keys differ.
  EXPECT_TRUE(Refused("gp:\n  window_size: 5\nseed: 1\ngp:\n  kappa: 0.1\n", {},
                      {"test.yaml", "key 'gp' is given twice", "lines 1 and 4"}));
  EXPECT_TRUE(Refused("gp:\n  lower:\n    noise_std: 1\n    noise_std: 2\n", {},
                      {"key 'gp.lower.noise_std' is given twice", "lines 3 and 4"}));
  EXPECT_TRUE(Refused("gp: {kappa: 0.1, kappa: 0.2}\n", {}, {"'gp.kappa'", "line 1 (columns 6 and 18)"}));
  // The same dotted key spelled two ways.
  EXPECT_TRUE(Refused("gp:\n  window_size: 5\ngp.window_size: 6\n", {},
                      {"test.yaml", "key 'gp.window_size' is given twice", "lines 2 and 3"}));
  EXPECT_TRUE(Refused("gp.lower: {noise_std: 1}\ngp:\n  lower: {noise_std: 2}\n", {},
                      {"'gp.lower.noise_std'", "lines 1 and 3"}));
  EXPECT_TRUE(Refused("sweep.seed: [1]\nsweep:\n  seed: [2]\n", {}, {"'sweep.seed'", "lines 1 and 3"}));
  // Different keys below one prefix are not duplicates, whatever their spelling.
  EXPECT_EQ(Keys(ReadScenarioDocument("gp.kappa: 0.1\ngp:\n  window_size: 5\nsweep: {gp.kappa: [0.2]}\n", "t")),
            (std::vector<std::string>{"gp.kappa", "gp.window_size", "sweep.gp.kappa"}));
}

TEST(ScenarioDocumentTest, TheSameKeyTwiceInTheOverridesIsRefused) {
  EXPECT_TRUE(Refused("", {"learning_rate=0.7", "seed=1", "learning_rate=0.8"},
                      {"--set", "key 'learning_rate' is overridden twice", "learning_rate=0.7", "learning_rate=0.8"}));
  EXPECT_TRUE(Refused("", {"sweep.seed=[1]", "sweep.seed=[2]"}, {"'sweep.seed'", "twice"}));
  EXPECT_TRUE(Refused("", {"seed=1", "seed=1"}, {"'seed'", "twice"}));
  EXPECT_NO_THROW(ReadScenarioDocument("seed: 1\n", "test.yaml", {"seed=2", "sweep.seed=[3]"}));
}

TEST(ScenarioDocumentTest, AnAliasMayRepeatASingleValueUpToTheLimits) {
  const ScenarioDocument document =
      ReadScenarioDocument("rate: &r 0.1\nsweep:\n  learning_rate: [*r, 0.2, *r]\n", "test.yaml");
  ASSERT_EQ(document.entries.size(), 2u);
  EXPECT_EQ(document.entries[1].values, (std::vector<std::string>{"0.1", "0.2", "0.1"}));
  // A quoted anchor stays quoted where an alias repeats it.
  EXPECT_TRUE(ReadScenarioDocument("a: &q \"0.1\"\nb: *q\n", "t").entries[1].IsQuoted(0));
  // At most kMaxScenarioAliasUses alias uses.
  EXPECT_EQ(ReadScenarioDocument(AliasedList("1", kMaxScenarioAliasUses), "t").entries[1].values.size(),
            static_cast<std::size_t>(kMaxScenarioAliasUses));
  EXPECT_TRUE(Refused(AliasedList("1", kMaxScenarioAliasUses + 1), {},
                      {"test.yaml", "line 3", "alias '*a'", "at most 100 aliases"}));
  // At most kMaxScenarioAliasBytes of text repeated by them.
  const std::string kilobyte(1024, 'x');
  const int fitting = static_cast<int>(kMaxScenarioAliasBytes / kilobyte.size());
  EXPECT_NO_THROW(ReadScenarioDocument(AliasedList(kilobyte, fitting), "t"));
  EXPECT_TRUE(Refused(AliasedList(kilobyte, fitting + 1), {}, {"alias '*a'", "at most 65536 bytes"}));
}

TEST(ScenarioDocumentTest, AnAliasOfAMapOrAListIsRefused) {
  EXPECT_TRUE(Refused("defaults: &d {kappa: 0.1}\ngp: *d\n", {},
                      {"test.yaml", "line 2, column 5", "alias '*d' (anchored at line 1)", "map or a list"}));
  EXPECT_TRUE(Refused("seeds: &s [1, 2]\nsweep: {seed: *s}\n", {}, {"alias '*s'", "map or a list"}));
  EXPECT_TRUE(Refused("", {"seed=*x"}, {"--set 'seed=*x'", "not valid YAML"}));  // no anchor in an override
}

TEST(ScenarioDocumentTest, NestedAliasesAreRefusedAtTheFirstAliasWithBoundedMemory) {
  for (const bool maps : {true, false}) {
    SCOPED_TRACE(maps ? "maps" : "lists");
    const std::string yaml = testing::NestedAliases(9, maps);  // would expand to 10^9 strings
    EXPECT_LT(yaml.size(), 1200u);
    std::int64_t allocations = 0;
    {
      testing::ScopedAllocationCounter counter;
      EXPECT_TRUE(Refused(yaml, {}, {"test.yaml", "line 2", "alias '*l0' (anchored at line 1)", "map or a list"}));
      allocations = counter.count();
    }
    // The parser and the message allocate per token of the text (a few hundred times), never per expanded node.
    EXPECT_LT(allocations, 5000);
  }
}

TEST(ScenarioDocumentTest, TextThatIsNotUtf8IsRefusedNamingTheByteAndLine) {
  EXPECT_TRUE(Refused("scenario: planar\nname: ab\xff\n", {},
                      {"test.yaml", "not UTF-8", "byte offset 25 (line 2, column 9)", "0xff"}));
  EXPECT_TRUE(Refused("name: \xe2\x82x\n", {}, {"test.yaml", "byte offset 6 (line 1, column 7)", "cut short"}));
  EXPECT_TRUE(Refused("name: x\xe2\x82", {}, {"test.yaml", "byte offset 7", "cut off by the end"}));
  EXPECT_TRUE(Refused("name: \xc0\xaf\n", {}, {"test.yaml", "overlong"}));
  EXPECT_TRUE(Refused("name: \xe0\x80\xaf\n", {}, {"test.yaml", "overlong"}));
  EXPECT_TRUE(Refused("# a comment \xed\xa0\x80\nseed: 1\n", {}, {"test.yaml", "line 1", "surrogate"}));
  EXPECT_TRUE(Refused(std::string("seed: 1\0\n", 9), {}, {"test.yaml", "control character 0x00"}));
  // A YAML escape that makes a control character is refused after the escapes are read.
  EXPECT_TRUE(Refused("name: \"a\\0b\"\n", {}, {"test.yaml", "line 1, column 7", "control character 0x00"}));
  // An override: the message shows the bytes escaped.
  EXPECT_TRUE(Refused("", {"name=x\xff"}, {"--set 'name=x\\xff'", "not UTF-8", "byte offset 6", "0xff"}));
  // Valid UTF-8 loads, byte for byte.
  const ScenarioDocument valid = ReadScenarioDocument(
      "name: \"\xc3\x9c"
      "berpr\xc3\xbc"
      "fung\"\nnote: \xf0\x9f\x99\x82\n",
      "test.yaml", {"other=\xe2\x82\xac"});
  ASSERT_EQ(valid.entries.size(), 3u);
  EXPECT_EQ(valid.entries[0].values.front(),
            "\xc3\x9c"
            "berpr\xc3\xbc"
            "fung");
  EXPECT_EQ(valid.entries[1].values.front(), "\xf0\x9f\x99\x82");
  EXPECT_EQ(valid.entries[2].values.front(), "\xe2\x82\xac");
}

TEST(ScenarioDocumentTest, QuotedValuesAreMarkedAndTagsRefused) {
  const ScenarioDocument document =
      ReadScenarioDocument("a: \"0.1\"\nb: 0.1\nc: '1'\nd: [1, \"2\"]\n", "test.yaml", {"e='3'", "f=3"});
  ASSERT_EQ(document.entries.size(), 6u);
  EXPECT_TRUE(document.entries[0].IsQuoted(0));
  EXPECT_FALSE(document.entries[1].IsQuoted(0));
  EXPECT_TRUE(document.entries[2].IsQuoted(0));
  EXPECT_FALSE(document.entries[3].IsQuoted(0));
  EXPECT_TRUE(document.entries[3].IsQuoted(1));
  EXPECT_TRUE(document.entries[4].IsQuoted(0));
  EXPECT_FALSE(document.entries[5].IsQuoted(0));
  EXPECT_TRUE(Refused("seed: !!int 5\n", {}, {"test.yaml", "line 1, column 7", "tag", "tag:yaml.org,2002:int"}));
  EXPECT_TRUE(Refused("gp: !custom {kappa: 0.1}\n", {}, {"test.yaml", "tag '!custom'"}));
}

TEST(ScenarioDocumentTest, ShapesOtherThanMapsOfValuesAndListsAreRefused) {
  EXPECT_TRUE(Refused("- 1\n- 2\n", {}, {"test.yaml", "top level must be a map"}));
  EXPECT_TRUE(Refused("just text\n", {}, {"test.yaml", "top level must be a map"}));
  EXPECT_TRUE(Refused("seed:\n", {}, {"test.yaml", "key 'seed' (line 1)", "got nothing"}));
  EXPECT_TRUE(Refused("sweep: {seed: [1, [2]]}\n", {}, {"key 'sweep.seed'", "single values"}));
  EXPECT_TRUE(Refused("sweep: {seed: [1, ~]}\n", {}, {"key 'sweep.seed'", "single values"}));
  EXPECT_TRUE(Refused("? [a, b]\n: 1\n", {}, {"test.yaml", "every key must be a name"}));
  EXPECT_TRUE(Refused("a: 1\n---\nb: 2\n---\nc: 3\n", {}, {"test.yaml", "holds 3 YAML documents"}));
  EXPECT_TRUE(Refused("gp: {window_size: [\n", {}, {"test.yaml", "not valid YAML"}));
  EXPECT_TRUE(Refused("", {"gp={window_size: 5}"}, {"--set", "'gp'", "single value or a list"}));
  EXPECT_TRUE(Refused("", {"seed="}, {"--set 'seed='", "single value or a list"}));
  EXPECT_TRUE(Refused("", {"seed"}, {"--set 'seed'", "key=value"}));
  EXPECT_TRUE(Refused("", {"seed=[1, [2]]"}, {"--set 'seed=[1, [2]]'", "single values", Lacks("test.yaml")}));
}

}  // namespace
}  // namespace idlearn
