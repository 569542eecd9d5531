#include "core/error.h"

#include <fmt/format.h>

namespace orslam {

InputError::InputError(const std::filesystem::path& file, std::size_t line, const std::string& problem)
    : Error(line > 0 ? fmt::format("{}:{}: {}", file.string(), line, problem)
                     : fmt::format("{}: {}", file.string(), problem)),
      file_(file),
      line_(line),
      problem_(problem) {}

InputError::InputError(const std::filesystem::path& file, const std::string& problem)
    : InputError(file, 0, problem) {}

}  // namespace orslam
