#pragma once
// Objects in a cloud: sets of points linked through chains of points less than about
// `gap` apart (cells of size gap and their 26 neighbours). The OR table is one object;
// a stray patch of floor, a person's arm or another surface at the same height is not
// linked to it.
#include <cstdint>
#include <vector>

#include "recon/point_cloud.h"

namespace orslam::recon {

// Per point: 1 when its object has at least min_fraction times the points of the largest.
std::vector<std::uint8_t> object_sizes_at_least(const Points& points, double gap, double min_fraction);

// The points of the largest object (of all of them on a tie).
Points largest_object(const Points& points, double gap);

}  // namespace orslam::recon
