#pragma once
/// @file
/// The keys of a scenario kind's configuration: how each is read from text, checked, written and described.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/config_error.h"
#include "diagrams/config_values.h"

namespace idlearn {

/// One configuration key of a `Config` struct.
template <class Config>
struct ConfigKey {
  using Setter = std::function<void(Config&, const std::string& text, const std::string& where)>;
  using Getter = std::function<std::string(const Config&)>;
  ConfigKey(std::string key_name, std::string allowed_values, std::string key_meaning, Setter setter, Getter getter)
      : key(std::move(key_name)),
        allowed(std::move(allowed_values)),
        meaning(std::move(key_meaning)),
        set(std::move(setter)),
        get(std::move(getter)) {}

  std::string key;      ///< dotted name, e.g. "gp.window_size"
  std::string allowed;  ///< printed range or list of values
  std::string meaning;  ///< one line for --help, with the unit
  /// What a value must be, for messages: "a number in (0, inf)", "an integer in [2, 1000]", "true or false".
  std::string expected;
  /// Free text or one of a list of names: a quoted YAML string is a valid value. Keys that take a number or a
  /// boolean refuse a quoted value (YAML reads `"0.1"` as a string).
  bool takes_text = false;
  /// Parses `text` (a YAML scalar) into the config; throws ConfigError prefixed by `where`, naming the text found
  /// and the value expected.
  Setter set;
  /// The current value as text that `set` reads back to the same value ("[a, b, c]" for a list key).
  Getter get;
  /// For a key whose value is a list of exactly `list_size` numbers (0: a single value): parses the items.
  std::size_t list_size = 0;
  std::function<void(Config&, const std::vector<std::string>& items, const std::string& where)> set_list;
};

/// The key schema of one scenario kind (each provided scenario declares its own beside its config struct).
/// Keys are declared once, in order; `Set` parses and range-checks one value; `Validate` runs the checks
/// that involve several keys. Text in, text out: no file format is assumed here.
template <class Config>
class ConfigSchema {
 public:
  /// A number in `range`; `field` returns the member it sets.
  ConfigSchema& Real(std::string key, ConfigRange range, std::string meaning, std::function<double&(Config&)> field) {
    const std::string allowed = range.ToString();
    const std::string expected = "a number in " + allowed;
    return Add({std::move(key), allowed, std::move(meaning),
                [=](Config& c, const std::string& text, const std::string& where) {
                  const double value = ReadReal(text, where, expected);
                  if (!range.Contains(value)) {
                    throw ConfigError(where + ": value " + FormatConfigReal(value) + " is outside the allowed range " +
                                      allowed);
                  }
                  field(c) = value;
                },
                [=](const Config& c) {
                  Config copy = c;
                  return FormatConfigReal(field(copy));
                }},
               expected);
  }
  /// A list of exactly `size` numbers, each in `range` (e.g. a position [x, y, z]); `field` returns the
  /// member (of that size) it sets. A list key is not a sweep axis.
  ConfigSchema& RealList(std::string key, std::size_t size, ConfigRange range, std::string meaning,
                         std::function<Eigen::Ref<Eigen::VectorXd>(Config&)> field) {
    const std::string allowed = "a list of " + std::to_string(size) + " numbers in " + range.ToString();
    ConfigKey<Config> k{std::move(key), allowed, std::move(meaning),
                        [allowed](Config&, const std::string&, const std::string& where) {
                          throw ConfigError(where + ": expected " + allowed);
                        },
                        [=](const Config& c) {
                          Config copy = c;
                          const Eigen::Ref<Eigen::VectorXd> values = field(copy);
                          std::string text = "[";
                          for (Eigen::Index i = 0; i < values.size(); ++i) {
                            text += (i ? ", " : "") + FormatConfigReal(values[i]);
                          }
                          return text + "]";
                        }};
    k.list_size = size;
    k.expected = allowed;
    k.set_list = [=](Config& c, const std::vector<std::string>& items, const std::string& where) {
      if (items.size() != size) {
        throw ConfigError(where + ": expected " + allowed + ", got " + std::to_string(items.size()) + " values");
      }
      Eigen::VectorXd values(static_cast<Eigen::Index>(size));  // all checked before any is written
      for (std::size_t i = 0; i < size; ++i) {
        const double value =
            ReadReal(items[i], where + " entry " + std::to_string(i), "a number in " + range.ToString());
        if (!range.Contains(value)) {
          throw ConfigError(where + " entry " + std::to_string(i) + ": value " + FormatConfigReal(value) +
                            " is outside the allowed range " + range.ToString());
        }
        values[static_cast<Eigen::Index>(i)] = value;
      }
      field(c) = values;
    };
    return Add(std::move(k));
  }
  /// An integer in [min, max].
  ConfigSchema& Integer(std::string key, std::int64_t min, std::int64_t max, std::string meaning,
                        std::function<void(Config&, std::int64_t)> set,
                        std::function<std::int64_t(const Config&)> get) {
    const std::string allowed = "integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    const std::string expected = "an " + allowed;
    return Add({std::move(key), allowed, std::move(meaning),
                [=](Config& c, const std::string& text, const std::string& where) {
                  std::int64_t value = 0;
                  if (!ParseConfigInteger(text, value) || value < min || value > max) {
                    const std::string reason = ExplainNotAConfigReal(text);
                    throw ConfigError(where + ": expected " + expected + ", got '" + text + "'" +
                                      (reason.empty() ? "" : " (" + reason + ")"));
                  }
                  set(c, value);
                },
                [=](const Config& c) { return std::to_string(get(c)); }},
               expected);
  }
  /// true or false.
  ConfigSchema& Boolean(std::string key, std::string meaning, std::function<bool&(Config&)> field) {
    return Add({std::move(key), "true or false", std::move(meaning),
                [=](Config& c, const std::string& text, const std::string& where) {
                  bool value = false;
                  if (!ParseConfigBool(text, value)) {
                    throw ConfigError(where + ": expected true or false, got '" + text + "'");
                  }
                  field(c) = value;
                },
                [=](const Config& c) {
                  Config copy = c;
                  return std::string(field(copy) ? "true" : "false");
                }},
               "true or false");
  }
  /// Free text, e.g. a file path (any single YAML value, empty allowed: `''`); `field` returns the member it sets.
  /// The value is not checked here (check it in a CrossCheck, naming the key).
  ConfigSchema& Text(std::string key, std::string meaning, std::function<std::string&(Config&)> field) {
    return Add({std::move(key), "text", std::move(meaning),
                [=](Config& c, const std::string& text, const std::string&) { field(c) = text; },
                [=](const Config& c) {
                  Config copy = c;
                  return field(copy);
                }},
               "text", true);
  }
  /// One of the names in `allowed`; `set` throws std::invalid_argument for any other name.
  ConfigSchema& Choice(std::string key, std::string allowed, std::string meaning,
                       std::function<void(Config&, const std::string&)> set,
                       std::function<std::string(const Config&)> get) {
    return Add({std::move(key), allowed, std::move(meaning),
                [=](Config& c, const std::string& text, const std::string& where) {
                  try {
                    set(c, text);
                  } catch (const std::invalid_argument&) {
                    throw ConfigError(where + ": value '" + text + "' is not one of " + allowed);
                  }
                },
                std::move(get)},
               "one of " + allowed, true);
  }
  /// Adds the check of values that involve several keys; it throws ConfigError naming them, prefixed by
  /// the source it is given.
  ConfigSchema& CrossCheck(std::function<void(const Config&, const std::string& source)> check) {
    cross_checks_.push_back(std::move(check));
    return *this;
  }

