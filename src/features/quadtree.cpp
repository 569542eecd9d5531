#include "features/quadtree.h"

#include <algorithm>
#include <cmath>
#include <list>

namespace orslam::features {
namespace {

struct Node {
  float x0, x1, y0, y1;
  std::vector<const cv::KeyPoint*> points;
  // Under a pixel a side, its points are one corner: splitting coincident points made
  // one child like its parent, forever.
  bool leaf() const { return points.size() <= 1 || (x1 - x0 < 1.0f && y1 - y0 < 1.0f); }
};

// Splits into up to four non-empty children.
void split(const Node& node, std::vector<Node>& children) {
  const float xm = 0.5f * (node.x0 + node.x1), ym = 0.5f * (node.y0 + node.y1);
  Node quads[4] = {{node.x0, xm, node.y0, ym, {}}, {xm, node.x1, node.y0, ym, {}},
                   {node.x0, xm, ym, node.y1, {}}, {xm, node.x1, ym, node.y1, {}}};
  for (const cv::KeyPoint* kp : node.points) {
    const int qi = (kp->pt.x < xm ? 0 : 1) + (kp->pt.y < ym ? 0 : 2);
    quads[qi].points.push_back(kp);
  }
  for (auto& q : quads) {
    if (!q.points.empty()) children.push_back(std::move(q));
  }
}

}  // namespace

std::vector<cv::KeyPoint> distribute_quadtree(const std::vector<cv::KeyPoint>& keypoints, float min_x, float max_x,
                                              float min_y, float max_y, int wanted) {
  if (keypoints.empty() || wanted <= 0) return {};
  // Initial square-ish nodes along the longer side.
  const float width = max_x - min_x, height = max_y - min_y;
  const int initial = std::max(1, static_cast<int>(std::lround(width / std::max(height, 1.0f))));
  const float step = width / static_cast<float>(initial);
  std::vector<Node> nodes;
  for (int i = 0; i < initial; ++i) {
    nodes.push_back({min_x + step * static_cast<float>(i), min_x + step * static_cast<float>(i + 1), min_y, max_y, {}});
  }
  for (const auto& kp : keypoints) {
    const int ni = std::clamp(static_cast<int>((kp.pt.x - min_x) / step), 0, initial - 1);
    nodes[static_cast<std::size_t>(ni)].points.push_back(&kp);
  }
  std::erase_if(nodes, [](const Node& n) { return n.points.empty(); });

  while (static_cast<int>(nodes.size()) < wanted) {
    std::vector<std::size_t> splittable;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!nodes[i].leaf()) splittable.push_back(i);
    }
    if (splittable.empty()) break;
    // Near the target split the most populated nodes first and stop on reaching it.
    std::stable_sort(splittable.begin(), splittable.end(),
                     [&](std::size_t a, std::size_t b) { return nodes[a].points.size() > nodes[b].points.size(); });
    std::vector<Node> next;
    std::vector<char> done(nodes.size(), 0);
    int count = static_cast<int>(nodes.size());
    for (std::size_t i : splittable) {
      if (count >= wanted) break;
      const std::size_t before = next.size();
      split(nodes[i], next);
      count += static_cast<int>(next.size() - before) - 1;
      done[i] = 1;
    }
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!done[i]) next.push_back(std::move(nodes[i]));
    }
    nodes = std::move(next);
  }

  std::vector<cv::KeyPoint> result;
  result.reserve(nodes.size());
  for (const auto& node : nodes) {
    const cv::KeyPoint* best = node.points.front();
    for (const cv::KeyPoint* kp : node.points) {
      if (kp->response > best->response) best = kp;
    }
    result.push_back(*best);
  }
  if (static_cast<int>(result.size()) > wanted) {
    std::stable_sort(result.begin(), result.end(),
                     [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    result.resize(static_cast<std::size_t>(wanted));
  }
  return result;
}

}  // namespace orslam::features
