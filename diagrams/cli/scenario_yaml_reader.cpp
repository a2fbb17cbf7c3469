#include "diagrams/cli/scenario_yaml_reader.h"

#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <optional>
#include <sstream>
#include <utility>

#include "diagrams/cli/utf8_text.h"
#include "diagrams/config_error.h"

namespace idlearn {

ScenarioYamlReader::Result ScenarioYamlReader::Read(const std::string& text, const std::string& message_prefix,
                                                    const std::string& entry_source, const std::string& value_key) {
  ScenarioYamlReader reader(message_prefix, entry_source, value_key);
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  while (parser.HandleNextDocument(reader)) {
  }
  return std::move(reader.result_);
}

ScenarioYamlReader::ScenarioYamlReader(std::string message_prefix, std::string entry_source, std::string value_key)
    : message_prefix_(std::move(message_prefix)),
      entry_source_(std::move(entry_source)),
      value_key_(std::move(value_key)) {}

ScenarioYamlReader::Position ScenarioYamlReader::PositionOf(const YAML::Mark& mark) {
  return {mark.line + 1, mark.column + 1};
}

std::string ScenarioYamlReader::At(const Position& position) const {
  return message_prefix_ + ": line " + std::to_string(position.line) + ", column " + std::to_string(position.column);
}

std::string ScenarioYamlReader::KeyName(const std::string& prefix, const std::string& key) const {
  return prefix.empty() ? key : prefix + "." + key;
}

void ScenarioYamlReader::OnDocumentStart(const YAML::Mark&) {
  ++result_.documents;
  stack_.clear();
  anchors_.clear();
}

void ScenarioYamlReader::OnDocumentEnd() {}

void ScenarioYamlReader::OnAnchor(const YAML::Mark& mark, const std::string& anchor_name) {
  pending_anchor_name_ = anchor_name;
  pending_anchor_position_ = PositionOf(mark);
}

void ScenarioYamlReader::CheckTag(const std::string& tag, const YAML::Mark& mark) const {
  // "?": no tag (a plain scalar or any collection); "!": a quoted scalar or the non-specific tag.
  if (tag == "?" || tag == "!") return;
  throw ConfigError(At(PositionOf(mark)) + ": the YAML tag '" + EscapeNonAscii(tag) +
                    "' is not used in scenario files; write the value without it");
}

void ScenarioYamlReader::RememberAnchor(YAML::anchor_t anchor, const Position& position, NodeKind kind,
                                        const std::string& value, bool quoted) {
  if (anchor == YAML::NullAnchor) return;
  if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
  Anchor& a = anchors_[anchor];
  a.name = pending_anchor_name_;
  a.position = pending_anchor_name_.empty() ? position : pending_anchor_position_;
  a.is_collection = kind == NodeKind::kMap || kind == NodeKind::kList;
  a.is_null = kind == NodeKind::kNull;
  a.quoted = quoted;
  a.value = value;
  pending_anchor_name_.clear();
}

void ScenarioYamlReader::OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) {
  if (result_.documents > 1) return;
  RememberAnchor(anchor, PositionOf(mark), NodeKind::kNull, "", false);
  Node(NodeKind::kNull, PositionOf(mark), "", false);
}

void ScenarioYamlReader::OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                                  const std::string& value) {
  if (result_.documents > 1) return;
  CheckTag(tag, mark);
  if (const std::optional<Utf8Problem> problem = FindUtf8Problem(value)) {
    throw ConfigError(At(PositionOf(mark)) + ": the value '" + EscapeNonAscii(value) +
                      "' (after its escapes) is not UTF-8 text: " + problem->reason);
  }
  const bool quoted = tag == "!";
  RememberAnchor(anchor, PositionOf(mark), NodeKind::kScalar, value, quoted);
  Node(NodeKind::kScalar, PositionOf(mark), value, quoted);
}

void ScenarioYamlReader::OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) {
  if (result_.documents > 1) return;
  const Position position = PositionOf(mark);
  if (anchor >= anchors_.size()) throw ConfigError(At(position) + ": alias of an unknown anchor");
  const Anchor& a = anchors_[anchor];
  const std::string alias =
      "alias '*" + EscapeNonAscii(a.name) + "' (anchored at line " + std::to_string(a.position.line) + ")";
  if (a.is_collection) {
    throw ConfigError(At(position) + ": " + alias +
                      " repeats a map or a list; in a scenario file an alias may repeat only a single value");
  }
  if (++alias_uses_ > kMaxScenarioAliasUses) {
    throw ConfigError(At(position) + ": " + alias + " is alias use number " + std::to_string(alias_uses_) +
                      "; a scenario file may use at most " + std::to_string(kMaxScenarioAliasUses) + " aliases");
  }
  alias_bytes_ += a.value.size();
  if (alias_bytes_ > kMaxScenarioAliasBytes) {
    throw ConfigError(At(position) + ": " + alias + " makes the aliases repeat " + std::to_string(alias_bytes_) +
                      " bytes of text; a scenario file's aliases may repeat at most " +
                      std::to_string(kMaxScenarioAliasBytes) + " bytes");
  }
  Node(a.is_null ? NodeKind::kNull : NodeKind::kScalar, position, a.value, a.quoted);
}

