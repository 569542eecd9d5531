#include "recon/semantic_map.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "recon/knn_grid.h"
#include "recon/normals.h"
#include "recon/objects.h"

namespace orslam::recon {
namespace {
constexpr int kRefreshRegion = 16;  // voxels: the side of the regions refreshed together
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
}  // namespace

void SemanticMapOptions::validate() const {
  back_projection.validate();
  voxel_grid.validate();
  outlier_removal.validate();
  icp.validate();
  label_evidence.validate();
  if (normal_k < 2 || normal_k > outlier_removal.k) {
    throw ConfigError(fmt::format("normal_k = {} must lie in [2, outlier_removal.k = {}]", normal_k, outlier_removal.k));
  }
  if (!(outlier_statistic_tolerance >= 0.0)) throw ConfigError("outlier_statistic_tolerance must be non-negative");
  if (!(outlier_margin_fraction >= 0.0 && outlier_margin_fraction < 1.0)) {
    throw ConfigError(fmt::format("outlier_margin_fraction = {} must lie in [0, 1)", outlier_margin_fraction));
  }
  if (outlier_refresh_interval < 1) {
    throw ConfigError(fmt::format("outlier_refresh_interval = {} must be at least 1", outlier_refresh_interval));
  }
  if (!(icp_min_rmse_reduction >= 0.0 && icp_min_rmse_reduction < 1.0)) {
    throw ConfigError(fmt::format("icp_min_rmse_reduction = {} must lie in [0, 1)", icp_min_rmse_reduction));
  }
  objects.validate("semantic_map");
  if (icp_source_normal_k < 2) throw ConfigError(fmt::format("icp_source_normal_k = {} must be at least 2", icp_source_normal_k));
  if (icp_source_normal_step < 1) throw ConfigError(fmt::format("icp_source_normal_step = {} must be at least 1", icp_source_normal_step));
  if (!(icp_source_normal_max_jump > 0.0)) throw ConfigError("icp_source_normal_max_jump must be positive");
  if (icp_max_source_points < 1) throw ConfigError("icp_max_source_points must be at least 1");
  icp_acceptance.validate("semantic_map");
}

SemanticMap::SemanticMap(const PinholeCamera& camera, double depth_scale, const SemanticMapOptions& options)
    : options_(options), projector_(camera, depth_scale), frame_(options.voxel_grid), map_(options.voxel_grid) {
  options_.validate();
}

void SemanticMap::clear() {
  map_.clear();
  points_.clear();
  normals_.clear();
  keep_.clear();
  inlier_points_.clear();
  inlier_normals_.clear();
  icp_target_.clear();
  icp_target_normals_.clear();
  mean_distance_.clear();
  reach_distance_.clear();
  reference_.clear();
  drift_.clear();
  votes_.clear();
  changes_.clear();
  change_radius_ = 0.0f;
  typical_reach_ = 0.0f;
  outlier_threshold_ = 0.0f;
  keyframes_integrated_ = 0;
}

const std::vector<std::uint8_t>& SemanticMap::dirty_voxels(const Points& merged, std::size_t old_size) {
  std::vector<std::uint8_t>& dirty = dirty_;
  dirty.assign(merged.size(), 0);
  for (std::size_t j = old_size; j < merged.size(); ++j) dirty[j] = 1;
  if (!options_.incremental_outlier_removal || change_radius_ <= 0.0f) {
    std::fill(dirty.begin(), dirty.end(), 1);
    changes_.clear();
    return dirty;
  }
  // Creations and removals change the neighbourhoods they fall in: a new voxel at
  // distance d < reach_i replaces a neighbour no nearer than d, changing d_i by at most
  // (reach_i - d) / k; a removed one at d lets the (k+1)-th in, at most (reach_i - d) / k
  // as well (reach_i: the (k+1)-th distance). They are bucketed in cells of size R,
  // and a voxel reads the 3x3x3 cells around its own, which hold every change within R
  // (the 5x5x5 cells, within 2R, when its reach exceeds R).
  const float k = static_cast<float>(options_.outlier_removal.k);
  const float inverse = 1.0f / change_radius_;
  const auto cell_of = [&](const Eigen::Vector3f& p) { return voxel_coordinates(p, inverse); };
  Points created_or_removed = std::move(changes_);
  changes_.clear();
  const std::size_t removals = created_or_removed.size();  // the removals first, then the creations
  for (std::size_t j = old_size; j < merged.size(); ++j) created_or_removed.push_back(merged[j]);
  VoxelIndex change_cells(created_or_removed.size() + 16);
  std::vector<std::vector<std::uint32_t>> cell_members;
  for (std::size_t q = 0; q < created_or_removed.size(); ++q) {
    const auto next = static_cast<std::uint32_t>(cell_members.size());
    const std::uint32_t id = change_cells.insert(pack_voxel(cell_of(created_or_removed[q])), next);
    if (id == next) cell_members.emplace_back();
    cell_members[id].push_back(static_cast<std::uint32_t>(q));
  }
  // Recomputed: a voxel whose own move plus the bound above exceeds the tolerance (or,
  // when larger, margin_fraction of how far d_i lies below the threshold: far below it,
  // a small error changes nothing), one that may lie above the last threshold (its
  // classification must be exact), and every voxel of the regions whose turn it is
  // to be refreshed: the neighbours' small moves (re-observed centroids drift a little
  // every keyframe) are left to the refresh, not tracked one by one.
  const auto tolerance = static_cast<float>(options_.outlier_statistic_tolerance);
  const auto interval = static_cast<std::size_t>(options_.outlier_refresh_interval);
  const auto margin_fraction = static_cast<float>(options_.outlier_margin_fraction);
  const std::size_t turn = keyframes_integrated_ % interval;
  // Regions of kRefreshRegion voxels a side take turns, one in refresh_interval each
  // keyframe (by a hash of the region). The voxels refreshed together share their kNN
  // cells, whose candidates cost as much to gather as a few searches: taking every
  // refresh_interval-th voxel by index, spread over all cells, cost twice as much per voxel.
  const float region_inverse = 1.0f / (static_cast<float>(kRefreshRegion) * static_cast<float>(options_.voxel_grid.voxel_size));
  const auto refresh_turn = [&](const Eigen::Vector3f& p) {
    const VoxelKey region = pack_voxel(voxel_coordinates(p, region_inverse));
    return ((region * 0x9E3779B97F4A7C15ull) >> 40) % interval == turn;
  };
  // Per occupied cell of the voxels to check, once: the changes in the block of cells
  // around it, as coordinate arrays the bound's loop reads in order. A voxel whose reach
  // is at most R reads the 3x3x3 block, one whose reach is at most 2R (edges of the
  // surface) the 5x5x5 block, which holds every change within 2R; farther reaches are
  // recomputed.
  struct Block {
    std::vector<float> x, y, z;  // the removals first
    std::size_t removals = 0;
  };
  std::vector<Block> blocks;
  Block creations;  // scratch: a block's creations, gathered while its removals go first
  VoxelIndex block_index(merged.size() / 8 + 16), wide_block_index(merged.size() / 64 + 16);
  std::vector<std::uint32_t>& block_of = block_of_;
  block_of.assign(old_size, VoxelIndex::kNone);
  for (std::size_t j = 0; j < old_size; ++j) {
    if (reach_distance_[j] > 2.0f * change_radius_ || refresh_turn(merged[j])) {
      dirty[j] = 1;
      continue;
    }
    const int side = reach_distance_[j] > change_radius_ ? 2 : 1;
    const Eigen::Vector3i home = cell_of(merged[j]);
    const auto next = static_cast<std::uint32_t>(blocks.size());
    block_of[j] = (side == 2 ? wide_block_index : block_index).insert(pack_voxel(home), next);
    if (block_of[j] != next) continue;
    Block& block = blocks.emplace_back();
    creations.x.clear();
    creations.y.clear();
    creations.z.clear();
    for (int dx = -side; dx <= side; ++dx) {
      for (int dy = -side; dy <= side; ++dy) {
        for (int dz = -side; dz <= side; ++dz) {
          const std::uint32_t c = change_cells.find(pack_voxel(home + Eigen::Vector3i(dx, dy, dz)));
          if (c == VoxelIndex::kNone) continue;
          for (std::uint32_t q : cell_members[c]) {
            Block& to = q < removals ? block : creations;
            to.x.push_back(created_or_removed[q].x());
            to.y.push_back(created_or_removed[q].y());
            to.z.push_back(created_or_removed[q].z());
          }
        }
      }
    }
    block.removals = block.x.size();
    block.x.insert(block.x.end(), creations.x.begin(), creations.x.end());
    block.y.insert(block.y.end(), creations.y.begin(), creations.y.end());
    block.z.insert(block.z.end(), creations.z.begin(), creations.z.end());
  }
  // `allowed` folds the two conditions above into one limit on the bound. The bound only
  // grows over the changes, so the scan ends at the chunk that makes the voxel dirty.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, old_size, 512), [&](const tbb::blocked_range<std::size_t>& range) {
    constexpr std::size_t kChunk = 32;
    std::array<float, kChunk> excess{};
    for (std::size_t j = range.begin(); j != range.end(); ++j) {
      if (block_of[j] == VoxelIndex::kNone) continue;
      const Block& block = blocks[block_of[j]];
      const float margin = outlier_threshold_ - mean_distance_[j];  // how far d_i must move to flip
      const float allowed = std::min(std::max(tolerance, margin_fraction * margin), std::max(0.0f, margin - tolerance));
      const float own_move = (merged[j] - reference_[j]).norm();
      const float px = merged[j].x(), py = merged[j].y(), pz = merged[j].z(), reach = reach_distance_[j];
      float drift = drift_[j];
      bool too_far = own_move + drift > allowed;
      // A removal within reach makes the voxel dirty: it lets the (k+1)-th in, after which
      // reach_i, the bound's basis, is no longer the (k+1)-th distance (a second removal
      // would let in one from beyond it).
      for (std::size_t q = 0; q < block.removals && !too_far; ++q) {
        const float ex = block.x[q] - px, ey = block.y[q] - py, ez = block.z[q] - pz;
        too_far = ex * ex + ey * ey + ez * ez < reach * reach;
      }
      for (std::size_t from = block.removals; from < block.x.size() && !too_far; from += kChunk) {
        const std::size_t count = std::min(kChunk, block.x.size() - from);
        for (std::size_t q = 0; q < count; ++q) {
          const float ex = block.x[from + q] - px, ey = block.y[from + q] - py, ez = block.z[from + q] - pz;
          excess[q] = std::max(0.0f, reach - std::sqrt(ex * ex + ey * ey + ez * ez));
        }
        float sum = 0.0f;
        for (std::size_t q = 0; q < count; ++q) sum += excess[q];
        drift += sum / k;
        too_far = own_move + drift > allowed;
      }
      drift_[j] = drift;
      dirty[j] = too_far;
    }
  });
  return dirty;
}

