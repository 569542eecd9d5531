#include "fusion/table_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "core/error.h"
#include "recon/objects.h"

namespace orslam::fusion {
namespace {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  double distance(const Eigen::Vector3f& p) const { return normal.dot(p.cast<double>()) + offset; }
};

// Least-squares plane through points (PCA: normal = smallest covariance eigenvector).
Plane fit_plane(const recon::Points& points, const std::vector<std::uint32_t>& indices) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : indices) mean += points[i].cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d e = points[i].cast<double>() - mean;
    covariance += e * e.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Plane plane;
  plane.normal = solver.eigenvectors().col(0);
  plane.offset = -plane.normal.dot(mean);
  return plane;
}

// Two unit vectors spanning the plane normal to `normal` (with it, a right-handed frame).
std::pair<Eigen::Vector3d, Eigen::Vector3d> in_plane_axes(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d helper = std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = normal.cross(helper).normalized();
  return {e1, normal.cross(e1)};
}

// The plane through the points (indices) nearly level with `up`, as heights along up
// over the plane: h = a + b u + c v by least squares, the slopes b and c shrunk towards
// level by kSlopeSpread^2 / (var + kSlopeSpread^2) where the points spread little (var,
// along u or v). A camera often sees the top only in a rim a few centimetres wide
// beside the patient: across it, a free fit tilts by degrees towards the patient's or
// the drapes' points in the band (up to 7 degrees on early keyframes of the simulated
// sequences, 1.3 on final ones); along a table-long rim the tilt stays free.
constexpr double kSlopeSpread = 0.05;  // metres

Plane fit_near_level(const recon::Points& points, const std::vector<std::uint32_t>& indices, const Eigen::Vector3d& up) {
  const auto [e1, e2] = in_plane_axes(up);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // u, v, h
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d p = points[i].cast<double>();
    mean += Eigen::Vector3d(p.dot(e1), p.dot(e2), p.dot(up));
  }
  const auto n = static_cast<double>(indices.size());
  mean /= n;
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  Eigen::Vector2d with_height = Eigen::Vector2d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d p = points[i].cast<double>();
    const Eigen::Vector2d q(p.dot(e1) - mean.x(), p.dot(e2) - mean.y());
    spread += q * q.transpose();
    with_height += q * (p.dot(up) - mean.z());
  }
  const Eigen::Vector2d slope =
      (spread + n * kSlopeSpread * kSlopeSpread * Eigen::Matrix2d::Identity()).ldlt().solve(with_height);
  Plane plane;
  plane.normal = (up - slope.x() * e1 - slope.y() * e2).normalized();
  plane.offset = -plane.normal.dot(mean.x() * e1 + mean.y() * e2 + mean.z() * up);
  return plane;
}

std::vector<std::uint32_t> plane_inliers(const recon::Points& points, const Plane& plane, double threshold) {
  std::vector<std::uint32_t> inliers;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (std::abs(plane.distance(points[i])) <= threshold) inliers.push_back(i);
  }
  return inliers;
}

// Visits the points (indices; all when empty) in double precision.
template <class Visit>
void for_each_point(const recon::Points& points, const std::vector<std::uint32_t>& indices, const Visit& visit) {
  if (indices.empty()) {
    for (const auto& p : points) visit(p.cast<double>());
  } else {
    for (std::uint32_t i : indices) visit(points[i].cast<double>());
  }
}

// The 2nd-98th percentile extent of the points (indices; all when empty) along `axis`.
double extent_along(const recon::Points& points, const std::vector<std::uint32_t>& indices, const Eigen::Vector3d& axis) {
  std::vector<double> along;
  for_each_point(points, indices, [&](const Eigen::Vector3d& p) { along.push_back(axis.dot(p)); });
  std::sort(along.begin(), along.end());
  return along[along.size() * 98 / 100] - along[along.size() * 2 / 100];
}

