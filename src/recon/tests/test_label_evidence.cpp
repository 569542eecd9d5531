#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/error.h"
#include "recon/label_evidence.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

// A wall 1 m in front of the camera (identity pose, looking along +z); the mask
// covers the left half of the image (columns < 320).
struct WallView {
  PinholeCamera camera = testing::vga_camera();
  cv::Mat depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.0f));
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  WallView() { mask.colRange(0, 320).setTo(255); }
  // The point at depth z on the ray through pixel (u, v).
  Eigen::Vector3f at(double u, double v, double z) const {
    return Eigen::Vector3f(static_cast<float>((u - camera.cx) / camera.fx * z),
                           static_cast<float>((v - camera.cy) / camera.fy * z), static_cast<float>(z));
  }
};

TEST(LabelEvidence, VotesFollowTheDepthAndTheMask) {
  const WallView view;
  const Points points = {
      view.at(100, 240, 1.0),  // on the wall, on the mask: for
      view.at(500, 240, 1.0),  // on the wall, far from the mask: against
      view.at(320, 240, 1.0),  // on the wall, one pixel right of the mask: inside the margin, no vote
      view.at(500, 240, 0.7),  // in front of the wall where it sees the wall: seen through, against
      view.at(100, 240, 1.4),  // behind the wall: occluded, no vote
  };
  const Normals normals(points.size(), Eigen::Vector3f(0.0f, 0.0f, -1.0f));
  std::vector<LabelVotes> votes(points.size(), LabelVotes{.table = 0, .other = 0});
  add_label_votes(points, normals, view.camera, Pose::Identity(), view.depth, 1.0, view.mask, {}, votes);
  EXPECT_EQ(votes[0].table, 1);
  EXPECT_EQ(votes[0].other, 0);
  EXPECT_EQ(votes[1].table, 0);
  EXPECT_EQ(votes[1].other, 1);
  EXPECT_EQ(votes[2].table + votes[2].other, 0);
  EXPECT_EQ(votes[3].other, 1);
  EXPECT_EQ(votes[4].table + votes[4].other, 0);
}

TEST(LabelEvidence, SeenThroughNeedsTheWholeNeighbourhoodBehindTheVoxel) {
  WallView view;
  view.depth.at<float>(240, 501) = 0.6f;  // a nearer reading beside pixel (500, 240)
  view.depth.at<float>(240, 451) = 0.0f;  // no reading beside pixel (450, 240)
  const Points points = {
      view.at(500, 240, 0.7),  // in front of the wall, but a neighbour reads nearer: no vote
      view.at(450, 240, 0.7),  // in front of the wall, the valid neighbours all read it: against
      view.at(639, 240, 1.0),  // on the wall at the image border, off the mask: against
      view.at(0, 240, 1.0),    // on the wall at the other border, on the mask: for
  };
  const Normals normals(points.size(), Eigen::Vector3f(0.0f, 0.0f, -1.0f));
  std::vector<LabelVotes> votes(points.size(), LabelVotes{.table = 0, .other = 0});
  add_label_votes(points, normals, view.camera, Pose::Identity(), view.depth, 1.0, view.mask, {}, votes);
  EXPECT_EQ(votes[0].table + votes[0].other, 0);
  EXPECT_EQ(votes[1].other, 1);
  EXPECT_EQ(votes[2].other, 1);
  EXPECT_EQ(votes[3].table, 1);
}

TEST(LabelEvidence, GrazingViewsDoNotVote) {
  const WallView view;
  // On the optical axis, off the mask: a vote against if the view were not edge-on.
  const Points points = {view.at(view.camera.cx, view.camera.cy, 1.0)};
  const Normals along_the_ray = {Eigen::Vector3f(1.0f, 0.0f, 0.0f)};
  std::vector<LabelVotes> votes(1, LabelVotes{.table = 0, .other = 0});
  add_label_votes(points, along_the_ray, view.camera, Pose::Identity(), view.depth, 1.0, view.mask, {}, votes);
  EXPECT_EQ(votes[0].table + votes[0].other, 0);
}

