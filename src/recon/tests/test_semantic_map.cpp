#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "core/error.h"
#include "recon/depth_points.h"
#include "recon/semantic_map.h"
#include "synthetic.h"

namespace orslam::recon {
namespace {

using testing::Box;

// A 1.6 x 0.6 x 0.9 m table-like box, world z up.
const Box kTable{{-0.8, -0.3, 0.0}, {0.8, 0.3, 0.9}};

Pose camera_a() { return testing::look_at({1.2, -1.4, 1.9}, {0.0, 0.0, 0.8}, Eigen::Vector3d::UnitZ()); }
Pose camera_b() { return testing::look_at({1.8, 0.7, 1.9}, {0.0, 0.0, 0.8}, Eigen::Vector3d::UnitZ()); }

TEST(DepthBackProjector, PointsLieOnTheRenderedBox) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth, mask;
  render_box(kTable, camera, camera_a(), depth, mask);
  const DepthBackProjector projector(camera, 1000.0);
  const Points points = projector.back_project(depth, mask);
  EXPECT_EQ(points.size(), static_cast<std::size_t>(cv::countNonZero(mask)));
  for (const auto& p : transform_points(camera_a(), points)) EXPECT_LT(kTable.surface_distance(p.cast<double>()), 0.003);
  cv::Mat half_mask = mask.clone();
  half_mask.colRange(0, 320).setTo(0);
  const Points half = projector.back_project(depth, half_mask, {.pixel_stride = 2});
  EXPECT_LT(half.size(), points.size() / 4 + 1);
  EXPECT_THROW(projector.back_project(cv::Mat::zeros(10, 10, CV_16UC1), cv::Mat()), DegenerateInputError);
}

// The depth image's normals are the faces' (the box is axis-aligned); across the
// silhouette, and for a point outside the image, there is none.
TEST(DepthBackProjector, ImageNormalsAreTheBoxFaces) {
  const PinholeCamera camera = testing::vga_camera();
  cv::Mat depth, mask;
  render_box(kTable, camera, camera_a(), depth, mask);
  const DepthBackProjector projector(camera, 1000.0);
  Points points = projector.back_project(depth, mask, {.pixel_stride = 4});
  points.push_back(Eigen::Vector3f(5.0f, 0.0f, 1.0f));  // projects far outside the image
  const Normals normals = projector.image_normals(depth, mask, points, 5, 0.05f);
  ASSERT_EQ(normals.size(), points.size());
  EXPECT_TRUE(normals.back().isZero());
  std::size_t with_normal = 0, on_face = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    if (normals[i].isZero()) continue;
    ++with_normal;
    EXPECT_NEAR(normals[i].norm(), 1.0f, 1e-4f);
    const Eigen::Vector3d p = camera_a() * points[i].cast<double>();
    const Eigen::Vector3d n = camera_a().rotation() * normals[i].cast<double>();
    Eigen::Index axis = 0;
    (p - kTable.low).cwiseAbs().cwiseMin((kTable.high - p).cwiseAbs()).minCoeff(&axis);
    on_face += std::abs(n[axis]) > std::cos(10.0 * M_PI / 180.0);
  }
  EXPECT_GT(with_normal, 0.85 * static_cast<double>(points.size()));
  EXPECT_GT(on_face, 0.95 * static_cast<double>(with_normal));  // the rest: pixels by the edges
  // Without the mask the box's silhouette against the empty background has no reading.
  const Normals unmasked = projector.image_normals(depth, cv::Mat(), points, 5, 0.05f);
  std::size_t unmasked_with_normal = 0;
  for (const auto& n : unmasked) unmasked_with_normal += !n.isZero();
  EXPECT_EQ(unmasked_with_normal, with_normal);
}

