#include "diagrams/cli/utf8_text.h"

#include <cstdio>

namespace idlearn {
namespace {

std::string Hex(unsigned char byte) {
  char buffer[8];
  std::snprintf(buffer, sizeof(buffer), "0x%02x", byte);
  return buffer;
}

bool IsContinuation(unsigned char byte) { return (byte & 0xC0) == 0x80; }

/// The problem of the sequence at `text[i]`, or an empty reason if it is a valid character of `length` bytes.
std::string CheckCharacterAt(std::string_view text, std::size_t i, std::size_t& length) {
  const auto lead = static_cast<unsigned char>(text[i]);
  length = 1;
  if (lead < 0x80) {
    if ((lead < 0x20 && lead != '\t' && lead != '\n' && lead != '\r') || lead == 0x7F) {
      return "control character " + Hex(lead) + " (YAML text allows only tab, line feed and carriage return)";
    }
    return "";
  }
  if (IsContinuation(lead)) return "byte " + Hex(lead) + " is a continuation byte without a lead byte";
  if (lead == 0xC0 || lead == 0xC1) return "byte " + Hex(lead) + " starts an overlong encoding";
  if (lead >= 0xF5) return "byte " + Hex(lead) + " cannot start a UTF-8 character";
  length = lead < 0xE0 ? 2 : lead < 0xF0 ? 3 : 4;
  for (std::size_t k = 1; k < length; ++k) {
    if (i + k >= text.size() || !IsContinuation(static_cast<unsigned char>(text[i + k]))) {
      const std::string sequence = "the " + std::to_string(length) + "-byte sequence starting with " + Hex(lead);
      return sequence + (i + k >= text.size()
                             ? " is cut off by the end of the text"
                             : " is cut short after " + std::to_string(k) + (k == 1 ? " byte" : " bytes"));
    }
  }
  const auto second = static_cast<unsigned char>(text[i + 1]);
  if ((lead == 0xE0 && second < 0xA0) || (lead == 0xF0 && second < 0x90)) {
    return "the sequence starting with " + Hex(lead) + " " + Hex(second) + " is an overlong encoding";
  }
  if (lead == 0xED && second >= 0xA0)
    return "the sequence starting with 0xed " + Hex(second) + " encodes a UTF-16 surrogate";
  if (lead == 0xF4 && second >= 0x90) {
    return "the sequence starting with 0xf4 " + Hex(second) + " encodes a code point above U+10FFFF";
  }
  return "";
}

}  // namespace

std::optional<Utf8Problem> FindUtf8Problem(std::string_view text) {
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t length = 1;
    std::string reason = CheckCharacterAt(text, i, length);
    if (!reason.empty()) return Utf8Problem{i, line, i - line_start + 1, std::move(reason)};
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
    i += length;
  }
  return std::nullopt;
}

std::string DescribeUtf8Problem(const Utf8Problem& problem) {
  return "byte offset " + std::to_string(problem.offset) + " (line " + std::to_string(problem.line) + ", column " +
         std::to_string(problem.column) + "): " + problem.reason;
}

std::string EscapeNonAscii(std::string_view text) {
  std::string escaped;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7F) {
      escaped += c;
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\x%02x", byte);
      escaped += buffer;
    }
  }
  return escaped;
}

}  // namespace idlearn
