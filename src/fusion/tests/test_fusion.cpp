#include <gtest/gtest.h>

#include "box_cloud.h"
#include "fusion/fusion.h"
#include "fusion/rig_frames.h"
#include "recon/objects.h"

namespace orslam::fusion {
namespace {

constexpr double kL = 1.8, kW = 0.6, kH = 0.9;

struct Scene {
  RigExtrinsics calibration;
  Pose room_from_table;
  Pose room_from_base_t0, room_from_base_t;  // the robot base drives between t0 and t
  Pose op_from_base_t0, op_from_base_t;      // and the arm moves
};

Scene make_scene() {
  Scene s;
  s.calibration.X_cam_op_from_op = make_pose(so3_exp(Eigen::Vector3d(0.1, -0.2, 0.05)), Eigen::Vector3d(0.05, 0.02, 0.1));
  // BASE camera 1.6 m up looking forward/down at the table.
  s.calibration.Y_cam_base_from_base =
      make_pose(so3_exp(Eigen::Vector3d(-2.0, 0.0, 0.0)), Eigen::Vector3d(0.0, 0.3, 1.0)).inverse();
  s.room_from_table = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.4)), Eigen::Vector3d(2.0, 1.0, 0.9));
  s.room_from_base_t0 = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.1)), Eigen::Vector3d(0.5, 0.2, 0.0));
  s.room_from_base_t = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.25)), Eigen::Vector3d(0.8, 0.1, 0.0));
  s.op_from_base_t0 = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.3, 0.2)), Eigen::Vector3d(-0.2, 0.1, -1.5));
  s.op_from_base_t = make_pose(so3_exp(Eigen::Vector3d(0.1, 0.2, -0.3)), Eigen::Vector3d(-0.1, 0.2, -1.4));
  return s;
}

// Camera c's cloud in its own SLAM world (= the camera at t0) and its SLAM pose at t.
CameraCloud camera_cloud(const Scene& s, Mount mount, unsigned faces, const RigExtrinsics& used_calibration,
                         const std::string& name) {
  const auto room_from_cam = [&](const Pose& room_from_base, const Pose& op_from_base) {
    return room_from_base * base_from_camera(mount, *s.calibration.of_mount(mount), op_from_base);
  };
  const Pose room_from_cam_t0 = room_from_cam(s.room_from_base_t0, s.op_from_base_t0);
  const Pose world_from_cam_t = room_from_cam_t0.inverse() * room_from_cam(s.room_from_base_t, s.op_from_base_t);
  const Pose world_from_table = room_from_cam_t0.inverse() * s.room_from_table;
  const recon::Points table_points = testing::box_faces(kL, kW, kH, faces, 0.01, 0.001f, faces);
  CameraCloud cloud;
  cloud.name = name;
  cloud.points = recon::transform_points(world_from_table, table_points);
  cloud.base_from_points = base_from_world(mount, *used_calibration.of_mount(mount), s.op_from_base_t, world_from_cam_t);
  // Its normals, as a camera map has them: the faces' normals, in the cloud's frame.
  const Eigen::Matrix3f rotation = world_from_table.rotation().cast<float>();
  for (const Eigen::Vector3f& p : table_points) cloud.normals.push_back(rotation * testing::box_normal(p, kL, kW, kH));
  return cloud;
}

double fraction_near(const recon::Points& points_base, const Scene& s, double tolerance) {
  const Pose table_from_base = s.room_from_table.inverse() * s.room_from_base_t;
  std::size_t near = 0;
  for (const auto& p : points_base) near += testing::box_distance(table_from_base * p.cast<double>(), kL, kW, kH) < tolerance;
  return static_cast<double>(near) / static_cast<double>(points_base.size());
}

TEST(Fusion, TwoCamerasWithKnownCalibrationLandOnTheSameSurface) {
  const Scene s = make_scene();
  const std::vector<CameraCloud> clouds{
      camera_cloud(s, Mount::base, testing::kTop | testing::kMinusY | testing::kPlusX, s.calibration, "base"),
      camera_cloud(s, Mount::op, testing::kTop | testing::kPlusY | testing::kMinusX, s.calibration, "op")};
  for (const CameraCloud& c : clouds) {
    EXPECT_GT(fraction_near(recon::transform_points(c.base_from_points, c.points), s, 0.004), 0.999) << c.name;
  }
  const FusionResult fused = fuse_clouds(clouds);
  ASSERT_EQ(fused.cameras.size(), 2u);
  EXPECT_GT(fraction_near(fused.points, s, 0.004), 0.995);
  EXPECT_GT(fused.points.size(), 30000u);  // all five faces
  EXPECT_LT(fused.cameras[1].correction.translation().norm(), 0.002);
}