// One voxel seen frontally on the mask once and obliquely (|cos| = 0.4) off the mask
// twice: counted alike, the two oblique views vote it out against its creation and
// the frontal view; weighted by the view angle, the frontal view prevails.
TEST(LabelEvidence, ViewWeightingLetsAFrontalViewOutvoteObliqueOnes) {
  const WallView view;
  const Points point = {view.at(100, 240, 1.0)};
  const Eigen::Vector3f towards_camera = -point[0].normalized();
  const Eigen::Vector3f oblique = Eigen::AngleAxisf(std::acos(0.4f), Eigen::Vector3f::UnitY()) * towards_camera;
  const cv::Mat no_table = cv::Mat::zeros(480, 640, CV_8UC1);
  for (const bool weighted : {false, true}) {
    LabelEvidenceOptions options;
    options.weight_by_view_angle = weighted;
    std::vector<LabelVotes> votes(1);  // the creating keyframe's vote
    add_label_votes(point, {towards_camera}, view.camera, Pose::Identity(), view.depth, 1.0, view.mask, options, votes);
    add_label_votes(point, {oblique}, view.camera, Pose::Identity(), view.depth, 1.0, no_table, options, votes);
    EXPECT_NEAR(votes[0].other, weighted ? 0.4f : 1.0f, 1e-5f);
    add_label_votes(point, {oblique}, view.camera, Pose::Identity(), view.depth, 1.0, no_table, options, votes);
    EXPECT_FLOAT_EQ(votes[0].table, 2.0f);
    EXPECT_EQ(uncontradicted(votes)[0], weighted ? 1 : 0) << "weighted " << weighted;
  }
}

// The fusion stage votes with the same keyframe images once per fusion: the images
// must come back as they went in, and the same call must give the same votes.
TEST(LabelEvidence, LeavesTheImagesItReadsUnchanged) {
  const WallView view;
  cv::Mat depth = view.depth.clone(), mask = view.mask.clone();
  depth(cv::Rect(400, 200, 20, 20)).setTo(0.0f);  // a hole: the margin's minimum filter skips it
  const cv::Mat depth_before = depth.clone(), mask_before = mask.clone();
  const Points points = {view.at(320, 240, 1.0), view.at(500, 240, 1.0)};
  std::vector<LabelVotes> first(points.size(), LabelVotes{.table = 0, .other = 0}), second = first;
  add_label_votes(points, {}, view.camera, Pose::Identity(), depth, 1.0, mask, {}, first);
  add_label_votes(points, {}, view.camera, Pose::Identity(), depth, 1.0, mask, {}, second);
  EXPECT_EQ(cv::countNonZero(mask != mask_before), 0);
  EXPECT_EQ(cv::countNonZero(depth != depth_before), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(first[i].table, second[i].table);
    EXPECT_EQ(first[i].other, second[i].other);
  }
}

TEST(LabelEvidence, OnlyTheFlaggedPointsGetVotes) {
  const WallView view;
  const Points points = {view.at(100, 240, 1.0), view.at(500, 240, 1.0), view.at(500, 200, 1.0)};
  const std::vector<std::uint8_t> only = {1, 0, 1};
  std::vector<LabelVotes> votes(points.size(), LabelVotes{.table = 0, .other = 0});
  add_label_votes(points, {}, view.camera, Pose::Identity(), view.depth, 1.0, view.mask, {}, votes, &only);
  EXPECT_EQ(votes[0].table, 1);
  EXPECT_EQ(votes[1].table + votes[1].other, 0);
  EXPECT_EQ(votes[2].other, 1);
  const std::vector<std::uint8_t> too_few = {1, 1};
  EXPECT_THROW(add_label_votes(points, {}, view.camera, Pose::Identity(), view.depth, 1.0, view.mask, {}, votes, &too_few),
               DegenerateInputError);
}

}  // namespace
}  // namespace orslam::recon
