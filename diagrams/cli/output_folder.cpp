#include "diagrams/cli/output_folder.h"

namespace idlearn {

std::string SafeFolderName(const std::string& name) {
  std::string folder;
  folder.reserve(name.size());
  bool after_other = false;  // a character other than '.' kept before: a dot here is not a leading one
  for (const char c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (plain) {
      folder += c;
      after_other = true;
    } else {
      folder += (c == '.' && after_other) ? '.' : '_';
    }
  }
  return folder.empty() ? "_" : folder;
}

std::string DefaultOutputFolder(const std::string& name) { return "out/" + SafeFolderName(name); }

}  // namespace idlearn
