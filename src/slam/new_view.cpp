#include "slam/new_view.h"

namespace orslam::slam {

double new_view_fraction(const cv::Mat& depth, const Pose& cam_from_world, const Pose& keyframe_cam_from_world,
                         const FrameGeometry& g) {
  constexpr int kStep = 8;
  const Pose keyframe_from_frame = keyframe_cam_from_world * cam_from_world.inverse();
  int with_depth = 0, outside = 0;
  for (int v = kStep / 2; v < depth.rows; v += kStep) {
    const auto* row = depth.ptr<std::uint16_t>(v);
    for (int u = kStep / 2; u < depth.cols; u += kStep) {
      if (row[u] == 0) continue;
      ++with_depth;
      const Eigen::Vector3d p = keyframe_from_frame * g.camera.back_project({u, v}, row[u] / g.depth_scale);
      if (p.z() <= 0 || !g.in_bounds(g.camera.project_ideal(p))) ++outside;
    }
  }
  return with_depth > 0 ? static_cast<double>(outside) / with_depth : 0.0;
}

}  // namespace orslam::slam
