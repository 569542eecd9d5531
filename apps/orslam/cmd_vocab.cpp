// `orslam vocab train|info`: build the bag-of-words vocabulary used for place
// recognition from images the project has (texture photos, synthetic sequences),
// and describe a vocabulary file.
#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bow/training_images.h"
#include "bow/vocabulary.h"
#include "command.h"
#include "core/progress.h"
#include "io/images.h"

namespace {

struct TrainArgs {
  std::vector<std::string> folders;
  std::string out;
  int k = 10;
  int levels = 5;
  std::uint64_t seed = 1;
  std::size_t max_images = 0;
  int augment = 0;
  int features = 1000;
  int max_iterations = 20;
  bool quiet = false;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_train(const TrainArgs& args) {
  using namespace orslam::bow;
  const auto start = std::chrono::steady_clock::now();
  TrainOptions train;
  train.k = args.k;
  train.levels = args.levels;
  train.seed = args.seed;
  train.max_iterations = args.max_iterations;
  train.validate();
  OrbOptions orb;
  orb.features = args.features;
  orb.validate();
  AugmentOptions augment;
  augment.views = args.augment;
  augment.validate();

  std::vector<std::filesystem::path> images;
  for (const auto& folder : args.folders) {
    const auto chosen = evenly_spaced(list_images(folder), args.max_images);
    images.insert(images.end(), chosen.begin(), chosen.end());
  }
  std::vector<cv::Mat> descriptors;
  std::size_t total_descriptors = 0;
  {
    orslam::Progress progress("extracting ORB", images.size(), args.quiet);
    for (std::size_t i = 0; i < images.size(); ++i) {
      const cv::Mat gray = orslam::read_gray_image(images[i]);
      // Each image has its own augmentation seed, so that a folder subset is reproducible.
      const std::uint64_t view_seed = args.seed * 0x9e3779b97f4a7c15ull + i;
      for (const cv::Mat& view : augmented_views(gray, augment, view_seed)) {
        descriptors.push_back(orb_descriptors(view, orb));
        total_descriptors += static_cast<std::size_t>(descriptors.back().rows);
      }
      progress.step();
    }
  }

  std::unique_ptr<orslam::Progress> stage_progress;
  std::string stage_name;
  std::size_t stage_done = 0;
  train.on_progress = [&](const std::string& stage, std::size_t done, std::size_t total) {
    if (stage != stage_name) {
      stage_progress.reset();  // finishes the previous stage's line
      stage_progress = std::make_unique<orslam::Progress>(stage, total, args.quiet);
      stage_name = stage;
      stage_done = 0;
    }
    stage_progress->step(done - stage_done);
    stage_done = done;
  };
  const Vocabulary vocabulary = Vocabulary::train(descriptors, train);
  stage_progress.reset();
  vocabulary.save(args.out);

  fmt::print("{} images ({} views, {} descriptors) -> {} words, {} nodes (k {}, L {}), {} bytes in {}, {:.1f} s\n",
             images.size(), descriptors.size(), total_descriptors, vocabulary.word_count(), vocabulary.node_count(),
             vocabulary.branching(), vocabulary.levels(), std::filesystem::file_size(args.out), args.out,
             seconds_since(start));
  return 0;
}

int run_info(const std::string& file, bool json) {
  using namespace orslam::bow;
  const auto start = std::chrono::steady_clock::now();
  const Vocabulary vocabulary = Vocabulary::load(file);
  const double load_ms = 1e3 * seconds_since(start);
  std::vector<double> weights;
  for (std::uint32_t w = 0; w < vocabulary.word_count(); ++w) weights.push_back(vocabulary.word_weight(w));
  std::sort(weights.begin(), weights.end());
  const auto zero = static_cast<std::size_t>(std::count(weights.begin(), weights.end(), 0.0));
  const auto bytes = std::filesystem::file_size(file);
  if (json) {
    const nlohmann::json j{{"file", file},
                           {"bytes", bytes},
                           {"load_ms", load_ms},
                           {"k", vocabulary.branching()},
                           {"levels", vocabulary.levels()},
                           {"nodes", vocabulary.node_count()},
                           {"words", vocabulary.word_count()},
                           {"idf", {{"min", weights.front()}, {"median", weights[weights.size() / 2]},
                                    {"max", weights.back()}, {"zero_words", zero}}}};
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("file: {} ({} bytes, loaded in {:.1f} ms)\n", file, bytes, load_ms);
  fmt::print("tree: k {}, levels {}, {} nodes, {} words\n", vocabulary.branching(), vocabulary.levels(),
             vocabulary.node_count(), vocabulary.word_count());
  fmt::print("idf: min {:.3f}, median {:.3f}, max {:.3f}; {} words of weight 0\n", weights.front(),
             weights[weights.size() / 2], weights.back(), zero);
  return 0;
}

const orslam::cli::CommandRegistration kVocab{
    "vocab", "Train or describe a bag-of-words vocabulary for place recognition", [](CLI::App& sub) {
      sub.require_subcommand(1);
      auto args = std::make_shared<TrainArgs>();
      CLI::App* train = sub.add_subcommand("train", "Train a vocabulary tree on ORB descriptors of images");
      train->add_option("--images", args->folders, "folders of images (not searched recursively)")
          ->required()
          ->check(CLI::ExistingDirectory);
      train->add_option("--out", args->out, "vocabulary file to write")->required();
      train->add_option("--k", args->k, "branching factor")->capture_default_str();
      train->add_option("--levels", args->levels, "tree depth L (at most k^L words)")->capture_default_str();
      train->add_option("--seed", args->seed, "seed of k-means++ and of the augmentations")->capture_default_str();
      train->add_option("--max-images", args->max_images, "at most N images per folder, evenly spaced (0: all)")
          ->capture_default_str();
      train->add_option("--augment", args->augment,
                        "random views per image (scale, rotation, tilt, crop, blur, noise, brightness)")
          ->capture_default_str();
      train->add_option("--features", args->features, "ORB features per view (8 levels, factor 1.2)")
          ->capture_default_str();
      train->add_option("--max-iterations", args->max_iterations, "k-means iterations per node")
          ->capture_default_str();
      train->add_flag("--quiet", args->quiet, "no progress output");

      auto info_file = std::make_shared<std::string>();
      auto info_json = std::make_shared<bool>(false);
      CLI::App* info = sub.add_subcommand("info", "Describe a vocabulary file");
      info->add_option("file", *info_file, "vocabulary file")->required();
      info->add_flag("--json", *info_json, "print JSON");

      return [args, info_file, info_json, train]() {
        return train->parsed() ? run_train(*args) : run_info(*info_file, *info_json);
      };
    }};

}  // namespace
