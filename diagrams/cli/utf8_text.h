#pragma once
/// @file
/// Checking that configuration text is UTF-8 that YAML can hold, and quoting arbitrary bytes in messages.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace idlearn {

/// Where and why a text is not valid UTF-8 text.
struct Utf8Problem {
  std::size_t offset = 0;  ///< byte offset of the first bad byte, counted from 0
  std::size_t line = 1;    ///< line of that byte, counted from 1
  std::size_t column = 1;  ///< byte column of that byte within its line, counted from 1
  std::string reason;      ///< e.g. "byte 0xff cannot start a UTF-8 character"
};

/// The first problem of `text`, or nothing if it is well-formed UTF-8 (RFC 3629: no overlong encodings, no
/// UTF-16 surrogates, nothing above U+10FFFF, no truncated sequence) without control characters other
/// than tab, line feed and carriage return (which YAML does not allow in a document).
std::optional<Utf8Problem> FindUtf8Problem(std::string_view text);

/// "byte offset 17 (line 2, column 7): byte 0xff cannot start a UTF-8 character".
std::string DescribeUtf8Problem(const Utf8Problem& problem);

/// `text` with every byte outside printable ASCII written as \xNN, so a message is readable whatever it quotes.
std::string EscapeNonAscii(std::string_view text);

}  // namespace idlearn
