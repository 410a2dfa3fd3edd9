// The contract every fuzz target checks: reading untrusted text either
// succeeds or throws InputError (a located, one-line message for the user).
// Any other exception, a signal, a sanitizer report, a leak or a hang is a
// finding; libFuzzer stops on it and keeps the input as a crash file.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "microcomp/core/errors.hpp"

namespace microcomp::fuzz {

inline void expect_one_line(const InputError& e) {
  if (std::string_view(e.what()).find('\n') != std::string_view::npos) {
    std::fprintf(stderr, "fuzz: an InputError message is not one line: %s\n", e.what());
    std::abort();
  }
}

/// Runs read(text); returns normally for success or InputError, aborts on
/// anything else with the exception's message on stderr.
template <class Read>
void expect_input_error_or_success(std::string_view text, Read&& read) {
  try {
    read(text);
  } catch (const InputErrors& many) {
    for (const InputError& e : many.problems()) expect_one_line(e);
  } catch (const InputError& e) {
    expect_one_line(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: reading bad input threw something other than InputError: %s\n",
                 e.what());
    std::abort();
  }
}

}  // namespace microcomp::fuzz
