#pragma once
/// @file
/// GoogleTest assertions on the messages of thrown errors (shared by the tests of every class that
/// promises an error naming the thing that is wrong and its allowed range).

#include <gtest/gtest.h>

#include <cstdlib>
#include <exception>
#include <initializer_list>
#include <memory>
#include <string>
#include <typeinfo>
#include <utility>
#if __has_include(<cxxabi.h>)
#include <cxxabi.h>
#endif

namespace idlearn::testing {

namespace detail {

/// Name of the dynamic type of `e`, demangled where the C++ ABI allows it.
inline std::string TypeNameOf(const std::exception& e) {
  const char* name = typeid(e).name();
#if __has_include(<cxxabi.h>)
  int status = 0;
  const std::unique_ptr<char, void (*)(void*)> demangled(abi::__cxa_demangle(name, nullptr, nullptr, &status),
                                                         std::free);
  if (status == 0 && demangled != nullptr) return demangled.get();
#endif
  return name;
}

}  // namespace detail

/// A text a message must contain (from a string) or, made by Lacks(), must not contain.
struct MessagePart {
  MessagePart(const char* part) : text(part) {}             // NOLINT(google-explicit-constructor): reads as a string
  MessagePart(std::string part) : text(std::move(part)) {}  // NOLINT(google-explicit-constructor)
  std::string text;
  bool absent = false;
};
/// A part the message must NOT contain, e.g. Lacks("source") for an error that must not name a bystander.
inline MessagePart Lacks(std::string text) {
  MessagePart part(std::move(text));
  part.absent = true;
  return part;
}
/// `" \"part\""` or `" not \"part\""`, for failure messages.
inline std::string Describe(const MessagePart& part) { return (part.absent ? " not \"" : " \"") + part.text + "\""; }

/// Passes if `text` contains every one of `parts` (and none of those made by Lacks()).
inline ::testing::AssertionResult ContainsAll(const std::string& text, std::initializer_list<MessagePart> parts) {
  for (const MessagePart& part : parts) {
    const bool found = text.find(part.text) != std::string::npos;
    if (found == part.absent) {
      return ::testing::AssertionFailure()
             << "message \"" << text << "\" " << (part.absent ? "contains" : "does not contain") << " \"" << part.text
             << "\"";
    }
  }
  return ::testing::AssertionSuccess();
}

/// Passes if `action()` throws an `Exception` (or a subclass) whose message contains every one of `parts`.
template <class Exception, class Action>
::testing::AssertionResult ThrowsWithMessage(Action&& action, std::initializer_list<MessagePart> parts) {
  try {
    action();
  } catch (const Exception& e) {
    return ContainsAll(e.what(), parts);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a different exception type (" << detail::TypeNameOf(e)
                                         << "): " << e.what();
  } catch (...) {
    return ::testing::AssertionFailure() << "threw something not derived from std::exception";
  }
  return ::testing::AssertionFailure() << "did not throw";
}

namespace detail {

/// ThrowsWithMessage, with a failure message that also names the statement, the expected type and the parts.
template <class Exception, class Action>
::testing::AssertionResult ThrowsWithMessageDescribed(const char* statement, const char* exception_type,
                                                      Action&& action, std::initializer_list<MessagePart> parts) {
  const ::testing::AssertionResult result = ThrowsWithMessage<Exception>(std::forward<Action>(action), parts);
  if (result) return result;
  ::testing::AssertionResult failure = ::testing::AssertionFailure();
  failure << "Expected: " << statement << " throws " << exception_type << " with a message containing";
  for (const MessagePart& part : parts) failure << Describe(part);
  return failure << "\n  Actual: " << result.message();
}

}  // namespace detail
}  // namespace idlearn::testing

/// EXPECT_THROWS_MESSAGE(statement, ExceptionType, part...) passes iff `statement` throws an ExceptionType
/// (or a subclass) whose what() contains every one of the parts (one or more strings, and Lacks("x") for a
/// text it must not contain); otherwise it reports,
/// at the caller's line, that the statement did not throw, threw another type (with its message) or threw a
/// message lacking a part (with the full message). ASSERT_THROWS_MESSAGE also returns from the current
/// function. Both accept `<< extra context`, like EXPECT_THROW. The statement may be a declaration, e.g.
///   EXPECT_THROWS_MESSAGE(Block block(params), std::invalid_argument, "window_size", ">= 2");
/// As with any macro, a comma in the statement outside parentheses must be parenthesised.
#define EXPECT_THROWS_MESSAGE(statement, exception_type, ...) \
  IDLEARN_TEST_THROWS_MESSAGE_(GTEST_NONFATAL_FAILURE_, statement, exception_type, __VA_ARGS__)
#define ASSERT_THROWS_MESSAGE(statement, exception_type, ...) \
  IDLEARN_TEST_THROWS_MESSAGE_(GTEST_FATAL_FAILURE_, statement, exception_type, __VA_ARGS__)

// Expanded like GoogleTest's own assertions: switch (0) keeps a caller's `if (c) EXPECT_...; else ...` unambiguous,
// and GTEST_(NON)FATAL_FAILURE_ reports at the expansion's line, with any streamed context on a line of its own.
#define IDLEARN_TEST_THROWS_MESSAGE_(fail, statement, exception_type, ...)          \
  switch (0)                                                                        \
  case 0:                                                                           \
  default:                                                                          \
    if (const ::testing::AssertionResult idlearn_throws_message_result =            \
            ::idlearn::testing::detail::ThrowsWithMessageDescribed<exception_type>( \
                #statement, #exception_type, [&]() { statement; }, {__VA_ARGS__}))  \
      ;                                                                             \
    else                                                                            \
      fail(idlearn_throws_message_result.message())
