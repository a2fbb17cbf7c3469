#pragma once
/// @file
/// Numbers as they appear in error and status messages.

#include <string>

namespace idlearn {

/// `value` as short text with six significant digits, as printf's %.6g writes it: "0.001", "1e-05", "50",
/// "nan", "-inf". For messages only; files that must read back exactly use std::to_chars.
std::string MessageNumber(double value);

}  // namespace idlearn
