#pragma once
// Frame lists of TUM sequences ("timestamp path" per line: rgb.txt, depth.txt,
// and orslam's ir.txt / labels.txt). Paths are resolved relative to the list's folder.
#include <filesystem>
#include <vector>

namespace orslam {

struct StampedFile {
  double timestamp = 0.0;
  std::filesystem::path path;  // absolute or relative to the current directory
};

// Throws InputError on a wrong column count, a bad timestamp, or timestamps that
// do not increase strictly.
std::vector<StampedFile> read_frame_list(const std::filesystem::path& list_path);

// Writes "timestamp relative_path" lines (paths relative to the list's folder).
void write_frame_list(const std::filesystem::path& list_path, const std::vector<StampedFile>& files,
                      const std::string& header_comment);

std::vector<double> timestamps_of(const std::vector<StampedFile>& files);

// File name of a frame stored by timestamp, e.g. 1305031102.175304 -> "1305031102.175304.png".
std::string timestamp_file_name(double timestamp, const std::string& extension = ".png");

}  // namespace orslam
