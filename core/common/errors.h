// SPDX-License-Identifier: MIT
#pragma once

#include <stdexcept>
#include <string>

namespace ecvgrasp {

// `text` with control characters written as escapes (\n, \t, \x01): user strings (keys, file
// names, values) quoted in a message never break it into several lines.
std::string OneLine(const std::string& text);

// Bad input from the caller: a file, a field or an option value. The app prints what() as one
// line and exits with code 2; what() is one line (control characters escaped, see OneLine).
// `where` names the file (or "--set", "--left", ...), `field` the JSON pointer-like path or
// option name inside it; both may be empty.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, std::string field, const std::string& what);
  const std::string& where() const { return where_; }
  const std::string& field() const { return field_; }

 private:
  std::string where_;
  std::string field_;
};

// A failure during work that is not the caller's fault (a library error, a write that failed).
// The app prints it as one line and exits with code 1.
class WorkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ecvgrasp
