#include "recon/kdtree.h"

#include <nanoflann.hpp>

namespace orslam::recon {
namespace {
struct PointsAdaptor {
  const Points& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][static_cast<int>(dim)]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>, PointsAdaptor, 3,
                                                 std::uint32_t>;
}  // namespace

// Leaves of 24 points: a third faster to build than nanoflann's default 10 on the maps'
// 40k voxels (rebuilt every keyframe), with 1-NN and k = 102 queries as fast or faster.
constexpr std::size_t kLeafSize = 24;

struct KdTree::Impl {
  explicit Impl(const Points& points)
      : adaptor{points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    tree.buildIndex();
  }
  PointsAdaptor adaptor;
  Tree tree;
};

KdTree::KdTree(const Points& points) : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;

bool KdTree::nearest(const Eigen::Vector3f& query, std::uint32_t& index, float& squared_distance) const {
  if (impl_->adaptor.points.empty()) return false;
  return knn(query, 1, &index, &squared_distance) == 1;
}

std::size_t KdTree::knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* indices,
                        float* squared_distances) const {
  if (impl_->adaptor.points.empty() || k == 0) return 0;
  nanoflann::KNNResultSet<float, std::uint32_t, std::size_t> result(k);
  result.init(indices, squared_distances);
  impl_->tree.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return result.size();
}

std::size_t KdTree::size() const { return impl_->adaptor.points.size(); }

}  // namespace orslam::recon