// The BASE camera's cloud placed with the true calibration, the OP camera's with a hand-eye
// error of 16 mm and 0.6 degrees. Top, +x and -y faces seen by both constrain all six
// degrees of freedom.
std::vector<CameraCloud> clouds_with_a_hand_eye_error(const Scene& s) {
  RigExtrinsics wrong = s.calibration;
  wrong.X_cam_op_from_op = make_pose(so3_exp(Eigen::Vector3d(0.01, 0.0, 0.0)), Eigen::Vector3d(0.012, -0.01, 0.0)) *
                           *s.calibration.X_cam_op_from_op;
  const unsigned shared = testing::kTop | testing::kPlusX | testing::kMinusY;
  return {camera_cloud(s, Mount::base, shared, s.calibration, "base"),
          camera_cloud(s, Mount::op, shared | testing::kPlusY, wrong, "op")};
}

TEST(Fusion, IcpCorrectsAHandEyeError) {
  const Scene s = make_scene();
  std::vector<CameraCloud> clouds = clouds_with_a_hand_eye_error(s);
  FusionOptions no_icp;
  no_icp.use_icp = false;
  EXPECT_LT(fraction_near(fuse_clouds(clouds, no_icp).points, s, 0.004), 0.8);
  const FusionResult fused = fuse_clouds(clouds);
  EXPECT_TRUE(fused.cameras[1].icp_applied);
  EXPECT_GT(fraction_near(fused.points, s, 0.004), 0.98);
  // Clouds without normals: both the target's and the source's are estimated.
  for (CameraCloud& c : clouds) c.normals.clear();
  const FusionResult estimated = fuse_clouds(clouds);
  EXPECT_TRUE(estimated.cameras[1].icp_applied);
  EXPECT_GT(fraction_near(estimated.points, s, 0.004), 0.98);
}

TEST(Fusion, IcpTakesTheSourceCloudsOwnNormals) {
  const Scene s = make_scene();
  std::vector<CameraCloud> clouds = clouds_with_a_hand_eye_error(s);
  // Normals along the surfaces instead of across them: the normal-angle test refuses
  // every pair, so ICP cannot correct the error; estimated normals would have let it.
  for (Eigen::Vector3f& n : clouds[1].normals) n = n.unitOrthogonal();
  const FusionResult refused = fuse_clouds(clouds);
  EXPECT_FALSE(refused.cameras[1].icp_applied);
  EXPECT_LT(fraction_near(refused.points, s, 0.004), 0.8);
}

PinholeCamera vga_camera() {
  PinholeCamera camera;
  camera.width = 640, camera.height = 480, camera.fx = camera.fy = 525.0, camera.cx = 319.5, camera.cy = 239.5;
  return camera;
}

// A 1 x 0.4 m table top at z = 0 from x = -0.5 to x_max, one point at the centre of
// each 10 mm voxel.
recon::Points table_top(float x_max = 0.5f) {
  recon::Points top;
  for (int i = -50; i < 50 && 0.01f * static_cast<float>(i) < x_max - 1e-4f; ++i) {
    for (int j = -20; j < 20; ++j) {
      top.emplace_back(0.01f * static_cast<float>(i) + 0.005f, 0.01f * static_cast<float>(j) + 0.005f, 0.0f);
    }
  }
  return top;
}

// A keyframe 2.5 m above that table top looking down (camera z = -world z), the floor
// 0.9 m below the top; its mask holds the top where x <= mask_x_max.
EvidenceView top_down_view(std::size_t cloud, double mask_x_max = 1.0) {
  const PinholeCamera camera = vga_camera();
  Eigen::Matrix3d down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Pose world_from_cam = make_pose(down, Eigen::Vector3d(0.4, 0.0, 2.5));
  cv::Mat depth(camera.height, camera.width, CV_32FC1), mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = world_from_cam.rotation() * camera.back_project(Eigen::Vector2d(u, v), 1.0);
      const Eigen::Vector3d on_top = world_from_cam.translation() + ray * (2.5 / -ray.z());
      const bool table = std::abs(on_top.x()) <= 0.505 && std::abs(on_top.y()) <= 0.205;
      depth.at<float>(v, u) = table ? 2.5f : 3.4f;  // the floor lies 0.9 m below the top
      mask.at<std::uint8_t>(v, u) = table && on_top.x() <= mask_x_max ? 255 : 0;
    }
  }
  return {cloud, world_from_cam, camera, 1000.0, depth, mask};
}

