#include "features/descriptor_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace orslam::features {

namespace {

// Best and second-best train row of `q` among `train_rows`; keeps the match in
// best_for_train when it passes the distance and ratio tests and beats the train
// row's previous query.
void match_query(const cv::Mat& query, const cv::Mat& train, int q, const std::vector<int>& train_rows,
                 int max_distance, double ratio, std::vector<DescriptorMatch>& best_for_train) {
  int best = std::numeric_limits<int>::max(), second = std::numeric_limits<int>::max(), best_t = -1;
  const std::uint8_t* dq = query.ptr<std::uint8_t>(q);
  for (int t : train_rows) {
    const int d = descriptor_distance(dq, train.ptr<std::uint8_t>(t));
    if (d < best) {
      second = best;
      best = d;
      best_t = t;
    } else if (d < second) {
      second = d;
    }
  }
  if (best_t < 0 || best > max_distance) return;
  if (second != std::numeric_limits<int>::max() && static_cast<double>(best) >= ratio * static_cast<double>(second)) {
    return;
  }
  auto& slot = best_for_train[static_cast<std::size_t>(best_t)];
  if (slot.query < 0 || best < slot.distance) slot = {q, best_t, best};
}

std::vector<DescriptorMatch> matches_by_query(const std::vector<DescriptorMatch>& best_for_train) {
  std::vector<DescriptorMatch> matches;
  for (const auto& m : best_for_train) {
    if (m.query >= 0) matches.push_back(m);
  }
  std::sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) { return a.query < b.query; });
  return matches;
}

std::vector<int> all_rows(const cv::Mat& m) {
  std::vector<int> rows(static_cast<std::size_t>(m.rows));
  std::iota(rows.begin(), rows.end(), 0);
  return rows;
}

}  // namespace

std::vector<DescriptorMatch> match_brute_force(const cv::Mat& query, const cv::Mat& train, int max_distance,
                                               double ratio, const std::vector<int>& query_rows,
                                               const std::vector<int>& train_rows) {
  const std::vector<int> qrows = query_rows.empty() ? all_rows(query) : query_rows;
  const std::vector<int> trows = train_rows.empty() ? all_rows(train) : train_rows;
  // best query per train row, to keep each train row at most once
  std::vector<DescriptorMatch> best_for_train(static_cast<std::size_t>(train.rows));
  for (int q : qrows) match_query(query, train, q, trows, max_distance, ratio, best_for_train);
  return matches_by_query(best_for_train);
}

std::vector<DescriptorMatch> match_within_groups(const cv::Mat& query, const cv::Mat& train, int max_distance,
                                                 double ratio, const std::vector<RowGroup>& groups) {
  std::vector<DescriptorMatch> best_for_train(static_cast<std::size_t>(train.rows));
  for (const RowGroup& group : groups) {
    for (int q : group.query_rows) match_query(query, train, q, group.train_rows, max_distance, ratio, best_for_train);
  }
  return matches_by_query(best_for_train);
}

std::vector<int> rotation_inconsistent(const std::vector<float>& angle_differences, int bins) {
  std::vector<std::vector<int>> histogram(static_cast<std::size_t>(bins));
  const float factor = static_cast<float>(bins) / 360.0f;
  for (std::size_t i = 0; i < angle_differences.size(); ++i) {
    float rot = angle_differences[i];
    while (rot < 0.0f) rot += 360.0f;
    while (rot >= 360.0f) rot -= 360.0f;
    const int bin = std::min(bins - 1, static_cast<int>(std::floor(rot * factor)));
    histogram[static_cast<std::size_t>(bin)].push_back(static_cast<int>(i));
  }
  std::vector<int> order(static_cast<std::size_t>(bins));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return histogram[static_cast<std::size_t>(a)].size() > histogram[static_cast<std::size_t>(b)].size();
  });
  const double largest = static_cast<double>(histogram[static_cast<std::size_t>(order[0])].size());
  std::vector<char> keep(static_cast<std::size_t>(bins), 0);
  for (int k = 0; k < std::min(3, bins); ++k) {
    const auto& h = histogram[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
    if (k == 0 || static_cast<double>(h.size()) > 0.1 * largest) keep[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 1;
  }
  std::vector<int> rejected;
  for (int b = 0; b < bins; ++b) {
    if (keep[static_cast<std::size_t>(b)]) continue;
    const auto& h = histogram[static_cast<std::size_t>(b)];
    rejected.insert(rejected.end(), h.begin(), h.end());
  }
  std::sort(rejected.begin(), rejected.end());
  return rejected;
}

int most_central_descriptor(const std::vector<const std::uint8_t*>& descriptors) {
  const std::size_t n = descriptors.size();
  if (n <= 2) return 0;
  std::vector<std::vector<int>> distances(n, std::vector<int>(n, 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      distances[i][j] = distances[j][i] = descriptor_distance(descriptors[i], descriptors[j]);
    }
  }
  int best = std::numeric_limits<int>::max(), best_index = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto row = distances[i];
    std::nth_element(row.begin(), row.begin() + static_cast<std::ptrdiff_t>((n - 1) / 2), row.end());
    const int median = row[(n - 1) / 2];
    if (median < best) {
      best = median;
      best_index = static_cast<int>(i);
    }
  }
  return best_index;
}

}  // namespace orslam::features
