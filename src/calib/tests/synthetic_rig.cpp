#include "synthetic_rig.h"

#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace orslam::calib::testing {

PinholeCamera test_camera() {
  PinholeCamera c;
  c.width = 640;
  c.height = 480;
  c.fx = 600.0;
  c.fy = 600.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

cv::Mat render_board(const PinholeCamera& camera, const Pose& cam_from_board, const BoardSpec& board, int supersample) {
  const Pose board_from_cam = cam_from_board.inverse();
  const Eigen::Matrix3d r = board_from_cam.linear();
  const Eigen::Vector3d o = board_from_cam.translation();
  cv::Mat image(camera.height, camera.width, CV_8U);
  const double s = board.square;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      double sum = 0.0;
      for (int a = 0; a < supersample; ++a) {
        for (int b = 0; b < supersample; ++b) {
          const Eigen::Vector2d pixel(u + (b + 0.5) / supersample - 0.5, v + (a + 0.5) / supersample - 0.5);
          const Eigen::Vector3d ray = r * Eigen::Vector3d((pixel.x() - camera.cx) / camera.fx,
                                                          (pixel.y() - camera.cy) / camera.fy, 1.0);
          double value = 128.0;
          if (std::abs(ray.z()) > 1e-12) {
            const double depth = -o.z() / ray.z();
            if (depth > 0.0) {
              const Eigen::Vector3d p = o + depth * ray;
              const int i = static_cast<int>(std::floor(p.x() / s));
              const int j = static_cast<int>(std::floor(p.y() / s));
              if (i >= -2 && i <= board.cols && j >= -2 && j <= board.rows) {
                const bool margin = i == -2 || j == -2 || i == board.cols || j == board.rows;
                value = (!margin && (i + j) % 2 == 0) ? 20.0 : 235.0;
              }
            }
          }
          sum += value;
        }
      }
      image.at<unsigned char>(v, u) = cv::saturate_cast<unsigned char>(sum / (supersample * supersample));
    }
  }
  return image;
}

Pose look_at_board(const BoardSpec& board, const Eigen::Vector3d& centre, double roll) {
  const Eigen::Vector3d target((board.cols - 1) * board.square / 2.0, (board.rows - 1) * board.square / 2.0, 0.0);
  const Eigen::Vector3d z = (target - centre).normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rot;
  rot << x, y, z;
  rot = rot * so3_exp(Eigen::Vector3d(0.0, 0.0, roll));
  return make_pose(rot, centre).inverse();
}

SyntheticRigTruth write_synthetic_rig(const std::filesystem::path& dir, const SyntheticRigOptions& options) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "calibration" / "op");
  std::filesystem::create_directories(dir / "calibration" / "base");
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SyntheticRigTruth truth;
  truth.board = BoardSpec{9, 6, 0.04};
  truth.X_cam_op_from_op = make_pose(so3_exp(Eigen::Vector3d(0.1, -2.0, 0.3)), Eigen::Vector3d(0.05, -0.12, 0.2));
  truth.board_from_base = make_pose(so3_exp(Eigen::Vector3d(2.0, 0.2, -0.4)), Eigen::Vector3d(-0.1, 0.4, 1.1));
  const Pose cam_base_from_board = look_at_board(truth.board, Eigen::Vector3d(0.35, -0.1, -0.75), 0.1);
  truth.Y_cam_base_from_base = cam_base_from_board * truth.board_from_base;

  RigConfig config;
  for (const char* name : {"base", "op"}) {
    RigCamera cam;
    cam.name = name;
    cam.intrinsics.camera = test_camera();
    cam.mount = std::string(name) == "op" ? Mount::op : Mount::base;
    config.cameras.push_back(cam);
  }
  RigGroundTruth gt;
  gt.X_cam_op_from_op = truth.X_cam_op_from_op;
  gt.Y_cam_base_from_base = truth.Y_cam_base_from_base;
  gt.board_from_base = truth.board_from_base;
  gt.square_size = truth.board.square;
  gt.board_rows = truth.board.rows;
  gt.board_cols = truth.board.cols;
  config.ground_truth = gt;
  write_rig_yaml(dir / "rig.yaml", config);

  std::ofstream captures(dir / "calibration" / "captures.txt");
  captures << "# capture_id tx ty tz qx qy qz qw (op_from_base)\n";
  const auto finish = [&](cv::Mat image) {
    if (options.blur_sigma > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), options.blur_sigma);
    if (options.pixel_noise > 0.0) {
      cv::Mat noise(image.size(), CV_32F);
      cv::randn(noise, 0.0, options.pixel_noise);
      cv::Mat f;
      image.convertTo(f, CV_32F);
      f += noise;
      f.convertTo(image, CV_8U);
    }
    return image;
  };
  cv::setRNGSeed(static_cast<int>(options.seed));
  for (int i = 0; i < options.captures; ++i) {
    // Views from a cone around the board normal, 0.5-0.8 m away, rolled up to 180 deg
    // (so that the detector's corner order has to be made canonical).
    const double azimuth = 2.0 * 3.14159265358979 * (i + 0.3 * u(rng)) / options.captures;
    const double tilt = 0.25 + 0.25 * std::abs(u(rng));
    const double distance = 0.75 + 0.15 * u(rng);
    const Eigen::Vector3d centre(0.16 + distance * std::sin(tilt) * std::cos(azimuth),
                                 0.10 + distance * std::sin(tilt) * std::sin(azimuth), -distance * std::cos(tilt));
    const double roll = (i % 4 == 3 ? 3.0 : 0.0) + 0.4 * u(rng);
    const Pose cam_op_from_board = look_at_board(truth.board, centre, roll);
    const Pose op_from_base = truth.X_cam_op_from_op.inverse() * cam_op_from_board * truth.board_from_base;
    const std::string id = fmt::format("{:03d}", i);
    const auto tq = pose_to_tq(op_from_base);
    captures << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", id, tq[0], tq[1], tq[2],
                            tq[3], tq[4], tq[5], tq[6]);
    cv::imwrite((dir / "calibration" / "op" / (id + ".png")).string(),
                finish(render_board(test_camera(), cam_op_from_board, truth.board)));
    cv::imwrite((dir / "calibration" / "base" / (id + ".png")).string(),
                finish(render_board(test_camera(), cam_base_from_board, truth.board)));
  }
  return truth;
}

}  // namespace orslam::calib::testing