KeyframeUpdate SemanticMap::integrate(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam) {
  const auto start = Clock::now();
  KeyframeUpdate update;
  projector_.back_project(depth, mask, options_.back_projection, frame_points_);
  update.frame_points = frame_points_.size();
  // Pre-voxelization in the camera frame: one weighted point per voxel enters the map.
  frame_.clear();
  frame_.add(frame_points_);
  update.back_project_ms = ms_since(start);
  return integrate_voxels(world_from_cam, update, depth, mask);
}

KeyframeUpdate SemanticMap::integrate_points(const Points& points_world, const Pose& world_from_cam) {
  const auto start = Clock::now();
  KeyframeUpdate update;
  update.frame_points = points_world.size();
  frame_.clear();
  frame_.add(transform_points(world_from_cam.inverse(), points_world));
  update.back_project_ms = ms_since(start);
  return integrate_voxels(world_from_cam, update, cv::Mat(), cv::Mat());
}

Points SemanticMap::table_points() const {
  if (options_.objects.keeps_everything()) return inlier_points_;
  return select(inlier_points_, kept_objects(inlier_points_, options_.objects));
}

std::size_t SemanticMap::remove_contradicted(const cv::Mat& depth, const cv::Mat& mask, const Pose& world_from_cam) {
  add_label_votes(points_, normals_, projector_.camera(), world_from_cam.inverse(), depth, projector_.depth_scale(), mask,
                  options_.label_evidence, votes_);
  return keep_voxels(uncontradicted(votes_));
}

