// The real eye-in-hand capture in shared data (ViSP's Franka sample): 8 images of a 9x6 board.
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "calib/captures.h"
#include "calib/handeye_io.h"
#include "core/error.h"
#include "core/testing/process_scratch.h"

namespace orslam::calib {
namespace {

const std::filesystem::path kFranka = std::filesystem::path(ORSLAM_SHARED_DATA) / "handeye_franka_eye_in_hand";

struct Franka {
  PinholeCamera camera;
  std::vector<RobotCapture> captures;
  std::vector<DetectedCapture> detections;
  std::vector<Pose> flange_from_base;
  BoardSpec board{9, 6, 0.0236};
};

Franka load() {
  Franka f;
  f.camera = read_visp_camera_xml(kFranka / "franka_camera.xml");
  f.captures = read_visp_captures(kFranka);
  std::vector<std::string> ids;
  std::vector<std::filesystem::path> images;
  for (const RobotCapture& c : f.captures) {
    ids.push_back(c.id);
    images.push_back(c.image);
    f.flange_from_base.push_back(c.base_from_flange.inverse());
  }
  DetectionOptions options;
  options.board = f.board;
  f.detections = detect_captures(ids, images, f.camera, options);
  return f;
}

TEST(Franka, ReadsViSPLayout) {
  const Franka f = load();
  EXPECT_DOUBLE_EQ(f.camera.fx, 607.5931396484375);
  EXPECT_EQ(f.camera.width, 640);
  ASSERT_EQ(f.captures.size(), 8u);
  EXPECT_EQ(f.captures[0].id, "1");
  EXPECT_NEAR(f.captures[0].base_from_flange.translation().x(), 0.335091, 1e-12);
  EXPECT_NEAR(so3_log(f.captures[0].base_from_flange.linear()).x(), -3.01226, 1e-5);
}

TEST(Franka, DetectsEveryBoardWithSubPixelReprojection) {
  const Franka f = load();
  for (const DetectedCapture& d : f.detections) {
    ASSERT_TRUE(d.board.has_value()) << d.id << ": " << d.rejected;
    EXPECT_LT(d.board->rms_px, 0.8) << d.id;
  }
}

TEST(Franka, AgreesWithOpenCVMethods) {
  const Franka f = load();
  for (bool refine : {false, true}) {
    HandEyeOptions options;
    options.compare_all = true;
    options.refine = refine;
    const HandEyeSolution s = solve_hand_eye_captures(f.detections, f.flange_from_base, f.camera, f.board, options);
    EXPECT_EQ(s.used.size(), 8u);
    EXPECT_LT(s.mean_pnp_rms_px, 0.6);
    for (const auto& [method, x] : s.methods) {
      if (method == HandEyeMethod::andreff || method == HandEyeMethod::cv_andreff) continue;  // cv_andreff: 8 mm off in z
      const PoseResidual d = pose_error(s.cam_from_hand.inverse(), x.inverse());
      EXPECT_LT(d.rotation_deg, refine ? 0.3 : 0.1) << method_name(method) << " refine " << refine;
      EXPECT_LT(d.translation_mm, refine ? 2.0 : 1.0) << method_name(method) << " refine " << refine;
    }
    // The camera sits about 7 cm from the flange, rotated ~90 deg about the flange's z.
    EXPECT_NEAR(s.cam_from_hand.inverse().translation().norm(), 0.079, 0.005);
    for (const CaptureResidual& r : s.residuals) EXPECT_LT(r.consistency.translation_mm, 6.0) << r.id;
  }
}

TEST(Franka, CaptureListMatchesViSPLayout) {
  const Franka f = load();
  const std::filesystem::path& dir = test::process_scratch("calib");
  std::ofstream list(dir / "franka_list.txt");
  list << "# image tx ty tz qx qy qz qw (base_from_flange)\n";
  for (const RobotCapture& c : f.captures) {
    const auto tq = pose_to_tq(c.base_from_flange);
    list << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                        std::filesystem::relative(c.image, dir).string(), tq[0], tq[1], tq[2], tq[3], tq[4], tq[5], tq[6]);
  }
  list.close();
  const std::vector<RobotCapture> read = read_capture_list(dir / "franka_list.txt");
  ASSERT_EQ(read.size(), f.captures.size());
  EXPECT_TRUE(std::filesystem::equivalent(read[3].image, f.captures[3].image));
  EXPECT_LT(pose_error(read[3].base_from_flange, f.captures[3].base_from_flange).translation_mm, 1e-9);
}

}  // namespace
}  // namespace orslam::calib
