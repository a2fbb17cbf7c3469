#pragma once
/// @file
/// The "billion laughs" YAML text the scenario loader must refuse without expanding it.

#include <string>

namespace idlearn::testing {

/// `preamble`, then `levels` levels: level 0 holds ten strings, each further level ten aliases of the level
/// below, as a map (`maps`, keys a..j) or as a list; the last level would expand to 10^levels strings.
inline std::string NestedAliases(int levels, bool maps, const std::string& preamble = "") {
  auto level = [maps](int index, const std::string& item) {
    const std::string name = "l" + std::to_string(index);
    std::string text = name + ": &" + name + (maps ? " {" : " [");
    for (char key = 'a'; key < 'a' + 10; ++key) {
      text += (key == 'a' ? "" : ", ") + (maps ? std::string(1, key) + ": " : std::string()) + item;
    }
    return text + (maps ? "}\n" : "]\n");
  };
  std::string yaml = preamble + level(0, "lol");
  for (int i = 1; i < levels; ++i) yaml += level(i, "*l" + std::to_string(i - 1));
  return yaml;
}

}  // namespace idlearn::testing
