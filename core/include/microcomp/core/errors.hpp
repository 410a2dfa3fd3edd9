// The failures a user can see (docs/architecture.md, "Errors").
//
//  - InputError: the input is wrong. It names the field (dotted path, e.g.
//    "diaphragm.layers[1].thickness") and where the value came from
//    ("device.yaml:12:16", "curve.csv:row 7", or "argument"). The program maps
//    it to exit code 2.
//  - SolverError: the input was accepted but a solve failed. It says what was
//    being done and how far it got. Exit code 3.
//  - WriteError: a result file could not be written (disk full, I/O error).
//    It names the file and the system's reason. Exit code 3.
//
// Library modules take plain structs, so they usually know only the field
// name; the pipeline, which knows the file, rethrows with the location added.
#pragma once

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "microcomp/core/format.hpp"

namespace microcomp {

class InputError : public std::runtime_error {
 public:
  /// @param field    dotted name of the offending input field
  /// @param message  what is wrong with it, with the offending value
  /// @param location where it came from ("file:line:col"); empty if unknown
  InputError(std::string field, std::string message, std::string location = {})
      : std::runtime_error(compose(field, message, location)),
        field_(std::move(field)),
        message_(std::move(message)),
        location_(std::move(location)) {}

  const std::string& field() const noexcept { return field_; }
  const std::string& message() const noexcept { return message_; }
  const std::string& location() const noexcept { return location_; }

  /// The same error with a location (and a field prefix) attached.
  InputError located(const std::string& location, const std::string& field_prefix = {}) const {
    const std::string f = field_prefix.empty() ? field_
                          : field_.empty()     ? field_prefix
                                               : field_prefix + "." + field_;
    return InputError(f, message_, location);
  }

 private:
  static std::string compose(const std::string& field, const std::string& message,
                             const std::string& location) {
    std::string s;
    if (!location.empty()) s += location + ": ";
    if (!field.empty()) s += field + ": ";
    // Messages quote what the user typed, which may hold newlines or bytes
    // that are not text: the line printed is escaped, the parts are kept as given.
    return printable_line(s + message);
  }
  std::string field_, message_, location_;
};

/// Several independent problems of one input file, found in one reading so the
/// user fixes them in one go. Each problem is a located InputError of one line;
/// what() holds them one per line, and field(), message() and location() are
/// those of the first.
class InputErrors : public InputError {
 public:
  explicit InputErrors(std::vector<InputError> problems)
      : InputError(problems.at(0)), problems_(std::move(problems)) {
    for (const InputError& p : problems_)
      text_ += (text_.empty() ? "" : "\n") + std::string(p.what());
  }

  const std::vector<InputError>& problems() const noexcept { return problems_; }
  const char* what() const noexcept override { return text_.c_str(); }

 private:
  std::vector<InputError> problems_;
  std::string text_;
};

class SolverError : public std::runtime_error {
 public:
  /// @param what_failed  e.g. "CVODE step in lumped cycle integration"
  /// @param progress     how far it got, with the state, e.g. "t = 1.2e-3 s, cycle 4"
  SolverError(std::string what_failed, std::string progress)
      : std::runtime_error(what_failed + " (" + progress + ")"),
        what_failed_(std::move(what_failed)),
        progress_(std::move(progress)) {}

  const std::string& what_failed() const noexcept { return what_failed_; }
  const std::string& progress() const noexcept { return progress_; }

 private:
  std::string what_failed_, progress_;
};

class WriteError : public std::runtime_error {
 public:
  /// @param file    the file that could not be written
  /// @param reason  the system's reason, e.g. "No space left on device"
  WriteError(std::string file, std::string reason)
      : std::runtime_error("cannot write " + file + ": " + reason),
        file_(std::move(file)),
        reason_(std::move(reason)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_, reason_;
};

}  // namespace microcomp

/// Throws InputError(field, message) unless condition holds. Always on; the
/// field and message expressions are evaluated only when it fails, so a check
/// on a hot path costs one comparison.
#define MICROCOMP_REQUIRE(condition, field, message)                     \
  do {                                                                   \
    if (!(condition)) throw ::microcomp::InputError((field), (message)); \
  } while (false)

/// The range checks of an input value: finite and > 0 (>= 0), else InputError
/// "must be > 0 <unit or name>, got <value>". Lazy as MICROCOMP_REQUIRE.
#define MICROCOMP_REQUIRE_POSITIVE(value, field, unit) \
  MICROCOMP_REQUIRE(                                   \
      std::isfinite(value) && (value) > 0.0, (field),  \
      std::string("must be > 0 ") + (unit) + ", got " + ::microcomp::format_number(value))
#define MICROCOMP_REQUIRE_NON_NEGATIVE(value, field, unit) \
  MICROCOMP_REQUIRE(                                       \
      std::isfinite(value) && (value) >= 0.0, (field),     \
      std::string("must be >= 0 ") + (unit) + ", got " + ::microcomp::format_number(value))

/// An internal invariant (a bug if it fails, never the user's input): checked
/// in debug builds, compiled out with NDEBUG.
#define MICROCOMP_ASSERT(condition) assert(condition)

namespace microcomp {}  // namespace microcomp