TEST(SemanticMap, TwoViewsOfABoxLandOnItsSurfaces) {
  const PinholeCamera camera = testing::vga_camera();
  SemanticMap map(camera, 1000.0);
  cv::Mat depth, mask;
  render_box(kTable, camera, camera_a(), depth, mask);
  const KeyframeUpdate first = map.integrate(depth, mask, camera_a());
  EXPECT_FALSE(first.icp_applied);  // empty map: nothing to register against
  const std::size_t after_first = map.size();
  EXPECT_GT(after_first, 3000u);

  // The second view comes with a SLAM pose that is off by 1.5 cm and 1 degree; ICP corrects it.
  render_box(kTable, camera, camera_b(), depth, mask);
  const Pose slam_error = make_pose(so3_exp(Eigen::Vector3d(0.0, 0.0, 1.0 * M_PI / 180.0)), Eigen::Vector3d(0.01, -0.008, 0.007));
  const KeyframeUpdate second = map.integrate(depth, mask, slam_error * camera_b());
  EXPECT_TRUE(second.icp_applied);
  EXPECT_GT(second.icp.iterations, 0);
  const Pose residual = second.world_from_cam_refined * camera_b().inverse();
  EXPECT_LT(residual.translation().norm(), 0.004);
  EXPECT_LT(rotation_angle(residual.rotation()), 0.3 * M_PI / 180.0);
  EXPECT_GT(map.size(), after_first + 1000);  // the second view adds the far sides

  std::size_t near = 0;
  for (const auto& p : map.points()) near += kTable.surface_distance(p.cast<double>()) < 0.004;
  EXPECT_GE(static_cast<double>(near), 0.99 * static_cast<double>(map.size()));
  EXPECT_EQ(map.normals().size(), map.size());
  EXPECT_GT(second.total_ms, 0.0);
}

TEST(SemanticMap, OutlierRemovalDropsSpeckles) {
  const PinholeCamera camera = testing::vga_camera();
  SemanticMap map(camera, 1000.0);
  cv::Mat depth, mask;
  render_box(kTable, camera, camera_a(), depth, mask);
  // Flying pixels: some mask pixels get a depth far in front of the surface.
  for (int v = 100; v < 380; v += 37) {
    for (int u = 100; u < 540; u += 41) {
      if (mask.at<std::uint8_t>(v, u)) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(depth.at<std::uint16_t>(v, u) - 400);
    }
  }
  const KeyframeUpdate update = map.integrate(depth, mask, camera_a());
  EXPECT_GT(update.outliers_removed, 0u);
  for (const auto& p : map.points()) EXPECT_LT(kTable.surface_distance(p.cast<double>()), 0.01);
}

// Keyframes of the box from a short arc of camera positions with 2 mm depth noise.
std::vector<std::pair<cv::Mat, Pose>> arc_frames(int count) {
  const PinholeCamera camera = testing::vga_camera();
  std::vector<std::pair<cv::Mat, Pose>> frames;
  cv::RNG rng(5);
  for (int f = 0; f < count; ++f) {
    const double angle = -0.9 + 0.15 * f;
    const Pose pose = testing::look_at({2.0 * std::cos(angle), 2.0 * std::sin(angle), 1.9}, {0.0, 0.0, 0.6},
                                       Eigen::Vector3d::UnitZ());
    cv::Mat depth, mask;
    render_box(kTable, camera, pose, depth, mask);
    cv::Mat noise(depth.size(), CV_32FC1);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
    cv::Mat noisy;
    depth.convertTo(noisy, CV_32FC1);
    noisy += noise;
    noisy.setTo(0, mask == 0);
    noisy.convertTo(depth, CV_16UC1);
    frames.emplace_back(depth, pose);
  }
  return frames;
}

TEST(SemanticMap, IncrementalOutlierRemovalMatchesFullRecomputation) {
  const auto frames = arc_frames(4);
  SemanticMapOptions full_options, default_options;
  for (SemanticMapOptions* o : {&full_options, &default_options}) o->voxel_grid.voxel_size = 0.02;
  full_options.incremental_outlier_removal = false;
  SemanticMap full(testing::vga_camera(), 1000.0, full_options);
  SemanticMap fast(testing::vga_camera(), 1000.0, default_options);
  std::size_t recomputed = 0, full_recomputed = 0;
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto& [depth, pose] : frames) {
      const cv::Mat mask = depth > 0;
      full_recomputed += full.integrate(depth, mask, pose).outlier_recomputed;
      const KeyframeUpdate u = fast.integrate(depth, mask, pose);
      EXPECT_LE(u.outlier_recomputed, u.map_points + u.outliers_hidden + u.outliers_removed);
      recomputed += u.outlier_recomputed;
    }
  }
  // Re-observing the same views recomputes a fraction of the voxels, and the map
  // differs from the fully recomputed one by a few voxels at most.
  EXPECT_LT(recomputed, full_recomputed / 2);
  EXPECT_NEAR(static_cast<double>(fast.size()), static_cast<double>(full.size()), 0.01 * static_cast<double>(full.size()));
  std::size_t near = 0;
  for (const auto& p : fast.points()) near += kTable.surface_distance(p.cast<double>()) < 0.008;
  EXPECT_GT(static_cast<double>(near), 0.99 * static_cast<double>(fast.size()));
}