void ScenarioYamlReader::OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                                         YAML::EmitterStyle::value) {
  if (result_.documents > 1) return;
  CheckTag(tag, mark);
  RememberAnchor(anchor, PositionOf(mark), NodeKind::kList, "", false);
  Node(NodeKind::kList, PositionOf(mark), "", false);
}

void ScenarioYamlReader::OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                                    YAML::EmitterStyle::value) {
  if (result_.documents > 1) return;
  CheckTag(tag, mark);
  RememberAnchor(anchor, PositionOf(mark), NodeKind::kMap, "", false);
  Node(NodeKind::kMap, PositionOf(mark), "", false);
}

void ScenarioYamlReader::OnSequenceEnd() {
  if (result_.documents > 1) return;
  Frame frame = std::move(stack_.back());
  stack_.pop_back();
  AddLeaf(std::move(frame.entry), frame.key_position);
}

void ScenarioYamlReader::OnMapEnd() {
  if (result_.documents > 1) return;
  stack_.pop_back();
}

void ScenarioYamlReader::Node(NodeKind kind, const Position& position, const std::string& value, bool quoted) {
  auto begin_list = [&](const std::string& key, const Position& key_position) {
    Frame list;
    list.is_map = false;
    list.prefix = key;
    list.key_position = key_position;
    list.entry.key = key;
    list.entry.is_list = true;
    list.entry.source = entry_source_;
    list.entry.line = value_key_.empty() ? key_position.line : 0;
    stack_.push_back(std::move(list));
  };
  auto leaf = [&](const std::string& key, const Position& key_position) {
    ScenarioEntry entry{key, {value}, false, entry_source_};
    entry.quoted = {quoted};
    entry.line = value_key_.empty() ? key_position.line : 0;
    AddLeaf(std::move(entry), key_position);
  };

  if (stack_.empty()) {  // the document's root node
    if (value_key_.empty()) {
      if (kind == NodeKind::kNull) return;  // an empty document
      if (kind != NodeKind::kMap) throw ConfigError(message_prefix_ + ": the top level must be a map of keys");
      stack_.push_back(Frame{});
      return;
    }
    if (kind == NodeKind::kMap || kind == NodeKind::kNull) {
      throw ConfigError(message_prefix_ + ": key '" + value_key_ + "' needs a single value or a list");
    }
    if (kind == NodeKind::kList) {
      begin_list(value_key_, position);
    } else {
      leaf(value_key_, position);
    }
    return;
  }

  Frame& top = stack_.back();
  if (!top.is_map) {
    if (kind != NodeKind::kScalar) {
      throw ConfigError(At(position) + ": key '" + top.prefix + "': list entries must be single values");
    }
    top.entry.values.push_back(value);
    top.entry.quoted.push_back(quoted);
    return;
  }
  if (top.expecting_key) {
    if (kind != NodeKind::kScalar) {
      throw ConfigError(At(position) + ": every key must be a name" +
                        (top.prefix.empty() ? "" : " (in the map of key '" + top.prefix + "')"));
    }
    const auto [given, inserted] = top.keys.emplace(value, position);
    if (!inserted) {
      const Position first = given->second;
      const std::string where = first.line == position.line
                                    ? "line " + std::to_string(first.line) + " (columns " +
                                          std::to_string(first.column) + " and " + std::to_string(position.column) + ")"
                                    : "lines " + std::to_string(first.line) + " and " + std::to_string(position.line);
      throw ConfigError(message_prefix_ + ": key '" + KeyName(top.prefix, value) + "' is given twice, at " + where +
                        "; give each key once (a --set override may change a value of the file)");
    }
    top.key = value;
    top.key_position = position;
    top.expecting_key = false;
    return;
  }
  top.expecting_key = true;
  const std::string key = KeyName(top.prefix, top.key);
  const Position key_position = top.key_position;
  switch (kind) {
    case NodeKind::kScalar:
      leaf(key, key_position);
      return;
    case NodeKind::kNull:
      throw ConfigError(message_prefix_ + ": key '" + key + "' (line " + std::to_string(key_position.line) +
                        "): expected a value, got nothing");
    case NodeKind::kList:
      begin_list(key, key_position);
      return;
    case NodeKind::kMap: {
      Frame map;
      map.prefix = key;
      stack_.push_back(std::move(map));  // invalidates `top`
      return;
    }
  }
}

void ScenarioYamlReader::AddLeaf(ScenarioEntry entry, const Position& position) {
  const auto [given, inserted] = leaves_.emplace(entry.key, position);
  if (!inserted) {
    // Different spellings of one dotted key; a key given twice in one map is refused before this.
    const std::size_t dot = entry.key.find('.');
    throw ConfigError(message_prefix_ + ": key '" + entry.key + "' is given twice, at lines " +
                      std::to_string(given->second.line) + " and " + std::to_string(position.line) + " ('" +
                      entry.key.substr(0, dot) + ": {" + entry.key.substr(dot + 1) + ": ...}' and '" + entry.key +
                      ": ...' are the same key); give each key once");
  }
  result_.entries.push_back(std::move(entry));
}

}  // namespace idlearn
