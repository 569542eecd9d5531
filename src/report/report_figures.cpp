#include "report/report_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "eval/ate_plot.h"
#include "eval/dice_overlay.h"
#include "eval/gnuplot.h"

namespace orslam::report {
namespace {

constexpr int kPanelWidth = 600, kPanelHeight = 440, kMargin = 40;

// One panel: the points' coordinates `a` (right) and `b` (up), seen along -toward (the
// point with the largest coordinate `depth` times toward drawn last, over the ones it
// hides), each coloured by its height.
cv::Mat draw_view(const std::vector<Eigen::Vector3f>& points, int a, int b, int depth, float toward,
                  const std::vector<Eigen::Vector3d>& box, bool mark_origin, const std::string& title) {
  // Fit the cloud, the box and (from above) the base's origin into the panel, one scale for both axes.
  Eigen::Vector2d low(1e9, 1e9), high(-1e9, -1e9);
  const auto extend = [&](double u, double v) { low = low.cwiseMin(Eigen::Vector2d(u, v)), high = high.cwiseMax(Eigen::Vector2d(u, v)); };
  for (const Eigen::Vector3f& p : points) extend(p[a], p[b]);
  for (const Eigen::Vector3d& c : box) extend(c[a], c[b]);
  if (mark_origin) extend(0.0, 0.0);
  const double scale = std::min((kPanelWidth - 2 * kMargin) / std::max(high.x() - low.x(), 1e-3),
                                (kPanelHeight - 2 * kMargin) / std::max(high.y() - low.y(), 1e-3));
  const auto pixel = [&](double u, double v) {
    return cv::Point(static_cast<int>(kMargin + (u - low.x()) * scale), static_cast<int>(kPanelHeight - kMargin - (v - low.y()) * scale));
  };
  cv::Mat panel(kPanelHeight, kPanelWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return toward * points[i][depth] < toward * points[j][depth]; });
  float z_low = 1e9f, z_high = -1e9f;
  for (const Eigen::Vector3f& p : points) z_low = std::min(z_low, p.z()), z_high = std::max(z_high, p.z());
  cv::Mat level(1, 256, CV_8UC1), colours;
  for (int i = 0; i < 256; ++i) level.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::applyColorMap(level, colours, cv::COLORMAP_VIRIDIS);
  for (std::size_t i : order) {
    const float t = z_high > z_low ? (points[i].z() - z_low) / (z_high - z_low) : 0.5f;
    const cv::Vec3b c = colours.at<cv::Vec3b>(0, static_cast<int>(t * 255.0f));
    const cv::Point p = pixel(points[i][a], points[i][b]);
    cv::rectangle(panel, p, p + cv::Point(1, 1), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
  }
  // The box's 12 edges: corners differing in one coordinate sign.
  for (std::size_t i = 0; i < box.size(); ++i) {
    for (std::size_t j = i + 1; j < box.size(); ++j) {
      const std::size_t differ = i ^ j;
      if (differ == 1 || differ == 2 || differ == 4) {
        cv::line(panel, pixel(box[i][a], box[i][b]), pixel(box[j][a], box[j][b]), cv::Scalar(40, 40, 220), 1, cv::LINE_AA);
      }
    }
  }
  if (mark_origin) {
    const cv::Point o = pixel(0.0, 0.0);
    cv::drawMarker(panel, o, cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 14, 2);
    cv::putText(panel, "robot base", o + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  const char* axes = "xyz";
  cv::putText(panel, fmt::format("{} ({} right, {} up, 0.5 m bar)", title, axes[a], axes[b]), cv::Point(10, 20),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const cv::Point bar(kMargin, kPanelHeight - 12);
  cv::line(panel, bar, bar + cv::Point(static_cast<int>(0.5 * scale), 0), cv::Scalar(0, 0, 0), 2);
  return panel;
}

}  // namespace

std::string completeness_figure(const CompletenessCurve& curve, const std::filesystem::path& dir) {
  const std::string name = "completeness.svg";
  write_completeness_plot(dir / name, curve, "reconstruction completeness");
  return name;
}

std::string ate_figure(const std::string& camera, const AteResult& ate, const std::filesystem::path& dir) {
  const std::string name = camera + "_ate.svg";
  write_ate_plot(dir / name, ate, camera);
  return name;
}

std::string dice_figure(const std::string& camera, const std::vector<MaskDice>& masks, const std::filesystem::path& dir) {
  const std::string name = camera + "_dice.svg";
  // One datablock per mask kind: time (the frame's timestamp, from its file name) and DICE.
  std::string data, plot = "plot ";
  double t0 = 0.0;
  bool first = true;
  for (std::size_t k = 0; k < masks.size(); ++k) {
    data += fmt::format("$dice{} << EOD\n", k);
    std::vector<std::pair<double, double>> points;  // in time order, whatever order the frames came in
    for (const FrameDice& f : masks[k].dice.per_frame) {
      if (f.dice) points.emplace_back(std::strtod(f.frame.c_str(), nullptr), *f.dice);
    }
    std::sort(points.begin(), points.end());
    for (const auto& [t, dice] : points) {
      if (first) t0 = t, first = false;
      data += fmt::format("{} {}\n", t - t0, dice);
    }
    data += "EOD\n";
    plot += fmt::format("{}$dice{} using 1:2 with linespoints pt 7 ps 0.5 title {}", k == 0 ? "" : ", ", k,
                        gnuplot_quoted(fmt::format("{} (mean {:.3f})", masks[k].kind, masks[k].dice.mean)));
  }
  if (first) throw DegenerateInputError(fmt::format("{}: no evaluated frame has a DICE", camera));
  const std::filesystem::path output = dir / name;
  const std::string script = fmt::format(
      "set terminal {}\nset output {}\n{}set title {}\nset xlabel 'time [s]'\nset ylabel 'table DICE'\n"
      "set yrange [*:1]\nset grid\nset key bottom right\n{}\n",
      gnuplot_terminal(output, 900, 420), gnuplot_quoted(output), data,
      gnuplot_quoted(fmt::format("{}: table DICE of the evaluated frames", camera)), plot);
  run_gnuplot(script, output);
  return name;
}

std::string table_pose_figure(const std::vector<TablePoseError>& errors, const std::filesystem::path& dir) {
  if (errors.empty()) throw DegenerateInputError("no keyframe's table has an error against the truth");
  const std::string name = "table_pose.svg";
  std::string data = "$pose << EOD\n";
  for (const TablePoseError& e : errors) {
    data += fmt::format("{} {} {} {} {}\n", e.timestamp - errors.front().timestamp, e.centre_mm, std::abs(e.top_mm), e.tilt_deg,
                        e.yaw_deg);
  }
  data += "EOD\n";
  const std::filesystem::path output = dir / name;
  const std::string script = fmt::format(
      "set terminal {}\nset output {}\n{}set title 'the fused table against the true table, at each keyframe'\n"
      "set xlabel 'time since the first keyframe [s]'\nset ylabel 'error [mm]'\nset y2label 'error [deg]'\n"
      "set logscale y\nset logscale y2\nset ytics nomirror\nset y2tics\nset grid\nset key top right\n"
      "plot $pose using 1:($2 > 0 ? $2 : 0.01) with linespoints pt 7 ps 0.5 title 'centre (mm)', "
      "'' using 1:($3 > 0 ? $3 : 0.01) with linespoints pt 7 ps 0.5 title 'top height (mm)', "
      "'' using 1:($4 > 0 ? $4 : 0.001) axes x1y2 with linespoints pt 6 ps 0.5 title 'tilt (deg)', "
      "'' using 1:($5 > 0 ? $5 : 0.001) axes x1y2 with linespoints pt 6 ps 0.5 title 'yaw (deg)'\n",
      gnuplot_terminal(output, 900, 420), gnuplot_quoted(output), data);
  run_gnuplot(script, output);
  return name;
}

std::string overlay_figure(const std::string& camera, const std::string& tag, const std::string& frame,
                           const std::vector<std::filesystem::path>& mask_dirs, const std::filesystem::path& gt_dir,
                           const std::filesystem::path& image_dir, int class_id, const std::filesystem::path& dir) {
  const std::string name = fmt::format("{}_{}.jpg", camera, tag);
  const cv::Mat full = frame_overlay(mask_dirs, gt_dir / frame, image_dir, class_id);
  cv::Mat half;
  cv::resize(full, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  if (!cv::imwrite((dir / name).string(), half, {cv::IMWRITE_JPEG_QUALITY, 85}))
    throw InputError(dir / name, "cannot be written");
  return name;
}

std::string cloud_figure(const std::vector<Eigen::Vector3f>& points_base, const std::optional<TableBox>& box,
                         const std::filesystem::path& dir) {
  if (points_base.empty()) throw DegenerateInputError("the fused cloud is empty");
  std::vector<Eigen::Vector3d> corners;
  if (box) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d sign((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
      corners.push_back(box->centre + box->base_from_table * sign.cwiseProduct(box->size));
    }
  }
  // From the side: along the cloud's longer horizontal extent, seen from the robot base's
  // side of it (the base looks along +x or +y at the table).
  Eigen::Vector3f low = points_base.front(), high = low;
  for (const Eigen::Vector3f& p : points_base) low = low.cwiseMin(p), high = high.cwiseMax(p);
  const bool along_y = high.y() - low.y() > high.x() - low.x();
  const int across = along_y ? 0 : 1;
  const float toward = 0.5f * (low[across] + high[across]) > 0.0f ? -1.0f : 1.0f;
  cv::Mat both;
  cv::hconcat(draw_view(points_base, 0, 1, 2, 1.0f, corners, true, "from above"),
              draw_view(points_base, along_y ? 1 : 0, 2, across, toward, corners, false, "from the robot's side"), both);
  const std::string name = "cloud.png";
  if (!cv::imwrite((dir / name).string(), both)) throw InputError(dir / name, "cannot be written");
  return name;
}

}  // namespace orslam::report