// A first keyframe of fewer than k + 1 voxels (a speck 0.6 m off the table) has no
// (k+1)-th neighbour to bound what later voxels do to its d_i: once the table's voxels
// arrive it is judged again, as recomputing everything judges it, and left out of P_c.
TEST(SemanticMap, ASmallFirstCloudIsJudgedAgainOnceTheMapGrows) {
  SemanticMapOptions incremental, full;
  for (SemanticMapOptions* o : {&incremental, &full}) {
    o->use_icp = false;
    o->label_evidence.enabled = false;
  }
  full.incremental_outlier_removal = false;
  SemanticMap a(testing::vga_camera(), 1000.0, incremental), b(testing::vga_camera(), 1000.0, full);
  Points speck, table;
  for (float x = 0.0f; x < 0.06f; x += 0.004f) {
    for (float y = 0.0f; y < 0.05f; y += 0.004f) speck.emplace_back(0.6f + x, 0.6f + y, 2.0f);
  }
  for (float x = -0.5f; x < 0.3f; x += 0.004f) {
    for (float y = -0.4f; y < 0.3f; y += 0.004f) table.emplace_back(x, y, 2.0f);
  }
  const auto speck_voxels = [](const SemanticMap& m) {
    return std::ranges::count_if(m.points(), [](const Eigen::Vector3f& p) { return p.x() > 0.55f && p.y() > 0.55f; });
  };
  a.integrate_points(speck, Pose::Identity());
  b.integrate_points(speck, Pose::Identity());
  ASSERT_LE(a.size(), 100u);
  ASSERT_GT(speck_voxels(a), 0);
  for (int keyframe = 1; keyframe <= 3; ++keyframe) {
    a.integrate_points(table, Pose::Identity());
    b.integrate_points(table, Pose::Identity());
    EXPECT_EQ(speck_voxels(b), 0) << keyframe;
    EXPECT_EQ(speck_voxels(a), speck_voxels(b)) << keyframe;
  }
}

// Keyframes of lattice points at voxel centres (no voxel moves), sparse patches first,
// dense ones after: the threshold drops past d_i that dirty_voxels left because they lay
// below the last one. Every verdict is the one the exact d_i (brute force over the
// merged voxels) gets against the map's threshold.
TEST(SemanticMap, IncrementalOutlierVerdictsFollowADroppingThreshold) {
  SemanticMapOptions options;
  options.use_icp = false;
  options.label_evidence.enabled = false;
  options.outlier_corner_floor = false;
  options.outlier_refresh_interval = 1000;
  const auto key = [](const Eigen::Vector3f& p) {
    return std::make_tuple(std::lround(p.x() * 200.0f), std::lround(p.y() * 200.0f), std::lround(p.z() * 200.0f));
  };
  const auto k = static_cast<std::size_t>(options.outlier_removal.k);
  std::size_t misjudged = 0, hidden = 0, dropped = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> corner(0, 40), side(6, 30), step(2, 5);
    SemanticMap map(testing::vga_camera(), 1000.0, options);
    double last_threshold = 0.0;
    for (int keyframe = 0; keyframe < 7; ++keyframe) {
      Points points;
      for (int patch = 0; patch < 3; ++patch) {
        const int x0 = corner(rng), y0 = corner(rng), w = side(rng), h = side(rng);
        const int s = keyframe < 3 ? step(rng) : 1;  // sparse first, dense later
        for (int x = x0; x < x0 + w; x += s) {
          for (int y = y0; y < y0 + h; y += s) points.emplace_back((x + 0.5f) * 0.01f, (y + 0.5f) * 0.01f, (patch * 7 + 0.5f) * 0.01f);
        }
      }
      // The merged voxels: the map's before this keyframe and the keyframe's.
      std::map<std::tuple<long, long, long>, Eigen::Vector3f> merged;
      for (const Eigen::Vector3f& p : map.voxels()) merged.emplace(key(p), p);
      for (const Eigen::Vector3f& p : points) merged.emplace(key(p), p);
      const KeyframeUpdate u = map.integrate_points(points, Pose::Identity());
      hidden += u.outliers_hidden;
      dropped += u.outlier_threshold < last_threshold - options.outlier_statistic_tolerance;
      last_threshold = u.outlier_threshold;
      std::set<std::tuple<long, long, long>> kept;
      for (const Eigen::Vector3f& p : map.points()) kept.insert(key(p));
      for (const auto& [voxel, p] : merged) {
        std::vector<double> distances;
        for (const auto& [other, q] : merged) {
          if (other != voxel) distances.push_back((p - q).cast<double>().norm());
        }
        const std::size_t n = std::min(k, distances.size());
        std::nth_element(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(n - 1), distances.end());
        double sum = 0.0;
        for (std::size_t i = 0; i < n; ++i) sum += distances[i];
        const double d = sum / static_cast<double>(n);
        if (std::abs(d - u.outlier_threshold) < 1e-5) continue;  // float sums may decide either way
        misjudged += (d <= u.outlier_threshold) != kept.contains(voxel);
      }
    }
  }
  EXPECT_GT(dropped, 0u);  // the case this test is about
  EXPECT_GT(hidden, 0u);   // older voxels did fail later
  EXPECT_EQ(misjudged, 0u);
}