// The principal axes (major, minor) of the points (indices; all when empty) projected
// onto the plane normal to `normal`.
std::pair<Eigen::Vector3d, Eigen::Vector3d> principal_in_plane_axes(const recon::Points& points,
                                                                   const std::vector<std::uint32_t>& indices,
                                                                   const Eigen::Vector3d& normal) {
  const auto [e1, e2] = in_plane_axes(normal);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for_each_point(points, indices, [&](const Eigen::Vector3d& p) { mean += Eigen::Vector2d(p.dot(e1), p.dot(e2)); });
  mean /= static_cast<double>(indices.empty() ? points.size() : indices.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for_each_point(points, indices, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = Eigen::Vector2d(p.dot(e1), p.dot(e2)) - mean;
    covariance += q * q.transpose();
  });
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  const auto lift = [&](const Eigen::Vector2d& v) { return Eigen::Vector3d((v.x() * e1 + v.y() * e2).normalized()); };
  return {lift(solver.eigenvectors().col(1)), lift(solver.eigenvectors().col(0))};
}

// Area spanned by the points (indices) in the plane normal to `normal`: the product
// of their 2nd-98th percentile extents along their principal axes in that plane.
double span_area(const recon::Points& points, const std::vector<std::uint32_t>& indices, const Eigen::Vector3d& normal) {
  const auto [major, minor] = principal_in_plane_axes(points, indices, normal);
  return extent_along(points, indices, major) * extent_along(points, indices, minor);
}

// A horizontal surface's level holds this many times the points of the levels
// kPeakReach bins (plane_threshold each) above and below it.
constexpr double kSurfacePeak = 1.5;
constexpr long kPeakReach = 5;
// The top spans the table's length: at least this fraction of the whole object's.
constexpr double kTopLength = 0.85;

// Extent of the points along one axis, from the outermost slabs (`slab` thick) that
// hold at least min_fraction of the densest slab's points, and the slab beyond each
// (the faces' last sliver). The table's faces fill whole slabs; a small blob joined to
// it (points over the table that the network took for table) adds a few points to each
// slab it spans and no extent. Outwards from the densest slab, gap_slabs sparse slabs
// in a row with fewer than kDetachedFraction of the points beyond them end the extent:
// a dense patch hanging on the table by a sparse strip (20 cm beyond the far side, by
// its shape a person's torso taken for table, joined by a strip over the drape: 33 cm
// wider in a lowlight run). Beyond a gap with more (a stretch of table no camera saw)
// the table goes on.
constexpr double kDetachedFraction = 0.1;
std::pair<double, double> solid_extent(const std::vector<Eigen::Vector3d>& points, int axis, double slab,
                                       double min_fraction, std::size_t gap_slabs) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : points) lo = std::min(lo, p[axis]), hi = std::max(hi, p[axis]);
  const auto slab_of = [&](const Eigen::Vector3d& p) { return static_cast<std::size_t>((p[axis] - lo) / slab); };
  std::vector<std::size_t> count(static_cast<std::size_t>((hi - lo) / slab) + 1, 0);
  for (const auto& p : points) ++count[slab_of(p)];
  const auto densest = static_cast<std::size_t>(std::max_element(count.begin(), count.end()) - count.begin());
  const double need = min_fraction * static_cast<double>(count[densest]);
  const double detached = kDetachedFraction * static_cast<double>(points.size());
  // The outermost solid slab from the densest one in direction step (+1 or -1).
  const auto outermost_solid = [&](long step) {
    std::size_t solid = densest, run = 0;
    for (long i = static_cast<long>(densest) + step; i >= 0 && i < static_cast<long>(count.size()); i += step) {
      const auto at = static_cast<std::size_t>(i);
      if (static_cast<double>(count[at]) >= need) {
        solid = at, run = 0;
        continue;
      }
      if (++run == gap_slabs) {
        double beyond = 0.0;  // points in the slabs past `solid`
        for (long j = static_cast<long>(solid) + step; j >= 0 && j < static_cast<long>(count.size()); j += step) {
          beyond += static_cast<double>(count[static_cast<std::size_t>(j)]);
        }
        if (beyond < detached) break;
      }
    }
    return solid;
  };
  std::size_t first = outermost_solid(-1), last = outermost_solid(+1);
  first = first > 0 ? first - 1 : 0;
  last = std::min(last + 1, count.size() - 1);
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const auto& p : points) {
    const std::size_t at = slab_of(p);
    if (at >= first && at <= last) low = std::min(low, p[axis]), high = std::max(high, p[axis]);
  }
  return {low, high};
}