TEST(Fusion, ViewsVoteOutOneCamerasMistake) {
  // Camera b's cloud holds the table top and a patch of floor its network took for
  // table; two keyframes of camera a see the floor there, off their table masks (with
  // votes weighted by the view angle, one view does not outweigh the cloud's own vote).
  const recon::Points top = table_top();
  recon::Points patch;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      patch.emplace_back(0.805f + 0.01f * static_cast<float>(i), 0.005f + 0.01f * static_cast<float>(j), -0.9f);
    }
  }
  recon::Points with_patch = top;
  with_patch.insert(with_patch.end(), patch.begin(), patch.end());
  const std::vector<CameraCloud> clouds{{"a", top, Pose::Identity(), {}}, {"b", with_patch, Pose::Identity(), {}}};
  FusionOptions options;
  options.use_icp = false;
  options.objects.min_fraction = 0.0;  // the votes alone (the patch is also a detached object)
  options.objects.far_min_fraction = 0.0;
  const FusionResult plain = fuse_clouds(clouds, options);
  const EvidenceView view = top_down_view(0);
  const FusionResult voted = fuse_clouds(clouds, options, {view, view});
  const auto on_floor = [](const recon::Points& points) {
    return std::count_if(points.begin(), points.end(), [](const Eigen::Vector3f& p) { return p.z() < -0.5f; });
  };
  EXPECT_GT(on_floor(plain.points), 300);
  EXPECT_EQ(on_floor(voted.points), 0);
  EXPECT_EQ(voted.contradicted_removed, plain.points.size() - voted.points.size());
  EXPECT_GE(voted.points.size(), plain.points.size() - patch.size());
}

TEST(Fusion, ACamerasOwnViewsDoNotVoteAgainOnItsCloud) {
  // Camera b's map holds the whole top: its first keyframes' masks missed the end
  // x > 0.3, which a later keyframe of b created again. Camera a's cloud lacks that end.
  const std::vector<CameraCloud> clouds{{"a", table_top(0.3f), Pose::Identity(), {}},
                                        {"b", table_top(), Pose::Identity(), {}}};
  FusionOptions options;
  options.use_icp = false;
  options.objects.min_fraction = 0.0;
  options.objects.far_min_fraction = 0.0;
  const auto beyond = [](const FusionResult& fused) {
    return std::count_if(fused.points.begin(), fused.points.end(), [](const Eigen::Vector3f& p) { return p.x() > 0.32f; });
  };
  const auto end_voxels = beyond(fuse_clouds(clouds, options));  // without votes (outlier removal trims its corners)
  EXPECT_GT(end_voxels, 650);  // of 18 x 40
  const EvidenceView missed_by_b = top_down_view(1, 0.3), missed_by_a = top_down_view(0, 0.3);
  EXPECT_EQ(beyond(fuse_clouds(clouds, options, {missed_by_b, missed_by_b})), end_voxels);
  EXPECT_EQ(beyond(fuse_clouds(clouds, options, {missed_by_a, missed_by_a})), 0);  // the other camera votes
  options.own_camera_votes = true;
  EXPECT_EQ(beyond(fuse_clouds(clouds, options, {missed_by_b, missed_by_b})), 0);
}