// Depth of the nearest of several boxes, and the mask of those among them flagged.
void render_scene(const std::vector<std::pair<Box, bool>>& boxes, const PinholeCamera& camera, const Pose& world_from_cam,
                  cv::Mat& depth, cv::Mat& mask) {
  depth = cv::Mat::zeros(camera.height, camera.width, CV_16UC1);
  mask = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  for (const auto& [box, masked] : boxes) {
    cv::Mat d, m;
    render_box(box, camera, world_from_cam, d, m);
    const cv::Mat nearer = (d > 0) & ((depth == 0) | (d < depth));
    d.copyTo(depth, nearer);
    mask.setTo(masked ? 255 : 0, nearer);
  }
}

TEST(SemanticMap, MaskMistakesAreVotedOutByLaterKeyframes) {
  // The first keyframe's network takes a person next to the table for table; the
  // person walks off, and two later keyframes see the wall and floor behind where they stood.
  const PinholeCamera camera = testing::vga_camera();
  const Box person{{-0.4, -1.0, 0.0}, {0.0, -0.6, 1.7}};
  const Box wall{{-3.0, 3.0, 0.0}, {3.0, 3.2, 3.0}};
  const Box back_wall{{-3.2, -3.0, 0.0}, {-3.0, 3.0, 3.0}};
  const Box floor{{-3.0, -3.0, -0.1}, {3.0, 3.0, 0.0}};
  const Pose first_view = testing::look_at({1.5, -2.4, 1.9}, {0.0, 0.0, 0.8}, Eigen::Vector3d::UnitZ());
  const Pose views[] = {testing::look_at({2.0, -1.8, 1.9}, {0.0, 0.0, 0.8}, Eigen::Vector3d::UnitZ()),
                        testing::look_at({0.6, -2.8, 1.9}, {0.0, 0.0, 0.8}, Eigen::Vector3d::UnitZ())};
  for (const bool evidence : {true, false}) {
    SemanticMapOptions options;
    options.label_evidence.enabled = evidence;
    options.use_icp = false;  // exact poses: only the voting is under test
    SemanticMap map(camera, 1000.0, options);
    cv::Mat depth, mask;
    render_scene({{kTable, true}, {person, true}, {wall, false}, {back_wall, false}, {floor, false}}, camera, first_view, depth, mask);
    map.integrate(depth, mask, first_view);
    std::size_t removed = 0;
    for (const Pose& view : views) {
      render_scene({{kTable, true}, {wall, false}, {back_wall, false}, {floor, false}}, camera, view, depth, mask);
      removed += map.integrate(depth, mask, view).contradicted_removed;
    }
    std::size_t on_person = 0, on_table = 0;
    for (const auto& p : map.points()) {
      on_person += person.surface_distance(p.cast<double>()) < 0.01;
      on_table += kTable.surface_distance(p.cast<double>()) < 0.01;
    }
    EXPECT_GT(on_table, 3000u);
    if (evidence) {
      EXPECT_EQ(on_person, 0u);
      EXPECT_GT(removed, 100u);
    } else {
      EXPECT_GT(on_person, 300u);
      EXPECT_EQ(removed, 0u);
    }
  }
}

