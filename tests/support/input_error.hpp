#pragma once
// The one "what does this throw" helper of the tests: the one-line message of the InputError a
// call throws, or kNoError when it throws none (any other exception propagates, so it fails the
// test as itself).
#include <string>

#include "src/core/error.hpp"

namespace sot::testing {

inline constexpr const char* kNoError = "(no error)";

template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const sot::InputError& e) {
    return e.what();
  }
  return kNoError;
}

}  // namespace sot::testing
