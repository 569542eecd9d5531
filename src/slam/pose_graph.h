#pragma once
// Pose-graph optimization with Ceres (loop correction over the essential graph:
// spanning tree, loop edges and strong covisibility edges). RGB-D fixes the scale,
// so the graph is SE(3) (ORB-SLAM2's Sim(3) graph with scale 1).
#include <vector>

#include "geometry/se3.h"

namespace orslam::slam {

struct PoseGraphEdge {
  int from = 0;
  int to = 0;
  Pose from_from_to = Pose::Identity();  // measured relative pose
  double weight = 1.0;
};

struct PoseGraphOptions {
  int iterations = 20;
};

// Optimizes world_from_cam of the nodes not fixed; returns the final cost.
double optimize_pose_graph(std::vector<Pose>& world_from_cam, const std::vector<char>& fixed,
                           const std::vector<PoseGraphEdge>& edges, const PoseGraphOptions& options = {});

}  // namespace orslam::slam