// An 8 mm offset along a plane's normal is corrected (the residual falls to the
// noise); a 0.4 mm one, within the noise, lowers the residual by less than the
// required 10% and the SLAM pose is kept, like the slides along a table top that
// buy a percent or two.
TEST(SemanticMap, IcpCorrectionsMustLowerTheResidual) {
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  // A fresh sample of the plane each time: nothing but the plane itself to align.
  const auto plane = [&](const Eigen::Vector3f& offset) {
    Points points;
    for (int i = 0; i < 120; ++i) {
      for (int j = 0; j < 60; ++j) {
        points.push_back(offset + Eigen::Vector3f(0.01f * static_cast<float>(i) + noise(rng),
                                                  0.01f * static_cast<float>(j) + noise(rng), noise(rng)));
      }
    }
    return points;
  };
  const Pose above = testing::look_at({0.6, 0.3, 1.5}, {0.6, 0.3, 0.0}, Eigen::Vector3d::UnitY());
  for (const auto& [offset, corrected] : {std::pair{Eigen::Vector3f(0.0f, 0.0f, 0.008f), true},
                                          std::pair{Eigen::Vector3f(0.0f, 0.0f, 0.0004f), false}}) {
    SemanticMap map(testing::vga_camera(), 1000.0);
    map.integrate_points(plane(Eigen::Vector3f::Zero()), above);
    const KeyframeUpdate update = map.integrate_points(plane(offset), above);
    ASSERT_GT(update.icp.iterations, 0);
    EXPECT_EQ(update.icp_applied, corrected) << offset.transpose();
    if (corrected) {
      EXPECT_NEAR(update.correction.translation().z(), -0.008, 0.002);
      EXPECT_LT(update.icp.rmse, 0.5 * update.icp.initial_rmse);
    }
  }
}

// A 20 x 20 cm patch of floor 0.9 m below the table top, dense enough to pass the
// outlier removal: a mistake of one keyframe's mask. It is its own object, left out of
// table_points() but kept in the map.
TEST(SemanticMap, TablePointsLeaveOutObjectsDetachedFromTheTable) {
  Points points;
  for (int i = 0; i < 150; ++i) {
    for (int j = 0; j < 80; ++j) points.emplace_back(0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.9f);
  }
  for (int i = 0; i < 20; ++i) {  // about 4% of the table's voxels
    for (int j = 0; j < 20; ++j) points.emplace_back(1.7f + 0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0.0f);
  }
  const Pose above = testing::look_at({1.0, 0.4, 3.0}, {1.0, 0.4, 0.0}, Eigen::Vector3d::UnitY());
  const auto on_floor = [](const Points& cloud) {
    return static_cast<std::size_t>(std::count_if(cloud.begin(), cloud.end(), [](const Eigen::Vector3f& p) { return p.z() < 0.5f; }));
  };
  SemanticMap map(testing::vga_camera(), 1000.0);
  map.integrate_points(points, above);
  EXPECT_GT(on_floor(map.points()), 100u);  // the outlier removal keeps the dense patch
  const Points table = map.table_points();
  EXPECT_EQ(on_floor(table), 0u);
  EXPECT_EQ(table.size(), map.size() - on_floor(map.points()));

  SemanticMapOptions keep_all;
  keep_all.objects.min_fraction = 0.0;
  keep_all.objects.far_min_fraction = 0.0;
  SemanticMap unfiltered(testing::vga_camera(), 1000.0, keep_all);
  unfiltered.integrate_points(points, above);
  EXPECT_EQ(unfiltered.table_points().size(), unfiltered.size());
}

// Points on the plane z = 0 at spacing over [x0, x1) x [y0, y1).
Points floor_patch(float x0, float x1, float y0, float y1, float spacing) {
  Points points;
  for (float x = x0; x < x1 - 1e-6f; x += spacing) {
    for (float y = y0; y < y1 - 1e-6f; y += spacing) points.emplace_back(x + 0.003f, y + 0.003f, 0.0f);
  }
  return points;
}