// The long axis: the direction within 45 degrees of `pca_axis` (in the plane of
// `normal`) along and across which the points' projections pile up most sharply (the
// largest sum of squared counts in plane_threshold-wide slabs): the drapes hanging from
// the edges, and the edges of the top, project onto a few slabs when the axes lie along
// them. The PCA axis leans towards whatever part of the table the cloud holds more of (a
// patient off centre, a side no camera saw): 1-3 degrees off the simulated table's true
// axis, on the true surface as on the fused cloud; this one 0.04-0.08. Searched in 1
// degree steps, then 0.1 and 0.02 around the best, on at most ransac_max_points points.
Eigen::Vector3d sharpest_axis(const recon::Points& points, const Eigen::Vector3d& mean, const Eigen::Vector3d& normal,
                              const Eigen::Vector3d& pca_axis, const TableGeometryOptions& options) {
  const std::size_t stride = (points.size() + options.ransac_max_points - 1) / options.ransac_max_points;
  std::vector<Eigen::Vector2d> flat;  // in the plane: along pca_axis, across it
  const Eigen::Vector3d across = normal.cross(pca_axis);
  double reach = 0.0;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    const Eigen::Vector3d d = points[i].cast<double>() - mean;
    flat.emplace_back(d.dot(pca_axis), d.dot(across));
    reach = std::max(reach, flat.back().norm());
  }
  const auto slabs = static_cast<std::size_t>(2.0 * reach / options.plane_threshold) + 3;
  std::vector<double> along_count(slabs), across_count(slabs);
  // Each point shares its count between the two nearest slabs: points on a lattice (the
  // voxel grid's centroids) would otherwise pile up at angles where the lattice's rows
  // line up with the slabs.
  const auto add = [&](std::vector<double>& count, double position) {
    const double at = (position + reach) / options.plane_threshold;
    const auto slab = static_cast<std::size_t>(at);
    const double share = at - static_cast<double>(slab);
    count[slab] += 1.0 - share;
    count[slab + 1] += share;
  };
  const auto sharpness = [&](double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    std::fill(along_count.begin(), along_count.end(), 0.0);
    std::fill(across_count.begin(), across_count.end(), 0.0);
    for (const Eigen::Vector2d& q : flat) {
      add(along_count, c * q.x() + s * q.y());
      add(across_count, -s * q.x() + c * q.y());
    }
    double sum = 0.0;
    for (std::size_t b = 0; b < slabs; ++b) sum += along_count[b] * along_count[b] + across_count[b] * across_count[b];
    return sum;
  };
  const double degree = M_PI / 180.0;
  double best = 0.0, best_sharpness = sharpness(0.0);
  const auto search = [&](double from, double to, double step) {
    const double centre = best;
    for (double a = from; a <= to + 1e-12; a += step) {
      if (const double value = sharpness(centre + a); value > best_sharpness) best_sharpness = value, best = centre + a;
    }
  };
  search(-45.0 * degree, 44.0 * degree, degree);
  search(-1.0 * degree, 1.0 * degree, 0.1 * degree);
  search(-0.1 * degree, 0.1 * degree, 0.02 * degree);
  return (std::cos(best) * pca_axis + std::sin(best) * across).normalized();
}

}  // namespace