  const std::vector<ConfigKey<Config>>& keys() const { return keys_; }
  /// The key called `key`, or nullptr.
  const ConfigKey<Config>* Find(const std::string& key) const {
    for (const auto& k : keys_) {
      if (k.key == key) return &k;
    }
    return nullptr;
  }
  /// The names of all keys, in declaration order.
  std::vector<std::string> KeyNames() const {
    std::vector<std::string> names;
    for (const auto& k : keys_) names.push_back(k.key);
    return names;
  }
  /// Runs every cross-key check on `config`.
  void Validate(const Config& config, const std::string& source) const {
    for (const auto& check : cross_checks_) check(config, source);
  }
  /// (key, value) of every key of `config`, values as text that reads back to the same config.
  std::vector<std::pair<std::string, std::string>> Flatten(const Config& config) const {
    std::vector<std::pair<std::string, std::string>> values;
    for (const auto& k : keys_) values.emplace_back(k.key, k.get(config));
    return values;
  }
  /// One line per key: name, meaning, allowed values and the default taken from `defaults`.
  std::string Describe(const Config& defaults) const {
    std::string out;
    for (const auto& k : keys_) {
      out += "  " + k.key + std::string(k.key.size() < 37 ? 37 - k.key.size() : 1, ' ') + k.meaning + "; " + k.allowed +
             ", default " + k.get(defaults) + "\n";
    }
    return out;
  }

 private:
  static double ReadReal(const std::string& text, const std::string& where, const std::string& expected) {
    double value = 0.0;
    if (!ParseConfigReal(text, value)) {
      const std::string reason = ExplainNotAConfigReal(text);
      throw ConfigError(where + ": expected " + expected + ", got '" + text + "'" +
                        (reason.empty() ? "" : " (" + reason + ")"));
    }
    return value;
  }
  ConfigSchema& Add(ConfigKey<Config> key, std::string expected = "", bool takes_text = false) {
    if (!expected.empty()) key.expected = std::move(expected);
    key.takes_text = takes_text;
    keys_.push_back(std::move(key));
    return *this;
  }

  std::vector<ConfigKey<Config>> keys_;
  std::vector<std::function<void(const Config&, const std::string&)>> cross_checks_;
};

}  // namespace idlearn
