#pragma once
// Errors of rcnav: exceptions that carry their context (which field, which value).
#include <stdexcept>
#include <string>

namespace rcnav {

// Bad input from a user: a malformed config, a wrong shape, NaN in data, a value out of
// range, a missing file. The message is one line naming the field and the value.
// Command-line front ends map it to exit code 2.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A numerical failure the caller may want to handle (e.g. a singular Gram matrix).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Failure of the file system (cannot read or write a file).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rcnav
