#pragma once
/// @file
/// The default output folder of a scenario, derived from its name so that it never leaves out/.

#include <string>

namespace idlearn {

/// `name` made safe as one folder name: every character other than ASCII letters, digits, '_', '-' and '.'
/// becomes '_', and so do leading dots (no "..", no hidden folder); an empty name becomes "_".
std::string SafeFolderName(const std::string& name);

/// out/<SafeFolderName(name)>.
std::string DefaultOutputFolder(const std::string& name);

}  // namespace idlearn
