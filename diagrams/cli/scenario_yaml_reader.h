#pragma once
/// @file
/// Reads the YAML text of a scenario file (or of one `--set` value) into flattened entries, from the
/// parser's events, without building a node tree: aliases are never expanded beyond their limits.

#include <yaml-cpp/eventhandler.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_document.h"

namespace idlearn {

/// Turns the events of a YAML parser into ScenarioEntry leaves, refusing on the way (with a ConfigError
/// naming the source, the key and the line) what a configuration must not hold: a key given twice in one
/// map or twice as the same dotted key (`gp: {window_size: 5}` and `gp.window_size: 6`), a key that is
/// not a name, an alias of a map or a list, more than kMaxScenarioAliasUses aliases or more than
/// kMaxScenarioAliasBytes of text repeated by them, an explicit tag other than `!`, a value that is not
/// UTF-8 text after its escapes, a value of another shape than a scalar or a list of scalars.
class ScenarioYamlReader final : public YAML::EventHandler {
 public:
  /// What Read found.
  struct Result {
    std::vector<ScenarioEntry> entries;  ///< the leaves of the first document, in file order
    int documents = 0;                   ///< number of YAML documents in the text
  };

  /// Reads `text`. With an empty `value_key` it is a scenario file: a map of nested maps (or no document);
  /// with a `value_key` it is that key's value: a scalar or a list of scalars (a `--set` override).
  /// Messages start with `message_prefix` (e.g. the file name); entries carry `entry_source`.
  /// Throws ConfigError for the cases above and YAML::Exception for text that is not YAML.
  static Result Read(const std::string& text, const std::string& message_prefix, const std::string& entry_source,
                     const std::string& value_key = "");

  void OnDocumentStart(const YAML::Mark& mark) override;
  void OnDocumentEnd() override;
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override;
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override;
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override;
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value style) override;
  void OnSequenceEnd() override;
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value style) override;
  void OnMapEnd() override;
  void OnAnchor(const YAML::Mark& mark, const std::string& anchor_name) override;

 private:
  /// A place in the text, counted from 1.
  struct Position {
    int line = 0;
    int column = 0;
  };
  /// What an anchor names: a single value (or nothing), or a map or list that an alias may not repeat.
  struct Anchor {
    std::string name;
    Position position;
    bool is_collection = false;
    bool is_null = false;
    bool quoted = false;
    std::string value;
  };
  /// A map or a list being read.
  struct Frame {
    bool is_map = true;
    std::string prefix;                    ///< dotted key of the map ("" at the top) or of the list
    bool expecting_key = true;             ///< map: the next node is a key
    std::string key;                       ///< map: the key whose value comes next
    Position key_position;                 ///< map: where that key is
    std::map<std::string, Position> keys;  ///< map: every key given so far
    ScenarioEntry entry;                   ///< list: the entry being filled
  };
  enum class NodeKind { kScalar, kNull, kMap, kList };

  ScenarioYamlReader(std::string message_prefix, std::string entry_source, std::string value_key);

  static Position PositionOf(const YAML::Mark& mark);
  std::string At(const Position& position) const;
  std::string KeyName(const std::string& prefix, const std::string& key) const;
  void CheckTag(const std::string& tag, const YAML::Mark& mark) const;
  void RememberAnchor(YAML::anchor_t anchor, const Position& position, NodeKind kind, const std::string& value,
                      bool quoted);
  /// Places a node of `kind` (for a scalar: `value`, `quoted`) where the document expects the next one.
  void Node(NodeKind kind, const Position& position, const std::string& value, bool quoted);
  void AddLeaf(ScenarioEntry entry, const Position& position);

  std::string message_prefix_;
  std::string entry_source_;
  std::string value_key_;
  Result result_;
  std::vector<Frame> stack_;
  std::vector<Anchor> anchors_;  ///< indexed by the parser's anchor number
  std::string pending_anchor_name_;
  Position pending_anchor_position_;
  std::map<std::string, Position> leaves_;  ///< every dotted key given so far
  int alias_uses_ = 0;
  std::size_t alias_bytes_ = 0;
};

}  // namespace idlearn
