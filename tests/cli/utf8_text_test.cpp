#include "diagrams/cli/utf8_text.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>

namespace idlearn {
namespace {

/// The UTF-8 encoding of `code_point` by the definition (RFC 3629, section 3): the shortest form.
std::string Encode(std::uint32_t code_point) {
  std::string bytes;
  if (code_point < 0x80) {
    bytes += static_cast<char>(code_point);
  } else if (code_point < 0x800) {
    bytes += static_cast<char>(0xC0 | (code_point >> 6));
    bytes += static_cast<char>(0x80 | (code_point & 0x3F));
  } else if (code_point < 0x10000) {
    bytes += static_cast<char>(0xE0 | (code_point >> 12));
    bytes += static_cast<char>(0x80 | ((code_point >> 6) & 0x3F));
    bytes += static_cast<char>(0x80 | (code_point & 0x3F));
  } else {
    bytes += static_cast<char>(0xF0 | (code_point >> 18));
    bytes += static_cast<char>(0x80 | ((code_point >> 12) & 0x3F));
    bytes += static_cast<char>(0x80 | ((code_point >> 6) & 0x3F));
    bytes += static_cast<char>(0x80 | (code_point & 0x3F));
  }
  return bytes;
}

/// Whether `bytes` (one sequence with a lead byte >= 0x80) is the encoding of one Unicode scalar value: its bits,
/// read without any check, give a code point whose encoding is exactly `bytes` and which is no surrogate.
bool IsEncodingOfOneScalarValue(const std::string& bytes) {
  const auto lead = static_cast<unsigned char>(bytes[0]);
  const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 0;
  if (length == 0 || length != bytes.size() || lead >= 0xF8) return false;
  std::uint32_t code_point = lead & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) {
    const auto byte = static_cast<unsigned char>(bytes[k]);
    if ((byte & 0xC0) != 0x80) return false;
    code_point = (code_point << 6) | (byte & 0x3F);
  }
  const bool surrogate = code_point >= 0xD800 && code_point <= 0xDFFF;
  return !surrogate && code_point <= 0x10FFFF && Encode(code_point) == bytes;
}

TEST(Utf8TextTest, AgreesWithTheDefinitionOnEveryTwoAndThreeByteSequenceAndTheEdgesOfFourByteOnes) {
  int valid = 0;
  for (int a = 0x80; a < 0x100; ++a) {
    for (int b = 0; b < 0x100; ++b) {
      const std::string two{static_cast<char>(a), static_cast<char>(b)};
      ASSERT_EQ(!FindUtf8Problem(two).has_value(), IsEncodingOfOneScalarValue(two)) << std::hex << a << " " << b;
      valid += IsEncodingOfOneScalarValue(two);
      if (a < 0xE0) continue;
      for (int c = 0; c < 0x100; ++c) {
        const std::string three = two + static_cast<char>(c);
        ASSERT_EQ(!FindUtf8Problem(three).has_value(), IsEncodingOfOneScalarValue(three))
            << std::hex << a << " " << b << " " << c;
        valid += IsEncodingOfOneScalarValue(three);
      }
      if (a < 0xF0) continue;
      for (const int c : {0x00, 0x7F, 0x80, 0xBF, 0xC0}) {  // the edges of the continuation bytes
        for (const int d : {0x00, 0x7F, 0x80, 0xBF, 0xC0}) {
          const std::string four = two + static_cast<char>(c) + static_cast<char>(d);
          ASSERT_EQ(!FindUtf8Problem(four).has_value(), IsEncodingOfOneScalarValue(four))
              << std::hex << a << " " << b << " " << c << " " << d;
        }
      }
    }
  }
  // U+0080..U+07FF in two bytes and U+0800..U+FFFF less the 2048 surrogates in three.
  EXPECT_EQ(valid, (0x800 - 0x80) + (0x10000 - 0x800 - 0x800));
  // Every scalar value's encoding is accepted, the first and last of each length included.
  for (const std::uint32_t c : {0x0u, 0x7Eu, 0x80u, 0x7FFu, 0x800u, 0xD7FFu, 0xE000u, 0xFFFFu, 0x10000u, 0x10FFFFu}) {
    const std::string text = c == 0 ? "\t" : Encode(c);  // U+0000 is valid UTF-8 but a control character
    EXPECT_FALSE(FindUtf8Problem(text).has_value()) << std::hex << c;
  }
}

TEST(Utf8TextTest, TheProblemNamesTheByteOffsetLineColumnAndWhy) {
  const std::optional<Utf8Problem> problem = FindUtf8Problem(
      "ab\ncd\xc3\xa9"
      "e\xff"
      "f");
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(problem->offset, 8u);
  EXPECT_EQ(problem->line, 2u);
  EXPECT_EQ(problem->column, 6u);  // counted in bytes: c, d, two bytes of e-acute, e
  EXPECT_EQ(DescribeUtf8Problem(*problem),
            "byte offset 8 (line 2, column 6): byte 0xff cannot start a UTF-8 character");
  EXPECT_NE(FindUtf8Problem("\x80")->reason.find("continuation byte"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xc1\xbf")->reason.find("overlong"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xe0\x9f\xbf")->reason.find("overlong"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xf0\x8f\xbf\xbf")->reason.find("overlong"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xed\xbf\xbf")->reason.find("surrogate"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xf4\x90\x80\x80")->reason.find("above U+10FFFF"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xe2\x82")->reason.find("cut off by the end"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\xe2\x82"
                            "a")
                ->reason.find("cut short after 2 bytes"),
            std::string::npos);
  EXPECT_NE(FindUtf8Problem(std::string(1, '\0'))->reason.find("control character 0x00"), std::string::npos);
  EXPECT_NE(FindUtf8Problem("\x7f")->reason.find("control character 0x7f"), std::string::npos);
  EXPECT_FALSE(FindUtf8Problem("tab\tnew line\ncarriage return\r\n").has_value());
  EXPECT_FALSE(FindUtf8Problem("").has_value());
}

TEST(Utf8TextTest, EscapeNonAsciiWritesEveryOtherByteInHex) {
  EXPECT_EQ(EscapeNonAscii("a b~"), "a b~");
  EXPECT_EQ(EscapeNonAscii("x\xff\n\xc3\xa9"), "x\\xff\\x0a\\xc3\\xa9");
  EXPECT_EQ(EscapeNonAscii(std::string("\0", 1)), "\\x00");
}

}  // namespace
}  // namespace idlearn