void TableGeometryOptions::validate() const {
  if (!(plane_threshold > 0.0)) throw ConfigError(fmt::format("plane_threshold = {} must be positive", plane_threshold));
  if (ransac_iterations < 1) throw ConfigError(fmt::format("ransac_iterations = {} must be at least 1", ransac_iterations));
  if (ransac_max_points < 3) throw ConfigError("ransac_max_points must be at least 3");
  if (up && !(up->norm() > 0.0)) throw ConfigError("the up direction must be non-zero");
  if (min_plane_points < 3) throw ConfigError("min_plane_points must be at least 3");
  if (!(object_gap > 0.0)) throw ConfigError(fmt::format("object_gap = {} must be positive", object_gap));
  if (!(extent_min_fraction >= 0.0 && extent_min_fraction <= 1.0)) {
    throw ConfigError(fmt::format("extent_min_fraction = {} must lie in [0, 1]", extent_min_fraction));
  }
}

TableGeometry estimate_table_geometry(const recon::Points& cloud, const TableGeometryOptions& options) {
  options.validate();
  if (cloud.size() < options.min_plane_points) {
    throw DegenerateInputError(fmt::format("table geometry: {} points, need at least {}", cloud.size(), options.min_plane_points));
  }
  const recon::Points points = recon::largest_object(cloud, options.object_gap);
  if (points.size() < options.min_plane_points) {
    throw DegenerateInputError(fmt::format("table geometry: {} points, need at least {}", points.size(), options.min_plane_points));
  }
  const std::optional<Eigen::Vector3d> up = options.up ? std::optional(options.up->normalized()) : std::nullopt;
  const double min_up_cos = std::cos(options.max_up_angle);

  Plane best;
  std::size_t best_count = 0;
  if (up) {
    // Up known: the top from a histogram of heights along up (bins of plane_threshold),
    // whose levels are three bins around a local maximum, holding at least
    // min_plane_points and a third of the most populated level's points. Horizontal
    // surfaces are sharp peaks of it: a level with kSurfacePeak times the points of the
    // levels kPeakReach bins above and below, where drapes and sides give about as many
    // at every height (a slice through them, or between the top and a patient on it,
    // spans the table too). The top is the lowest surface as long as the table (drapes
    // and all, kTopLength): a patient or a pillow lies on it, shorter but often spanning
    // more than the narrow rim a camera sees of the top; the pedestal's foot below is
    // shorter too. Else the lowest surface spanning half the broadest surface's area;
    // without a surface, no table. RANSAC's three-point planes tilt towards drape folds.
    const double bin = options.plane_threshold;
    std::map<long, std::vector<std::uint32_t>> levels;
    for (std::uint32_t i = 0; i < points.size(); ++i) {
      levels[std::lround(up->dot(points[i].cast<double>()) / bin)].push_back(i);
    }
    const auto size_at = [&](long key) {
      const auto it = levels.find(key);
      return it == levels.end() ? std::size_t{0} : it->second.size();
    };
    const auto around = [&](long key) { return size_at(key - 1) + size_at(key) + size_at(key + 1); };
    std::size_t most = 0;
    for (const auto& [key, members] : levels) most = std::max(most, around(key));
    struct Level {
      long key;
      std::size_t count;
      double area, length;
      bool surface;
    };
    const Eigen::Vector3d long_axis = principal_in_plane_axes(points, {}, *up).first;
    const double object_length = extent_along(points, {}, long_axis);
    std::vector<Level> candidates;  // by height
    for (const auto& [key, members] : levels) {
      const std::size_t count = around(key);
      if (count < options.min_plane_points || 3 * count < most || count < around(key - 1) || count < around(key + 1)) {
        continue;
      }
      std::vector<std::uint32_t> level;
      for (long k = key - 1; k <= key + 1; ++k) {
        if (const auto it = levels.find(k); it != levels.end()) level.insert(level.end(), it->second.begin(), it->second.end());
      }
      const std::size_t beside = std::max(around(key - kPeakReach), around(key + kPeakReach));
      candidates.push_back({key, count, span_area(points, level, *up), extent_along(points, level, long_axis),
                            static_cast<double>(count) >= kSurfacePeak * static_cast<double>(beside)});
    }
    const bool any_surface = std::any_of(candidates.begin(), candidates.end(), [](const Level& l) { return l.surface; });
    double broadest = 0.0;
    for (const Level& l : candidates) {
      if (l.surface) broadest = std::max(broadest, l.area);
    }
    long mode = 0;
    if (any_surface) {
      auto top = std::find_if(candidates.begin(), candidates.end(),
                              [&](const Level& l) { return l.surface && l.length >= kTopLength * object_length; });
      if (top == candidates.end()) {
        top = std::find_if(candidates.begin(), candidates.end(),
                           [&](const Level& l) { return l.surface && l.area >= 0.5 * broadest; });
      }
      mode = top->key, best_count = top->count;
    } else if (!candidates.empty()) {
      // Drapes and sides only (a first keyframe's cloud, say): their broadest slice, the
      // top before, lay up to 38 cm off. No table rather than a wrong one.
      throw DegenerateInputError(
          "table geometry: no horizontal surface among the cloud's height levels (its sides only: no top in view?)");
    } else {  // no level holds min_plane_points: the most populated one, refused below
      for (const auto& [key, members] : levels) {
        if (around(key) > best_count) best_count = around(key), mode = key;
      }
    }
    best.normal = *up;
    best.offset = -static_cast<double>(mode) * bin;
  } else {
    // RANSAC on an even subsample.
    const std::size_t stride = (points.size() + options.ransac_max_points - 1) / options.ransac_max_points;
    recon::Points sample;
    for (std::size_t i = 0; i < points.size(); i += stride) sample.push_back(points[i]);
    std::mt19937 rng(options.seed);
    std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
    for (int iteration = 0; iteration < options.ransac_iterations; ++iteration) {
      const Eigen::Vector3d a = sample[pick(rng)].cast<double>(), b = sample[pick(rng)].cast<double>(),
                            c = sample[pick(rng)].cast<double>();
      const Eigen::Vector3d cross = (b - a).cross(c - a);
      if (cross.norm() < 1e-9) continue;
      Plane candidate{cross.normalized(), 0.0};
      candidate.offset = -candidate.normal.dot(a);
      std::size_t count = 0;
      for (const auto& p : sample) count += std::abs(candidate.distance(p)) <= options.plane_threshold;
      if (count > best_count) best_count = count, best = candidate;
    }
  }
  if (best_count < 3) throw DegenerateInputError("table geometry: found no plane");

  // Least-squares refit on the inliers, then twice more on those within half the
  // threshold: points of an edge or a drape just inside the band tilt a refit on the
  // full band (2 degrees on the simulator's draped table), the core of the top does not.
  std::vector<std::uint32_t> inliers = plane_inliers(points, best, options.plane_threshold);
  for (int round = 0; round < 3 && inliers.size() >= 3; ++round) {
    const Plane refit = up ? fit_near_level(points, inliers, *up) : fit_plane(points, inliers);
    if (up && std::abs(refit.normal.dot(*up)) < min_up_cos) break;
    best = refit;
    inliers = plane_inliers(points, best, 0.5 * options.plane_threshold);
  }
  inliers = plane_inliers(points, best, options.plane_threshold);
  if (inliers.size() < options.min_plane_points) {
    throw DegenerateInputError(fmt::format("table geometry: top plane has {} inliers, need {}", inliers.size(),
                                           options.min_plane_points));
  }
  // Orientation: along `up`, else away from the off-plane points.
  if (up) {
    if (best.normal.dot(*up) < 0.0) best.normal = -best.normal, best.offset = -best.offset;
  } else {
    double below = 0.0;
    for (const auto& p : points) {
      const double d = best.distance(p);
      if (std::abs(d) > options.plane_threshold) below += d < 0.0 ? 1.0 : -1.0;
    }
    if (below < 0.0) best.normal = -best.normal, best.offset = -best.offset;
  }

  TableGeometry table;
  table.normal = best.normal;
  table.offset = best.offset;
  table.plane_inliers = inliers.size();
  double squared = 0.0;
  for (std::uint32_t i : inliers) squared += best.distance(points[i]) * best.distance(points[i]);
  table.plane_rmse = std::sqrt(squared / static_cast<double>(inliers.size()));

  // In-plane axes from the object's points projected onto the plane (the top may be
  // partly covered, e.g. by a draped patient): their PCA, turned onto the table's edges
  // (sharpest_axis); extents along the normal and in the plane from all of them, less
  // sparse blobs at the ends (solid_extent).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  mean -= best.normal * best.distance(mean.cast<float>());  // onto the top plane
  const Eigen::Vector3d x_axis =
      sharpest_axis(points, mean, best.normal, principal_in_plane_axes(points, {}, best.normal).first, options);
  const Eigen::Vector3d y_axis = best.normal.cross(x_axis);
  std::vector<Eigen::Vector3d> local;
  local.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    local.emplace_back(d.dot(x_axis), d.dot(y_axis), d.dot(best.normal));
  }
  const auto gap_slabs =
      static_cast<std::size_t>(std::max(1.0, std::round(options.object_gap / options.plane_threshold)));
  Eigen::Vector3d low, high;
  for (int axis = 0; axis < 3; ++axis) {
    const auto [lo, hi] = solid_extent(local, axis, options.plane_threshold, options.extent_min_fraction, gap_slabs);
    low[axis] = lo, high[axis] = hi;
  }
  const Eigen::Vector3d centre = 0.5 * (low + high);
  const Eigen::Vector3d top_centre = mean + centre.x() * x_axis + centre.y() * y_axis;
  Eigen::Matrix3d rotation;
  rotation << x_axis, y_axis, best.normal;
  table.base_from_table = make_pose(rotation, top_centre);
  table.size = high - low;
  table.box_centre_base = top_centre + centre.z() * best.normal;
  return table;
}

