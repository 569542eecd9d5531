// Place recognition end to end: a photograph seen again under a small homography
// and a brightness change is found among the other photographs.
#include <gtest/gtest.h>

#include "bow/keyframe_database.h"
#include "core/error.h"
#include "texture_data.h"

namespace orslam::bow {
namespace {

using testing::texture_images;

// A re-view: mild warp and lighting change, as between two keyframes of one place.
AugmentOptions revisit_options() {
  AugmentOptions options;
  options.views = 1;
  options.min_scale = 0.85;
  options.max_scale = 1.2;
  options.max_rotation_deg = 10.0;
  options.max_tilt = 0.05;
  options.max_blur_sigma = 1.0;
  options.max_noise_sigma = 2.0;
  options.min_gain = 0.8;
  options.max_gain = 1.2;
  options.max_bias = 20.0;
  return options;
}

// Adds the fitted view of every texture as keyframe i; returns how many re-views of
// the textures in `queries` have their own texture as best match.
std::size_t recognized(const Vocabulary& vocabulary, const std::vector<std::size_t>& queries) {
  KeyframeDatabase db;
  const OrbOptions orb;
  for (std::size_t i = 0; i < texture_images().size(); ++i) {
    BowVector bow;
    vocabulary.transform(orb_descriptors(augmented_views(texture_images()[i], AugmentOptions{}, 0)[0], orb), bow);
    db.add(i, bow);
  }
  std::size_t correct = 0;
  for (const std::size_t i : queries) {
    const cv::Mat revisit = augmented_views(texture_images()[i], revisit_options(), 1000 + i)[1];
    BowVector bow;
    vocabulary.transform(orb_descriptors(revisit, orb), bow);
    const auto result = db.query(bow, 3);
    if (!result.empty() && result[0].first == i) ++correct;
  }
  return correct;
}

TEST(PlaceRecognition, ReviewedPhotographIsFoundAmongTheOthers) {
  EXPECT_EQ(recognized(testing::tiny_vocabulary(), testing::all_textures()), texture_images().size());
}

TEST(PlaceRecognition, WorksForPhotographsTheVocabularyWasNotTrainedOn) {
  const std::vector<std::size_t> held_out{1, 4, 7, 10};
  std::vector<std::size_t> trained;
  for (std::size_t i = 0; i < texture_images().size(); ++i) {
    if (std::find(held_out.begin(), held_out.end(), i) == held_out.end()) trained.push_back(i);
  }
  TrainOptions options;
  options.k = 8;
  options.levels = 3;
  const Vocabulary vocabulary = Vocabulary::train(testing::training_descriptors(trained, 3, 200), options);
  EXPECT_EQ(recognized(vocabulary, held_out), held_out.size());
}

TEST(PlaceRecognition, ShippedVocabularyLoadsAndRecognizes) {
  const Vocabulary vocabulary = Vocabulary::load(ORSLAM_VOCABULARY_FILE);
  EXPECT_GE(vocabulary.word_count(), 5000u);
  EXPECT_EQ(recognized(vocabulary, testing::all_textures()), texture_images().size());
}

}  // namespace
}  // namespace orslam::bow