TEST(SemanticMap, LateOutliersAreHiddenNotErodedAndStillVotedOn) {
  // The first keyframe sees a patch at the voxel spacing and beside it a strip sampled
  // sparser (a face seen far away or obliquely); each later one sees the patch again and
  // a new patch further along, which no keyframe sees again. Deleting the voxels that
  // fail the tightening threshold ate the strip and every patch's outer rows.
  SemanticMapOptions options;
  options.use_icp = false;
  options.outlier_corner_floor = false;  // the paper's statistic alone, as the reference's
  SemanticMap map(testing::vga_camera(), 1000.0, options);
  const Pose above = testing::look_at({0.0, 0.25, 3.0}, {0.0, 0.25, 0.0}, Eigen::Vector3d::UnitY());
  VoxelAccumulator everything(options.voxel_grid);
  KeyframeUpdate last;
  for (int keyframe = 0; keyframe < 8; ++keyframe) {
    Points points = floor_patch(0.0f, 0.5f, 0.0f, 0.5f, 0.01f);
    const Points extra = keyframe == 0 ? floor_patch(0.5f, 0.8f, 0.0f, 0.5f, 0.014f)
                                       : floor_patch(-0.5f * static_cast<float>(keyframe), -0.5f * static_cast<float>(keyframe - 1), 0.0f, 0.5f, 0.01f);
    points.insert(points.end(), extra.begin(), extra.end());
    everything.add(points);
    last = map.integrate_points(points, above);
  }
  // The reference: one removal over every voxel any keyframe made.
  const Points all = everything.centroids();
  const OutlierRemovalResult once = statistical_outliers(all);
  const auto in_strip = [](const Eigen::Vector3f& p) { return p.x() > 0.5f; };
  std::size_t strip_once = 0;
  for (std::size_t i = 0; i < all.size(); ++i) strip_once += once.inlier[i] && in_strip(all[i]);
  ASSERT_GT(strip_once, 300u);
  const auto strip = static_cast<std::size_t>(std::count_if(map.points().begin(), map.points().end(), in_strip));
  // Less than the reference by the strip's outer voxels, which failed on arrival.
  EXPECT_GT(strip, strip_once * 7 / 10);
  EXPECT_GT(static_cast<double>(map.size()), 0.97 * static_cast<double>(once.num_inliers));
  EXPECT_LE(map.size(), once.num_inliers);

  // Hidden or not, the voxels a keyframe's view contradicts leave the map: a view of the
  // whole floor with no table in its mask votes every one of them out.
  ASSERT_GT(last.outliers_hidden, 0u);
  const Box floor{{-4.0, -1.0, -0.05}, {1.5, 1.5, 0.0}};
  const Pose high = testing::look_at({-1.35, 0.25, 7.0}, {-1.35, 0.25, 0.0}, Eigen::Vector3d::UnitY());
  cv::Mat depth, mask;
  render_box(floor, testing::vga_camera(), high, depth, mask);
  const std::size_t voxels = map.size() + last.outliers_hidden;
  const KeyframeUpdate contradicted = map.integrate(depth, cv::Mat::zeros(depth.size(), CV_8UC1), high);
  EXPECT_EQ(contradicted.contradicted_removed, voxels);
  EXPECT_EQ(map.size(), 0u);
  EXPECT_EQ(contradicted.outliers_hidden, 0u);
}

// A clean square patch at the voxel spacing: mean + 3 sigma of so clean a cloud lies
// below its own corners' d_i (in the camera maps, denser elsewhere, below their edges'
// too), so the paper's statistic alone cuts the patch's corners on arrival; the corner
// floor keeps all of it. Points far off the patch still go.
TEST(SemanticMap, CornerFloorKeepsACleanSurfacesOutline) {
  const Points patch = floor_patch(0.0f, 0.6f, 0.0f, 0.6f, 0.01f);
  Points with_far = patch;
  for (int i = 0; i < 5; ++i) with_far.emplace_back(1.5f + 0.3f * static_cast<float>(i), 0.3f, 0.0f);
  const Pose above = testing::look_at({0.3, 0.3, 3.0}, {0.3, 0.3, 0.0}, Eigen::Vector3d::UnitY());
  const auto kept = [&](const Points& points, bool corner_floor) {
    SemanticMapOptions options;
    options.use_icp = false;
    options.outlier_corner_floor = corner_floor;
    SemanticMap map(testing::vga_camera(), 1000.0, options);
    map.integrate_points(points, above);
    std::size_t far = 0;
    for (const Eigen::Vector3f& p : map.points()) far += p.x() > 0.61f;
    EXPECT_EQ(far, 0u) << corner_floor;
    return map.size();
  };
  EXPECT_LT(kept(patch, false), patch.size() - 40);  // 48 voxels at the corners
  EXPECT_EQ(kept(patch, true), patch.size());
  EXPECT_EQ(kept(with_far, true), patch.size());
}

TEST(SemanticMap, ValidatesOptions) {
  SemanticMapOptions options;
  options.normal_k = 200;
  EXPECT_THROW(SemanticMap(testing::vga_camera(), 1000.0, options), ConfigError);
  options = {};
  options.back_projection.pixel_stride = 0;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.icp_min_rmse_reduction = 1.0;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.objects.min_fraction = 1.5;
  EXPECT_THROW(options.validate(), ConfigError);
  options = {};
  options.objects.far_gap = 0.0;
  EXPECT_THROW(options.validate(), ConfigError);
}

}  // namespace
}  // namespace orslam::recon
