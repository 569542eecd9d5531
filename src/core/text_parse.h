#pragma once
// Fast, strict parsing of whitespace/comma separated numeric text files
// (TUM trajectories, frame lists, kinematics). Every problem is reported as an
// InputError naming the file and the line.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace orslam {

// Splits a line on spaces, tabs and commas; empty fields are dropped.
std::vector<std::string_view> split_fields(std::string_view line);

// Parses a full field as a double (no trailing characters); returns false on failure.
bool parse_double(std::string_view field, double& value);

// Reads a whole file into memory; throws InputError when it cannot be opened.
std::string read_text_file(const std::filesystem::path& path);

// Writes text to a file (replacing it); throws InputError when it cannot be written.
void write_text_file(const std::filesystem::path& path, std::string_view text);

// Calls visit(line_number, fields) for every line that is neither blank nor a
// '#' comment. The fields view into a buffer valid only during the call.
void for_each_data_line(const std::filesystem::path& path,
                        const std::function<void(std::size_t, const std::vector<std::string_view>&)>& visit);

// Parses fields[i] as a double or throws InputError(path, line, "bad number ...").
double field_as_double(const std::filesystem::path& path, std::size_t line,
                       const std::vector<std::string_view>& fields, std::size_t i);

}  // namespace orslam