std::size_t SemanticMap::keep_voxels(const std::vector<std::uint8_t>& keep) {
  std::size_t removed = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (keep[i]) continue;
    ++removed;
    changes_.push_back(points_[i]);  // its neighbours' statistics change at the next keyframe
  }
  if (removed == 0) return 0;
  map_.keep(keep);
  keep_flagged(points_, keep);
  keep_flagged(normals_, keep);
  keep_flagged(mean_distance_, keep);
  keep_flagged(reach_distance_, keep);
  keep_flagged(reference_, keep);
  keep_flagged(drift_, keep);
  keep_flagged(votes_, keep);
  return removed;
}

KeyframeUpdate SemanticMap::integrate_voxels(const Pose& world_from_cam, KeyframeUpdate update, const cv::Mat& depth,
                                             const cv::Mat& mask) {
  const VoxelAccumulator& frame = frame_;
  const auto start = Clock::now();
  update.frame_voxels = frame.size();
  update.world_from_cam_refined = world_from_cam;
  const Points frame_cam = frame.centroids();
  Points frame_world = transform_points(world_from_cam, frame_cam);

  // ICP onto the camera's existing cloud corrects the SLAM pose's drift.
  const auto icp_start = Clock::now();
  if (options_.use_icp && points_.size() >= options_.icp_min_map_points && !frame_world.empty()) {
    const std::size_t stride = (frame_world.size() + options_.icp_max_source_points - 1) / options_.icp_max_source_points;
    Points source, source_cam;
    source.reserve(frame_world.size() / stride + 1);
    source_cam.reserve(frame_world.size() / stride + 1);
    for (std::size_t i = 0; i < frame_world.size(); i += stride) source.push_back(frame_world[i]), source_cam.push_back(frame_cam[i]);
    // From the keyframe's depth image when there is one: a k-NN fit on the sparse
    // source points took ~2 ms (threaded runs: the ICP step's median 5.65 -> 3.41 ms).
    const Normals source_normals =
        depth.empty() ? estimate_normals(source, {.k = options_.icp_source_normal_k, .viewpoint = std::nullopt})
                      : transform_normals(world_from_cam, projector_.image_normals(depth, mask, source_cam, options_.icp_source_normal_step,
                                                                                    static_cast<float>(options_.icp_source_normal_max_jump)));
    update.icp = icp_point_to_plane(source, icp_target_, icp_target_normals_, Pose::Identity(), options_.icp, source_normals);
    const Pose& correction = update.icp.target_from_source;
    update.icp_applied = options_.icp_acceptance.accepts(update.icp, source) &&
                         update.icp.rmse <= (1.0 - options_.icp_min_rmse_reduction) * update.icp.initial_rmse;
    if (update.icp_applied) {
      update.correction = correction;
      update.world_from_cam_refined = correction * world_from_cam;
      frame_world = transform_points(correction, frame_world);
    }
  }
  update.icp_ms = ms_since(icp_start);

  const auto evidence_start = Clock::now();
  if (options_.label_evidence.enabled && !depth.empty() && !points_.empty()) {
    update.contradicted_removed = remove_contradicted(depth, mask, update.world_from_cam_refined);
  }
  update.evidence_ms = ms_since(evidence_start);

  // Merge + voxel grid: the voxel hash adds each frame voxel with its raw-point weight.
  const auto merge_start = Clock::now();
  const std::size_t old_size = map_.size();
  for (std::size_t i = 0; i < frame_world.size(); ++i) map_.add(frame_world[i], frame.weight(i));
  // The merged cloud is also the next ICP's target (searched on a point grid built then:
  // a k-d tree's build took 5-8 ms of a core on 20-50k voxels).
  map_.centroids(icp_target_);
  const Points& merged = icp_target_;
  votes_.resize(merged.size());
  update.merge_ms = ms_since(merge_start);

  // Statistical outlier removal, recomputed where neighbourhoods changed; the same
  // neighbourhoods give the normals.
  const auto outlier_start = Clock::now();
  const std::vector<std::uint8_t>& dirty = dirty_voxels(merged, old_size);
  mean_distance_.resize(merged.size(), 0.0f);
  reach_distance_.resize(merged.size(), 0.0f);
  reference_.resize(merged.size());
  drift_.resize(merged.size(), 0.0f);
  normals_.resize(merged.size(), Eigen::Vector3f::UnitZ());
  const auto normal_k = static_cast<std::size_t>(options_.normal_k);
  // k + 1 neighbours: d_i over the nearest k, the (k+1)-th bounds the next changes (dirty_voxels).
  const auto summarise = [&](std::uint32_t i, const KnnSummary& neighbourhood) {
    reference_[i] = merged[i];
    drift_[i] = 0.0f;
    if (neighbourhood.count == 0) return;
    const float farthest = std::sqrt(neighbourhood.farthest_squared);
    // The k nearest: all but the farthest, unless the cloud has no more than k others.
    const bool extra = neighbourhood.count > static_cast<std::size_t>(options_.outlier_removal.k);
    const double sum = neighbourhood.distance_sum - (extra ? farthest : 0.0f);
    mean_distance_[i] = static_cast<float>(sum / static_cast<double>(neighbourhood.count - (extra ? 1 : 0)));
    reach_distance_[i] = farthest;
    // Without a (k+1)-th neighbour nothing bounds what a new voxel does to d_i (any
    // one enters the neighbourhood): an unbounded drift makes it dirty next time.
    if (!extra) drift_[i] = std::numeric_limits<float>::infinity();
    if (neighbourhood.nearest.size() < 2) return;
    normals_[i] = neighbourhood_normal(merged, i, neighbourhood.nearest);
  };
  const std::size_t outlier_k = static_cast<std::size_t>(options_.outlier_removal.k) + 1;
  for_each_knn_summary(merged, outlier_k, normal_k, summarise, &dirty, typical_reach_);
  for (std::uint8_t d : dirty) update.outlier_recomputed += d;
  const double floor = outlier_threshold_floor(options_.outlier_corner_floor, options_.outlier_removal.k,
                                               options_.voxel_grid.voxel_size);
  OutlierRemovalResult outliers = classify_outliers(mean_distance_, options_.outlier_removal.std_ratio, floor);
  // dirty_voxels left the voxels whose d_i, within its bound, stays below the last
  // threshold less the tolerance (or is exact). When the new threshold drops further, it
  // may lie within a voxel's bound of its d_i, and the verdict needs the exact d_i. Each
  // round makes more of them exact (dirty_ then marks every exact one), so the rounds end.
  std::vector<std::uint8_t>& ambiguous = ambiguous_;
  const auto tolerance = static_cast<float>(options_.outlier_statistic_tolerance);
  while (static_cast<float>(outliers.threshold) < outlier_threshold_ - tolerance) {
    const auto threshold = static_cast<float>(outliers.threshold);
    ambiguous.assign(merged.size(), 0);
    std::size_t count = 0;
    for (std::size_t j = 0; j < old_size; ++j) {
      if (dirty_[j] != 0) continue;
      const float bound = (merged[j] - reference_[j]).norm() + drift_[j];
      ambiguous[j] = std::abs(mean_distance_[j] - threshold) <= bound ? 1 : 0;
      count += ambiguous[j];
    }
    if (count == 0) break;
    for_each_knn_summary(merged, outlier_k, normal_k, summarise, &ambiguous, typical_reach_);
    for (std::size_t j = 0; j < old_size; ++j) dirty_[j] |= ambiguous[j];
    update.outlier_recomputed += count;
    outliers = classify_outliers(mean_distance_, options_.outlier_removal.std_ratio, floor);
  }
  copy_reusing(icp_target_normals_, normals_);
  outlier_threshold_ = static_cast<float>(outliers.threshold);
  update.outlier_threshold = outliers.threshold;
  copy_reusing(points_, merged);
  // Only the voxels failing on arrival leave the map; older ones failing now are left out
  // of P_c but stay, neighbours in everyone's d_i (deleting them eroded the map: header).
  std::vector<std::uint8_t>& inlier = outliers.inlier;
  std::vector<std::uint8_t>& keep = keep_;
  keep.assign(merged.size(), 1);
  std::copy(inlier.begin() + static_cast<std::ptrdiff_t>(old_size), inlier.end(), keep.begin() + static_cast<std::ptrdiff_t>(old_size));
  update.outliers_removed = keep_voxels(keep);
  keep_flagged(inlier, keep);  // aligned with points_ again
  copy_reusing(inlier_points_, points_);
  keep_flagged(inlier_points_, inlier);
  copy_reusing(inlier_normals_, normals_);
  keep_flagged(inlier_normals_, inlier);
  update.outliers_hidden = points_.size() - inlier_points_.size();
  // R: the 95th percentile of the (k+1)-th distances; reaches beyond 2R are recomputed every time.
  if (!reach_distance_.empty()) {
    std::vector<float> sorted = reach_distance_;
    const std::size_t at = sorted.size() * 95 / 100;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(at), sorted.end());
    change_radius_ = std::max(sorted[at], static_cast<float>(options_.voxel_grid.voxel_size));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.begin() + static_cast<std::ptrdiff_t>(at));
    typical_reach_ = sorted[sorted.size() / 2];
  }
  update.map_points = inlier_points_.size();
  ++keyframes_integrated_;
  update.outlier_ms = ms_since(outlier_start);
  update.total_ms = update.back_project_ms + ms_since(start);
  return update;
}

}  // namespace orslam::recon