TEST(Fusion, SmallObjectsApartFromTheTableLeave) {
  // A table top in two halves 20 cm apart (a person leaned over its middle in every
  // view), a patch of floor 0.9 m below, and the table's pedestal 25 cm below its
  // middle, apart from the top as well (the drapes end above it).
  recon::Points left, right, patch, pedestal;
  for (int i = 0; i <= 40; ++i) {
    for (int j = -20; j <= 20; ++j) {
      left.emplace_back(-0.5f + 0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.0f);
      right.emplace_back(0.1f + 0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.0f);
    }
  }
  for (int i = 0; i < 12; ++i) {  // 144 points: 8.6% of a half, and dense enough to pass the outlier removal
    for (int j = 0; j < 12; ++j) patch.emplace_back(0.8f + 0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), -0.9f);
  }
  for (int i = 0; i < 18; ++i) {  // 324 points: 19% of a half
    for (int j = 0; j < 18; ++j) pedestal.emplace_back(-0.1f + 0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), -0.25f);
  }
  recon::Points cloud = left;
  cloud.insert(cloud.end(), right.begin(), right.end());
  cloud.insert(cloud.end(), patch.begin(), patch.end());
  const auto count_where = [](const recon::Points& points, auto predicate) {
    return std::count_if(points.begin(), points.end(), predicate);
  };
  const std::vector<std::uint8_t> keep = recon::kept_objects(cloud, {.gap = 0.05, .min_fraction = 0.2});
  EXPECT_EQ(std::count(keep.begin(), keep.end(), 1), static_cast<std::ptrdiff_t>(left.size() + right.size()));
  EXPECT_EQ(recon::largest_object(cloud, 0.05).size(), left.size() + right.size());  // a tie: both halves
  EXPECT_EQ(recon::largest_object(cloud, 0.2).size(), cloud.size() - patch.size());  // a wider gap joins the halves

  // Two cameras, each seeing one half; the first also took the floor patch for table
  // and saw the pedestal. The outlier removal takes the rims first (a fifth of each
  // half, more of the small parts); then the patch has less than a tenth of the largest
  // object's points and leaves, the pedestal (about 16%) stays.
  recon::Points first = left;
  first.insert(first.end(), patch.begin(), patch.end());
  first.insert(first.end(), pedestal.begin(), pedestal.end());
  const std::vector<CameraCloud> two{{"a", first, Pose::Identity(), {}}, {"b", right, Pose::Identity(), {}}};
  FusionOptions options;
  options.use_icp = false;
  const FusionResult fused = fuse_clouds(two, options);
  const auto on_floor = [](const Eigen::Vector3f& p) { return p.z() < -0.5f; };
  const auto on_pedestal = [](const Eigen::Vector3f& p) { return p.z() < -0.1f && p.z() > -0.5f; };
  EXPECT_EQ(count_where(fused.points, on_floor), 0);
  EXPECT_GT(count_where(fused.points, on_pedestal), 150);
  EXPECT_GT(count_where(fused.points, [](const Eigen::Vector3f& p) { return p.x() < -0.2f; }), 600);
  EXPECT_GT(count_where(fused.points, [](const Eigen::Vector3f& p) { return p.x() > 0.2f; }), 600);
  EXPECT_GT(fused.detached_removed, patch.size() / 2);  // the outlier removal takes some of its rim first
  // One camera: the camera map's looser filter keeps near parts with at least 5% of the
  // largest one's points (the pedestal); the floor patch, 12% of a half but 0.9 m off,
  // leaves unless far parts need no more than near ones.
  recon::Points seen = cloud;
  seen.insert(seen.end(), pedestal.begin(), pedestal.end());
  const FusionResult one = fuse_clouds({{"a", seen, Pose::Identity(), {}}}, options);
  EXPECT_EQ(count_where(one.points, on_floor), 0);
  EXPECT_GT(count_where(one.points, on_pedestal), 150);
  options.objects.far_min_fraction = 0.0;
  EXPECT_GT(count_where(fuse_clouds({{"a", seen, Pose::Identity(), {}}}, options).points, on_floor), 100);
  options.single_camera_min_object_fraction = 0.2;
  EXPECT_EQ(count_where(fuse_clouds({{"a", seen, Pose::Identity(), {}}}, options).points, on_floor), 0);
  options.objects.min_fraction = 0.0;
  options.objects.far_min_fraction = 0.0;
  const FusionResult all = fuse_clouds(two, options);
  EXPECT_EQ(all.detached_removed, 0u);
  EXPECT_GT(count_where(all.points, on_floor), 100);
}

// One camera's cloud passed its own map's outlier removal already: the fusion does not
// take its rim off again (single_camera_outlier_removal), as it does for several clouds.
TEST(Fusion, OneCamerasCloudIsNotFilteredForOutliersAgain) {
  recon::Points top, other;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      // Voxel centres: every point in a voxel of its own.
      top.emplace_back(0.005f + 0.01f * static_cast<float>(i), 0.005f + 0.01f * static_cast<float>(j), 0.005f);
      other.emplace_back(0.605f + 0.01f * static_cast<float>(i), 0.005f + 0.01f * static_cast<float>(j), 0.005f);
    }
  }
  FusionOptions options;
  options.use_icp = false;
  options.outlier_corner_floor = false;  // the paper's statistic, which cuts a clean grid's rim
  const FusionResult one = fuse_clouds({{"a", top, Pose::Identity(), {}}}, options);
  EXPECT_EQ(one.outliers_removed, 0u);
  EXPECT_EQ(one.points.size(), top.size());
  options.single_camera_outlier_removal = true;
  const FusionResult filtered = fuse_clouds({{"a", top, Pose::Identity(), {}}}, options);
  EXPECT_GT(filtered.outliers_removed, 0u);  // the rim: its k = 100 nearest lie further
  options.single_camera_outlier_removal = false;
  EXPECT_GT(fuse_clouds({{"a", top, Pose::Identity(), {}}, {"b", other, Pose::Identity(), {}}}, options).outliers_removed, 0u);
}

}  // namespace
}  // namespace orslam::fusion
