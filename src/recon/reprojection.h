#pragma once
// Reprojection of a cloud into a camera image as a mask (the paper's refined
// segmentation): every point is drawn as a disc sized by its depth (a point stands
// for a point_spacing-wide patch: radius = f * spacing / 2 / z pixels) into a
// z-buffer. With the frame's depth, each point is first checked at its own pixel:
// a reading closer than the point means something in front (a person), a farther
// one that the camera sees through the cloud there (a point off the true surface);
// both drop the point. The splat's other pixels take a wider test (splat_depth_gap):
// the point's tolerance would cut surfaces seen at a grazing angle, where a splat's one
// depth differs from its pixels' readings, but a reading far from it is the floor past
// the table's edge or a person's outline in front. Points at pixels without a reading
// fill the sensor's holes, but only next to points the depth confirmed: a large
// region without readings is usually something too close for the sensor. Small
// holes of the mask are closed morphologically.
#include <optional>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "recon/point_cloud.h"

namespace orslam::recon {

struct ReprojectionOptions {
  double point_spacing = 0.01;        // metres between cloud points (the voxel size)
  double min_splat_radius = 0.5;      // pixels
  double max_splat_radius = 12.0;     // pixels
  // Depth agreement |measured - z| <= tolerance + quadratic * z^2 (metres): about
  // three sigma of a structured-light sensor's depth noise plus a voxel.
  double occlusion_tolerance = 0.02;
  double occlusion_tolerance_quadratic = 0.004;
  bool reject_seen_through = true;  // false: only closer readings hide the cloud
  // A splat's pixel whose reading lies more than this in front of its point (metres), or
  // behind it (with reject_seen_through), shows something else: a person's outline in
  // front, the floor past the table's edge. 0: splats cover their discs whatever the depth
  // there. Wider than the point's own test, so that a surface seen at a grazing angle,
  // whose depth changes across a splat, keeps its pixels.
  double splat_depth_gap = 0.1;
  int hole_fill_radius = 4;          // pixels: unmeasured points kept this close to confirmed ones
  int closing_radius = 2;             // pixels (0: no closing)
  std::uint8_t label = 255;           // mask value of covered pixels
  double min_depth = 0.05;            // metres: nearer points are not drawn
  void validate() const;
};

struct Reprojection {
  cv::Mat mask;   // CV_8UC1: label where the cloud is visible, 0 elsewhere
  cv::Mat depth;  // CV_32FC1: z-buffer of the cloud in metres, 0 where empty
};

// depth (optional): the frame's CV_16UC1 depth (depth_scale units) or CV_32FC1 metres;
// without it every point in view is drawn.
Reprojection reproject(const Points& points_world, const PinholeCamera& camera, const Pose& cam_from_world,
                       const ReprojectionOptions& options = {}, const cv::Mat& depth = cv::Mat(),
                       double depth_scale = 1000.0);
// The same mask without the z-buffer (the pipeline's masks): 40% faster.
cv::Mat reproject_mask(const Points& points_world, const PinholeCamera& camera, const Pose& cam_from_world,
                       const ReprojectionOptions& options = {}, const cv::Mat& depth = cv::Mat(),
                       double depth_scale = 1000.0);

}  // namespace orslam::recon
