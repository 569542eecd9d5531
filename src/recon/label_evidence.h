#pragma once
// Per-voxel label evidence from the keyframes' views (our addition to the paper's
// Algorithm 1, in the spirit of SemanticFusion's label fusion). A single
// keyframe's mask carries the network's mistakes into the map: a person who
// walks past the table, a patch of floor or wall. Every keyframe therefore
// re-checks the voxels already in the map where it can see them:
//   measured depth ~ voxel depth, pixel on the mask       -> a table vote;
//   measured depth ~ voxel depth, no mask in the neighbourhood -> a vote against;
//   measured depth clearly behind the voxel (seen through) -> a vote against;
//   measured depth clearly in front (occluded), no reading -> no vote.
// A voxel with at least as many votes against as for it leaves the map; a later
// keyframe that sees table there creates it again. Views at a grazing angle to the
// voxel's surface do not vote: there the sensor's depth and the network's labels are
// least reliable, and one pixel spans centimetres of depth. With weight_by_view_angle
// a vote counts |cos| of that angle (a pixel's footprint on the surface grows as
// 1/|cos|, as in the angle weights of range-image fusion): a camera that sees the
// table top from above outvotes one that sees it obliquely from the side. The
// fusion uses it, where the other cameras' keyframes vote on top of one full vote
// for each voxel (it survived its own camera's votes; a lighter prior, measured, kept
// less of the table). A camera's own map does not: there the keyframe that creates a
// voxel casts a full vote, and weighted votes against would keep its mistakes longer.
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/se3.h"
#include "recon/point_cloud.h"

namespace orslam::recon {

struct LabelEvidenceOptions {
  bool enabled = true;
  // Depth agreement |measured - z| <= tolerance + quadratic * z^2 (metres): about
  // three sigma of a structured-light sensor's depth noise plus a voxel.
  double depth_tolerance = 0.02;
  double depth_tolerance_quadratic = 0.004;
  int mask_margin = 1;  // pixels: a vote against needs no mask pixel within this distance
  double min_view_cos = 0.3;  // |cos| of the angle between the view ray and the voxel's normal
  bool weight_by_view_angle = false;  // a vote counts |cos| of that angle (see above)
  void validate() const;
};

struct LabelVotes {
  float table = 1.0f;  // a voxel is created by one keyframe's table pixels
  float other = 0.0f;
  bool contradicted() const { return other >= table; }
};

// Per voxel: 1 unless its votes contradict it (the flags select() keeps).
std::vector<std::uint8_t> uncontradicted(std::span<const LabelVotes> votes);

// Adds one keyframe's votes to votes[i] for every points_world[i] it sees.
// depth: CV_16UC1 (depth_scale units) or CV_32FC1 metres; mask: CV_8UC1, non-zero = class.
// normals_world: one unit normal per point (empty: every angle votes).
// only: when given, one flag per point; the view votes only on points whose flag is non-zero.
void add_label_votes(const Points& points_world, const Normals& normals_world, const PinholeCamera& camera,
                     const Pose& cam_from_world, const cv::Mat& depth, double depth_scale, const cv::Mat& mask,
                     const LabelEvidenceOptions& options, std::span<LabelVotes> votes,
                     const std::vector<std::uint8_t>* only = nullptr);

}  // namespace orslam::recon
