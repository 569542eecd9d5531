#pragma once
// Which sides of the table's box the cameras have seen end. A box fitted to what the
// cameras saw ends where the cloud ends, which early in a run (the far half hidden by
// the patient, out of view, or missed by the network) lies 0.2-0.4 m short of the
// table, with nothing in the box to tell. So, per side of the top, a row of points
// `beyond` past it in the top's plane is looked at in the fusion's views: a side is seen
// when a view's depth there reads farther than the point (the ray passes the top's
// height beyond the side and meets the floor or a drape below: free space), for at
// least min_seen_fraction of its points. A depth reading at the point's depth (table
// the cloud lacks) or nearer (a person, the patient) is no sight of the side's end.
#include <array>
#include <span>

#include <opencv2/core.hpp>

#include "fusion/table_geometry.h"
#include "geometry/camera.h"
#include "geometry/se3.h"

namespace orslam::fusion {

struct TableSideOptions {
  double beyond = 0.08;            // metres past the side, in the top's plane
  double spacing = 0.05;           // metres between the points along a side
  double corner_margin = 0.10;     // metres at each end of a side left out (rounded corners, drape folds)
  double depth_margin = 0.05;      // metres: a reading at least this much farther sees past the point
  double min_seen_fraction = 0.5;  // of a side's points, each seen past in some view
  // The table's box as a run that saw all of it measured (metres; 0: not known), for
  // extend_to_known_size.
  double known_length = 0.0, known_width = 0.0;
  void validate() const;
};

// A depth image and where its camera was in the frame of the table's geometry.
struct DepthView {
  PinholeCamera camera;
  Pose cam_from_base = Pose::Identity();
  cv::Mat depth;  // CV_16UC1 (depth_scale units per metre) or CV_32FC1 metres; 0 = no reading
  double depth_scale = 1000.0;
};

// Sides in the order of TableGeometry::sides_seen: +x, -x, +y, -y of base_from_table.
std::array<bool, 4> seen_table_sides(const TableGeometry& table, std::span<const DepthView> views,
                                     const TableSideOptions& options = {});

// With the table's size known: a box shorter than it along an axis, whose side that way
// the cameras saw end and whose opposite side they did not, grows on the unseen side to
// the known size, the seen side held (the first seconds' tables, 0.2-1.3 m short where
// the patient or the view's edge hides the table). Needs table.sides_seen; sets
// table.sides_extended.
void extend_to_known_size(TableGeometry& table, const TableSideOptions& options);

}  // namespace orslam::fusion
