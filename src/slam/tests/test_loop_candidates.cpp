// Loop detection's candidates (ORB-SLAM's DetectLoop) on hand-made BoW vectors: the
// current keyframe and a dozen close neighbours fill the database's best places, and an
// older, unconnected keyframe scoring above the weakest neighbour must still be found,
// also after neighbours have left the map.
#include <gtest/gtest.h>

#include <algorithm>

#include "slam/place_recognition.h"

namespace orslam::slam {
namespace {

// A normalised BoW vector sharing `shared` of the current keyframe's 100 words (weight
// 0.01 each), the rest of its weight on words of its own from `own_from`.
bow::BowVector bow_sharing(int shared, std::uint32_t own_from) {
  bow::BowVector v;
  for (int w = 0; w < shared; ++w) v.emplace_back(static_cast<std::uint32_t>(w), 0.01);
  for (int w = shared; w < 100; ++w) v.emplace_back(own_from + static_cast<std::uint32_t>(w), 0.01);
  return v;
}

KeyframeId add(Map& map, PlaceRecognition& places, bow::BowVector bow) {
  Keyframe kf;
  kf.bow = std::move(bow);
  kf.bow_features[0] = {0};  // the database takes the BoW vector as it is
  const KeyframeId id = map.add_keyframe(std::move(kf));
  places.add(map.keyframe(id));
  return id;
}

TEST(LoopCandidates, AnOldPlaceAboveTheWeakestNeighbourIsFoundWhateverTheNeighbours) {
  Map map;
  PlaceRecognition places(bow::Vocabulary::load(default_vocabulary_path()));
  const KeyframeId old_place = add(map, places, bow_sharing(50, 1000));  // scores 0.50
  for (int k = 0; k < 20; ++k) add(map, places, bow_sharing(0, 2000 + 100 * static_cast<std::uint32_t>(k)));  // the path between
  std::vector<KeyframeId> neighbours;
  for (int k = 0; k < 12; ++k) neighbours.push_back(add(map, places, bow_sharing(95 - 5 * k, 5000 + 100 * static_cast<std::uint32_t>(k))));
  const KeyframeId current = add(map, places, bow_sharing(100, 0));
  for (KeyframeId n : neighbours) map.keyframe(current).covisibility[n] = map.keyframe(n).covisibility[current] = 50;
  // The weakest neighbour scores 0.40: the old place is a candidate.
  EXPECT_EQ(places.loop_candidates(map, current, 10), std::vector<KeyframeId>{old_place});
  // Three neighbours are culled (out of the covisibility and the database); the rest still
  // set the bar.
  for (std::size_t k = 0; k < 3; ++k) {
    map.keyframe(current).covisibility.erase(neighbours[k]);
    places.erase(neighbours[k]);
  }
  EXPECT_EQ(places.loop_candidates(map, current, 10), std::vector<KeyframeId>{old_place});
}

}  // namespace
}  // namespace orslam::slam
