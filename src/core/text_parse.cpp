#include "core/text_parse.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  const auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

bool parse_double(std::string_view field, double& value) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  const char* end = field.data() + field.size();
  auto [ptr, ec] = std::from_chars(field.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path, std::filesystem::exists(path) ? "cannot be read" : "file not found");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void for_each_data_line(const std::filesystem::path& path,
                        const std::function<void(std::size_t, const std::vector<std::string_view>&)>& visit) {
  const std::string text = read_text_file(path);
  std::string_view rest(text);
  std::size_t line_number = 0;
  std::vector<std::string_view> fields;
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    std::string_view line = rest.substr(0, eol);
    rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    fields = split_fields(line);
    visit(line_number, fields);
  }
}

double field_as_double(const std::filesystem::path& path, std::size_t line,
                       const std::vector<std::string_view>& fields, std::size_t i) {
  double value = 0.0;
  if (i >= fields.size() || !parse_double(fields[i], value)) {
    throw InputError(path, line,
                     fmt::format("bad number '{}' in column {}", i < fields.size() ? fields[i] : "", i + 1));
  }
  return value;
}

}  // namespace orslam
