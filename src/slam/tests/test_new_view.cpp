// A frame asked to become a keyframe: the share of its view its last keyframe did not see
// (new_view.h), and the tracker making the keyframe only when that share is large enough.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "geometry/testing/vga_camera.h"
#include "io/images.h"
#include "io/tum_sequence.h"
#include "slam/new_view.h"
#include "slam/system.h"

namespace orslam::slam {
namespace {

FrameGeometry vga_geometry() {
  const PinholeCamera camera = test::vga_camera();
  return FrameGeometry::make(camera, 1000.0, 40.0, 40.0 * 40.0 / camera.fx, features::OrbExtractor{});
}

// A camera moved sideways by t in front of a wall Z = 2 m away, parallel to the keyframe:
// its image is the keyframe's shifted by f t / Z pixels, the columns beyond the
// keyframe's right edge are new (0.2 m at f = 525 px: 52.5 of 640 columns, 8.2%).
TEST(NewView, SidewaysMoveSeesTheColumnsBeyondTheKeyframesImage) {
  const FrameGeometry g = vga_geometry();
  const cv::Mat wall(480, 640, CV_16UC1, cv::Scalar(2000));
  for (const double t : {0.0, 0.1, 0.2, 0.5}) {
    Pose cam_from_world = Pose::Identity();
    cam_from_world.translation() = Eigen::Vector3d(-t, 0, 0);  // the camera at x = t
    const double expected = g.camera.fx * t / 2.0 / g.camera.width;
    EXPECT_NEAR(new_view_fraction(wall, cam_from_world, Pose::Identity(), g), expected, 0.0125) << t;  // 1 sample column
  }
  // Moving towards the wall keeps the whole view inside the keyframe's image; pixels
  // without depth do not count.
  Pose forward = Pose::Identity();
  forward.translation() = Eigen::Vector3d(0, 0, -0.5);
  EXPECT_DOUBLE_EQ(new_view_fraction(wall, forward, Pose::Identity(), g), 0.0);
  EXPECT_DOUBLE_EQ(new_view_fraction(cv::Mat::zeros(480, 640, CV_16UC1), forward, Pose::Identity(), g), 0.0);
  // Turned half a field of view away, about half the view is new.
  const double half_fov = std::atan(0.5 * g.camera.width / g.camera.fx);
  const Pose turned(Eigen::AngleAxisd(-half_fov, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(new_view_fraction(wall, turned, Pose::Identity(), g), 0.5, 0.1);
}

// TUM fr1 xyz, frame 3 asked to become a keyframe (which tracking alone would not make
// it): made when any share of new view will do, refused when all of it must be new.
TEST(NewView, RequestedKeyframeIsMadeWhereEnoughOfTheViewIsNew) {
  const CameraIntrinsics fr1 = tum_intrinsics_preset("fr1");
  const TumSequence seq = open_tum_sequence(std::filesystem::path(ORSLAM_SHARED_DATA) / "tum_fr1_xyz_head", fr1);
  ASSERT_GE(seq.frames.size(), 4u);
  struct Case {
    bool request;
    double min_new_view;
    bool keyframe;
  };
  for (const Case c : {Case{false, 0.0, false}, Case{true, 0.0, true}, Case{true, 1.0, false}}) {
    SlamOptions options;
    options.sequential = true;
    options.tracking.requested_keyframe_min_new_view = c.min_new_view;
    System system(options, fr1);
    FrameRecord last;
    for (std::size_t i = 0; i < 4; ++i) {
      FrameInput in;
      in.index = i;
      in.timestamp = seq.frames[i].timestamp;
      cv::cvtColor(read_color_image(seq.frames[i].rgb), in.gray, cv::COLOR_BGR2GRAY);
      in.depth = read_depth_image(seq.frames[i].depth);
      in.make_keyframe = c.request && i == 3;
      last = system.process(in);
    }
    system.finish();
    ASSERT_TRUE(last.tracked);
    EXPECT_EQ(last.new_keyframe, c.keyframe) << c.request << " " << c.min_new_view;
  }
}

}  // namespace
}  // namespace orslam::slam
