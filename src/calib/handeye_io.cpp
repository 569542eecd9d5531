#include "calib/handeye_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <regex>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text_parse.h"
#include "io/intrinsics.h"
#include "io/yaml_util.h"

namespace orslam::calib {
namespace {

Pose pose_at(const std::filesystem::path& path, std::size_t line, const std::vector<std::string_view>& fields,
             std::size_t first) {
  double v[7];
  for (std::size_t i = 0; i < 7; ++i) v[i] = field_as_double(path, line, fields, first + i);
  if (std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]) < 1e-9) {
    throw InputError(path, line, "quaternion has zero norm");
  }
  return pose_from_tq(v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
}

// The value of <tag>...</tag> as a number.
double xml_number(const std::string& text, const std::string& tag, const std::filesystem::path& path) {
  const std::regex re("<" + tag + R"(>\s*([-+0-9.eE]+)\s*</)" + tag + ">");
  std::smatch m;
  if (!std::regex_search(text, m, re)) throw InputError(path, fmt::format("missing <{}> in the ViSP camera file", tag));
  double v = 0.0;
  if (!parse_double(m[1].str(), v)) throw InputError(path, fmt::format("bad number in <{}>", tag));
  return v;
}

}  // namespace

std::vector<RobotCapture> read_capture_list(const std::filesystem::path& list) {
  std::vector<RobotCapture> out;
  const std::filesystem::path base = list.parent_path();
  for_each_data_line(list, [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (fields.size() != 8) {
      throw InputError(list, line, fmt::format("expected 8 columns (image_path tx ty tz qx qy qz qw), found {}", fields.size()));
    }
    RobotCapture c;
    const std::filesystem::path image{std::string(fields[0])};
    c.id = image.stem().string();
    c.image = image.is_absolute() ? image : base / image;
    c.base_from_flange = pose_at(list, line, fields, 1);
    out.push_back(std::move(c));
  });
  if (out.empty()) throw InputError(list, "no captures listed");
  return out;
}

bool is_visp_capture_folder(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) return false;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename().string().find("_pose_rPe_") != std::string::npos) return true;
  }
  return false;
}

std::vector<RobotCapture> read_visp_captures(const std::filesystem::path& dir) {
  const std::regex name(R"((.*)_pose_rPe_(\d+)\.yaml)");
  std::vector<std::pair<long long, RobotCapture>> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(file, m, name)) continue;
    const YAML::Node root = load_yaml_file(entry.path());
    std::vector<double> v;
    try {
      for (const auto& row : root["data"]) v.push_back(row.IsSequence() ? row[0].as<double>() : row.as<double>());
    } catch (const YAML::Exception&) {
      throw InputError(entry.path(), "'data' must be a 6x1 matrix [tx ty tz tux tuy tuz]");
    }
    if (v.size() != 6) throw InputError(entry.path(), fmt::format("'data' must hold 6 numbers, found {}", v.size()));
    RobotCapture c;
    c.id = m[2].str();
    c.image = dir / fmt::format("{}_image-{}.png", m[1].str(), m[2].str());
    // ViSP's pose vector: translation, then theta-u (the rotation vector).
    c.base_from_flange = make_pose(so3_exp(Eigen::Vector3d(v[3], v[4], v[5])), Eigen::Vector3d(v[0], v[1], v[2]));
    long long number = 0;
    const std::string digits = m[2].str();
    if (std::from_chars(digits.data(), digits.data() + digits.size(), number).ec != std::errc()) {
      throw InputError(entry.path(), fmt::format("capture number {} is out of range", digits));
    }
    found.emplace_back(number, std::move(c));
  }
  if (found.empty()) throw InputError(dir, "no ViSP *_pose_rPe_<N>.yaml files");
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<RobotCapture> out;
  for (auto& [n, c] : found) out.push_back(std::move(c));
  return out;
}

PinholeCamera read_visp_camera_xml(const std::filesystem::path& xml) {
  const std::string text = read_text_file(xml);
  PinholeCamera c;
  c.width = static_cast<int>(xml_number(text, "image_width", xml));
  c.height = static_cast<int>(xml_number(text, "image_height", xml));
  c.fx = xml_number(text, "px", xml);
  c.fy = xml_number(text, "py", xml);
  c.cx = xml_number(text, "u0", xml);
  c.cy = xml_number(text, "v0", xml);
  // ViSP's single radial coefficient kud is not OpenCV's model; only kud = 0 maps exactly.
  if (text.find("<kud>") != std::string::npos && std::abs(xml_number(text, "kud", xml)) > 0.0) {
    throw InputError(xml, "ViSP radial distortion (kud != 0) is not supported; undistort the images first");
  }
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw InputError(xml, e.what());
  }
  return c;
}

PinholeCamera read_camera_file(const std::filesystem::path& file) {
  if (file.extension() == ".xml") return read_visp_camera_xml(file);
  return intrinsics_from_argument(file.string()).camera;
}

std::vector<PosePair> read_pose_pairs(const std::filesystem::path& file) {
  std::vector<PosePair> out;
  for_each_data_line(file, [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (fields.size() != 14) {
      throw InputError(file, line,
                       fmt::format("expected 14 numbers (base_from_flange tx ty tz qx qy qz qw, then cam_from_board "
                                   "tx ty tz qx qy qz qw), found {}",
                                   fields.size()));
    }
    out.push_back({pose_at(file, line, fields, 0), pose_at(file, line, fields, 7)});
  });
  if (out.empty()) throw InputError(file, "no pose pairs");
  return out;
}

std::vector<RigCapture> read_rig_captures(const std::filesystem::path& captures_txt) {
  std::vector<RigCapture> out;
  for_each_data_line(captures_txt, [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (fields.size() != 8) {
      throw InputError(captures_txt, line,
                       fmt::format("expected 8 columns (capture_id tx ty tz qx qy qz qw), found {}", fields.size()));
    }
    for (const RigCapture& c : out) {
      if (c.id == fields[0]) throw InputError(captures_txt, line, fmt::format("capture id '{}' appears twice", fields[0]));
    }
    out.push_back({std::string(fields[0]), pose_at(captures_txt, line, fields, 1)});
  });
  if (out.empty()) throw InputError(captures_txt, "no captures listed");
  return out;
}

}  // namespace orslam::calib
