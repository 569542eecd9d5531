#include "io/ply.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

void write_ply(const std::filesystem::path& path, const PointCloudData& cloud) {
  const bool has_color = !cloud.colors.empty();
  const bool has_label = !cloud.labels.empty();
  if ((has_color && cloud.colors.size() != cloud.points.size()) ||
      (has_label && cloud.labels.size() != cloud.points.size())) {
    throw Error(fmt::format("write_ply {}: attribute count differs from point count", path.string()));
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, "cannot be written");
  out << "ply\nformat binary_little_endian 1.0\ncomment written by orslam\n";
  out << "element vertex " << cloud.points.size() << "\n";
  out << "property float x\nproperty float y\nproperty float z\n";
  if (has_color) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (has_label) out << "property uchar label\n";
  out << "end_header\n";
  std::vector<char> row;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    row.clear();
    const char* xyz = reinterpret_cast<const char*>(cloud.points[i].data());
    row.insert(row.end(), xyz, xyz + 3 * sizeof(float));
    if (has_color) {
      for (int c = 0; c < 3; ++c) row.push_back(static_cast<char>(cloud.colors[i][c]));
    }
    if (has_label) row.push_back(static_cast<char>(cloud.labels[i]));
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  if (!out) throw InputError(path, "write failed");
}

PointCloudData read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "file not found");
  std::string line;
  std::getline(in, line);
  if (line != "ply") throw InputError(path, 1, "not a PLY file");
  bool binary = false;
  std::size_t count = 0;
  std::vector<std::string> properties;
  std::size_t line_number = 1;
  bool in_vertex = false;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      std::string format;
      words >> format;
      if (format == "binary_little_endian") binary = true;
      else if (format != "ascii") throw InputError(path, line_number, "unsupported PLY format " + format);
    } else if (word == "element") {
      std::string name;
      words >> name;
      in_vertex = name == "vertex";
      if (in_vertex) words >> count;
    } else if (word == "property" && in_vertex) {
      std::string type, name;
      words >> type >> name;
      const bool is_float = type == "float" || type == "float32";
      const bool is_uchar = type == "uchar" || type == "uint8";
      if (!is_float && !is_uchar) throw InputError(path, line_number, "unsupported property type " + type);
      if ((name == "x" || name == "y" || name == "z") != is_float) {
        throw InputError(path, line_number, "property " + name + " has an unexpected type");
      }
      properties.push_back(name);
    } else if (word == "end_header") {
      break;
    }
  }
  PointCloudData cloud;
  const auto has = [&](const char* name) {
    return std::find(properties.begin(), properties.end(), name) != properties.end();
  };
  const bool has_color = has("red") && has("green") && has("blue");
  const bool has_label = has("label");
  cloud.points.resize(count);
  if (has_color) cloud.colors.resize(count);
  if (has_label) cloud.labels.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    for (const std::string& name : properties) {
      const bool is_xyz = name == "x" || name == "y" || name == "z";
      float f = 0.0f;
      unsigned value = 0;
      if (binary) {
        if (is_xyz) {
          in.read(reinterpret_cast<char*>(&f), sizeof f);
        } else {
          unsigned char c = 0;
          in.read(reinterpret_cast<char*>(&c), 1);
          value = c;
        }
      } else if (is_xyz) {
        in >> f;
      } else {
        in >> value;
      }
      if (!in) throw InputError(path, fmt::format("truncated: vertex {} of {}", i, count));
      if (name == "x") cloud.points[i].x() = f;
      else if (name == "y") cloud.points[i].y() = f;
      else if (name == "z") cloud.points[i].z() = f;
      else if (name == "red" && has_color) cloud.colors[i][0] = static_cast<std::uint8_t>(value);
      else if (name == "green" && has_color) cloud.colors[i][1] = static_cast<std::uint8_t>(value);
      else if (name == "blue" && has_color) cloud.colors[i][2] = static_cast<std::uint8_t>(value);
      else if (name == "label") cloud.labels[i] = static_cast<std::uint8_t>(value);
    }
  }
  return cloud;
}

}  // namespace orslam
