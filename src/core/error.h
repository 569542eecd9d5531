#pragma once
// Typed exceptions with context. The library throws, never exits; the CLI
// catches orslam::Error, prints what() on one line and exits 2.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace orslam {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Malformed or missing input. what() reads "FILE:LINE: problem" (line omitted when 0).
class InputError : public Error {
 public:
  InputError(const std::filesystem::path& file, std::size_t line, const std::string& problem);
  InputError(const std::filesystem::path& file, const std::string& problem);

  const std::filesystem::path& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& problem() const { return problem_; }  // what() without the file and line

 private:
  std::filesystem::path file_;
  std::size_t line_ = 0;
  std::string problem_;
};

// Invalid option or configuration value (Options::validate()).
class ConfigError : public Error {
 public:
  using Error::Error;
};

// Input that is well formed but cannot be processed (e.g. degenerate geometry).
class DegenerateInputError : public Error {
 public:
  using Error::Error;
};

}  // namespace orslam
