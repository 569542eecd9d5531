#pragma once
// Even spatial distribution of keypoints (ORB-SLAM's DistributeOctTree): split the
// region into quadrants until there are as many non-empty nodes as wanted features,
// then keep the strongest keypoint of each node.
#include <vector>

#include <opencv2/core.hpp>

namespace orslam::features {

// Keypoints inside [min_x, max_x) x [min_y, max_y); returns at most `wanted` of them
// (fewer when there are fewer nodes to split).
std::vector<cv::KeyPoint> distribute_quadtree(const std::vector<cv::KeyPoint>& keypoints, float min_x, float max_x,
                                              float min_y, float max_y, int wanted);

}  // namespace orslam::features