TableGeometry transformed(const TableGeometry& table, const Pose& new_from_old) {
  TableGeometry t = table;
  t.normal = new_from_old.rotation() * table.normal;
  t.offset = table.offset - t.normal.dot(new_from_old.translation());
  t.base_from_table = new_from_old * table.base_from_table;
  t.box_centre_base = new_from_old * table.box_centre_base;
  return t;
}

TablePoseError table_pose_error(const TableGeometry& estimate, const TableGeometry& truth) {
  TablePoseError e;
  e.centre = (estimate.box_centre_base - truth.box_centre_base).norm();
  const Eigen::Vector3d true_top = truth.base_from_table.translation();
  e.top = std::abs(estimate.normal.dot(true_top) + estimate.offset);
  e.tilt = std::acos(std::clamp(estimate.normal.dot(truth.normal), -1.0, 1.0));
  // The estimate's long side in the true top plane, against the true long side.
  const Eigen::Matrix3d true_axes = truth.base_from_table.rotation();
  const Eigen::Vector3d x = estimate.base_from_table.rotation().col(0);
  e.yaw = std::atan2(std::abs(x.dot(true_axes.col(1))), std::abs(x.dot(true_axes.col(0))));
  e.size = estimate.size - truth.size;
  // The true box's extent along a direction in its top plane (its support function).
  const auto true_extent = [&](const Eigen::Vector3d& direction) {
    return truth.box_centre_base.dot(direction) + 0.5 * (truth.size.x() * std::abs(direction.dot(true_axes.col(0))) +
                                                         truth.size.y() * std::abs(direction.dot(true_axes.col(1))));
  };
  const Eigen::Matrix3d axes = estimate.base_from_table.rotation();
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector3d direction = (side % 2 == 0 ? 1.0 : -1.0) * axes.col(side / 2);
    const double half = 0.5 * estimate.size[side / 2];
    e.sides[side] = estimate.box_centre_base.dot(direction) + half - true_extent(direction);
  }
  return e;
}

}  // namespace orslam::fusion
