#include "core/text_parse.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

namespace {

void split_fields_into(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = 0;
  const auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
}

}  // namespace

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  split_fields_into(line, fields);
  return fields;
}

namespace {

// Clinger's fast path: a plain decimal "[-]digits[.digits]" with at most 15
// significant digits and at most 22 fraction digits is an integer below 2^53
// divided by an exact power of ten, so one IEEE division gives the correctly
// rounded result (the same double std::from_chars returns). Returns false when the
// text does not qualify; the caller then falls back to std::from_chars.
bool parse_plain_decimal(std::string_view field, double& value) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  std::size_t i = 0;
  const bool negative = !field.empty() && field[0] == '-';
  if (negative) ++i;
  std::uint64_t mantissa = 0;
  int digits = 0, fraction_digits = 0;
  bool seen_point = false, any_digit = false;
  for (; i < field.size(); ++i) {
    const char c = field[i];
    if (c >= '0' && c <= '9') {
      any_digit = true;
      if (mantissa == 0 && c == '0') {
        if (seen_point) ++fraction_digits;
        continue;  // leading zeros are not significant
      }
      if (++digits > 15) return false;
      mantissa = mantissa * 10 + static_cast<std::uint64_t>(c - '0');
      if (seen_point) ++fraction_digits;
    } else if (c == '.' && !seen_point) {
      seen_point = true;
    } else {
      return false;
    }
  }
  if (!any_digit || fraction_digits > 22) return false;
  value = static_cast<double>(mantissa) / kPow10[fraction_digits];
  if (negative) value = -value;
  return true;
}

}  // namespace

bool parse_double(std::string_view field, double& value) {
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
    if (!field.empty() && (field.front() == '-' || field.front() == '+')) return false;  // "+-1": one sign only
  }
  if (parse_plain_decimal(field, value)) return true;
  const char* end = field.data() + field.size();
  auto [ptr, ec] = std::from_chars(field.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

std::string read_text_file(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    throw InputError(path, std::filesystem::exists(path) ? "cannot be read" : "file not found");
  }
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path, "cannot be read");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in) throw InputError(path, "cannot be read");
  return text;
}

void write_text_file(const std::filesystem::path& path, std::string_view text) {
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a folder, cannot be written as a file");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(path, "cannot be written");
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
    split_fields_into(line, fields);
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
