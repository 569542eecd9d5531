#pragma once
// Objects in a cloud: sets of points linked through chains of points less than about
// `gap` apart (cells of size gap and their 26 neighbours). The OR table is one object;
// a stray patch of floor, a person's arm or another surface at the same height is not
// linked to it.
#include <cstdint>
#include <string_view>
#include <vector>

#include "recon/point_cloud.h"

namespace orslam::recon {

// Which objects a table cloud keeps besides the largest (the table): those with at least
// min_fraction of its points. An object not linked to it even through points less than
// far_gap apart (or, depending on where they fall in the cells, up to 2.6 times that)
// needs far_min_fraction: the pedestal stands 20-30 cm below the drapes and
// holds a fifth to a third of the table's points, while a patch of wall metres away that
// one keyframe's network took for table held 12-14% (600-frame dynamic sequence).
struct ObjectRule {
  double gap = 0.05;  // metres
  double min_fraction = 0.1;
  double far_gap = 0.5;  // metres
  double far_min_fraction = 0.25;
  // Throws ConfigError naming `owner` (e.g. "fusion") and the key (after key_prefix)
  // on a non-positive gap or a fraction outside [0, 1].
  void validate(std::string_view owner, std::string_view key_prefix = "") const;
  // Both fractions 0: every object stays (kept_objects need not run).
  bool keeps_everything() const { return min_fraction <= 0.0 && far_min_fraction <= 0.0; }
};

// Per point: 1 when the rule keeps its object.
std::vector<std::uint8_t> kept_objects(const Points& points, const ObjectRule& rule);

// The points of the largest object (of all of them on a tie).
Points largest_object(const Points& points, double gap);

}  // namespace orslam::recon
