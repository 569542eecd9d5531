#include "io/frame_list.h"

#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text_parse.h"

namespace orslam {

std::vector<StampedFile> read_frame_list(const std::filesystem::path& list_path) {
  std::vector<StampedFile> files;
  const auto folder = list_path.parent_path();
  for_each_data_line(list_path, [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (fields.size() != 2) {
      throw InputError(list_path, line, fmt::format("expected 2 columns (timestamp path), found {}", fields.size()));
    }
    const double t = field_as_double(list_path, line, fields, 0);
    if (!files.empty() && t <= files.back().timestamp) {
      throw InputError(list_path, line,
                       fmt::format("timestamp {} does not increase (previous {})", fields[0], files.back().timestamp));
    }
    files.push_back({t, folder / std::filesystem::path(std::string(fields[1]))});
  });
  return files;
}

void write_frame_list(const std::filesystem::path& list_path, const std::vector<StampedFile>& files,
                      const std::string& header_comment) {
  if (list_path.has_parent_path()) std::filesystem::create_directories(list_path.parent_path());
  std::ofstream out(list_path);
  if (!out) throw InputError(list_path, "cannot be written");
  out << "# " << header_comment << "\n# timestamp filename\n";
  const auto folder = list_path.parent_path();
  for (const StampedFile& f : files) {
    const auto relative = f.path.is_absolute() || !folder.empty() ? f.path.lexically_relative(folder) : f.path;
    out << fmt::format("{:.6f} {}\n", f.timestamp, relative.empty() ? f.path.generic_string() : relative.generic_string());
  }
}

std::vector<double> timestamps_of(const std::vector<StampedFile>& files) {
  std::vector<double> t;
  t.reserve(files.size());
  for (const auto& f : files) t.push_back(f.timestamp);
  return t;
}

std::string timestamp_file_name(double timestamp, const std::string& extension) {
  return fmt::format("{:.6f}{}", timestamp, extension);
}

}  // namespace orslam
