#pragma once
/// @file
/// GoogleTest assertions on the messages of thrown errors (shared by the tests of every class that
/// promises an error naming the thing that is wrong and its allowed range).

#include <gtest/gtest.h>

#include <exception>
#include <initializer_list>
#include <string>

namespace idlearn::testing {

/// Passes if `text` contains every one of `parts`.
inline ::testing::AssertionResult ContainsAll(const std::string& text, std::initializer_list<std::string> parts) {
  for (const std::string& part : parts) {
    if (text.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "message \"" << text << "\" does not contain \"" << part << "\"";
    }
  }
  return ::testing::AssertionSuccess();
}

/// Passes if `action()` throws an `Exception` (or a subclass) whose message contains every one of `parts`.
template <class Exception, class Action>
::testing::AssertionResult ThrowsWithMessage(Action&& action, std::initializer_list<std::string> parts) {
  try {
    action();
  } catch (const Exception& e) {
    return ContainsAll(e.what(), parts);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a different exception type: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace idlearn::testing
