#pragma once
// InputError: the one exception every loader throws for bad input. Its message has the form
// "file:line: what was expected" (line 0 when the problem is the file as a whole); apps catch it,
// print it and exit with status 2 before any output is written.

#include <stdexcept>
#include <string>

namespace ocslam::core {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(format(file, line, what)), file_(file), line_(line) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& what) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + what : file + ": " + what;
  }
  std::string file_;
  int line_;
};

/// Exit status for bad input (apps).
constexpr int kExitBadInput = 2;

}  // namespace ocslam::core
