// Errors that cross the library boundary. The CLI maps them to exit codes:
// InputError → 2 (bad file, bad scenario, bad usage), everything else → 1.
#pragma once
#include <stdexcept>
#include <string>

namespace ff {

/// Bad input: the message names the file (and line/field) and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure while running (a plugin misbehaved, a tool failed, the disk is full).
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ff
