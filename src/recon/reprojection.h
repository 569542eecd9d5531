#pragma once
// Reprojection of a cloud into a camera image as a mask (the paper's refined
// segmentation): every point is drawn as a disc sized by its depth (a point stands
// for a point_spacing-wide patch: radius = f * spacing / 2 / z pixels) into a
// z-buffer; points hidden behind the frame's measured depth (something closer in
// front, e.g. a person) are dropped; small holes are closed morphologically.
#include <optional>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "recon/point_cloud.h"

namespace orslam::recon {

struct ReprojectionOptions {
  double point_spacing = 0.01;        // metres between cloud points (the voxel size)
  double min_splat_radius = 0.5;      // pixels
  double max_splat_radius = 12.0;     // pixels
  double occlusion_tolerance = 0.03;  // metres: measured depth this much closer hides the point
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
// pixels without a reading (0) never occlude.
Reprojection reproject(const Points& points_world, const PinholeCamera& camera, const Pose& cam_from_world,
                       const ReprojectionOptions& options = {}, const cv::Mat& depth = cv::Mat(),
                       double depth_scale = 1000.0);

}  // namespace orslam::recon
