// orslam slam: ORB-feature RGB-D SLAM on a TUM sequence or one camera of a rig sequence.
#include <chrono>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "command.h"
#include "core/error.h"
#include "core/prefetch_queue.h"
#include "core/progress.h"
#include "core/text_parse.h"
#include "dynamic/dynamic_labelling.h"
#include "io/ply.h"
#include "io/rig.h"
#include "io/trajectory.h"
#include "io/tum_sequence.h"
#include "io/yaml_util.h"
#include "pipeline/camera_stage.h"
#include "pipeline/pipeline_options.h"
#include "slam/system.h"

namespace {

using namespace orslam;

struct SlamArgs {
  std::string tum, intrinsics, rig, camera, out, config;
  bool sequential = false, json = false, quiet = false;
  std::string dynamic;
};

int run_slam(const SlamArgs& args) {
  const auto wall_start = std::chrono::steady_clock::now();
  // A rig's cameras ride on the robot; a TUM sequence's is hand-held.
  const slam::SlamOptions defaults = args.rig.empty() ? slam::SlamOptions{} : slam::robot_mounted_slam_options();
  slam::SlamOptions options = args.config.empty() ? defaults : slam::read_slam_options(args.config, defaults);
  // One file serves `orslam run` and `orslam slam`: read as run's, its keys outside the
  // SLAM sections are checked too (a misspelt one is an error, not ignored).
  if (!args.config.empty()) pipeline::read_pipeline_options(args.config);
  if (args.sequential) options.sequential = true;
  if (!args.dynamic.empty()) options.tracking.dynamic_mode = args.dynamic;
  options.validate();

  CameraIntrinsics intrinsics;
  std::vector<RgbdFrame> frames;
  if (!args.tum.empty()) {
    if (args.intrinsics.empty()) throw ConfigError("--tum needs --intrinsics fr1|fr2|fr3|FILE");
    intrinsics = intrinsics_from_argument(args.intrinsics);
    TumSequence seq = open_tum_sequence(args.tum, intrinsics);
    check_first_frames(seq.frames, intrinsics.camera, fmt::format("the size of --intrinsics {}", args.intrinsics));
    frames = std::move(seq.frames);
  } else {
    if (args.camera.empty()) throw ConfigError("--rig needs --camera NAME");
    RigSequence seq = open_rig_sequence(args.rig);
    const RigCameraStream& stream = seq.stream(args.camera);
    check_first_frame(stream);
    intrinsics = stream.camera.intrinsics;
    frames = stream.frames;
  }
  if (frames.empty()) throw InputError(args.tum.empty() ? args.rig : args.tum, "the sequence has no frames");
  if (const auto warning = implausible_depth_scale(frames, intrinsics.depth_scale)) {
    fmt::print(stderr, "slam: warning: {}\n", *warning);
  }
  const std::filesystem::path out = args.out;
  std::filesystem::create_directories(out);
  save_yaml_file(out / "slam_config.yaml", slam::slam_options_to_yaml(options));

  const int width = intrinsics.camera.width, height = intrinsics.camera.height;
  slam::System system(options, intrinsics);
  // Label images (where the sequence has them) feed the semantic dynamic rejection only.
  const bool with_labels = dynamic::uses_semantic(dynamic::parse_dynamic_mode(options.tracking.dynamic_mode));
  const std::function<bool()> stop_early = cli::stop_early_on_ctrl_c();
  std::size_t read = 0;  // frames, all unless stopped early
  {
    Progress progress("slam", frames.size(), args.quiet || args.json);
    if (options.sequential) {
      for (; read < frames.size() && !stop_early(); ++read) {
        system.process(pipeline::load_slam_frame(frames[read], read, width, height, with_labels));
        progress.step();
      }
    } else {
      // Frames decode ahead of tracking.
      PrefetchQueue<slam::FrameInput> reader(
          frames.size(), [&](std::size_t i) { return pipeline::load_slam_frame(frames[i], i, width, height, with_labels); });
      for (; read < frames.size() && !stop_early(); ++read) {
        system.process(reader.next());
        progress.step();
      }
    }
    system.finish();
    progress.finish();
  }
  const bool stopped_early = read < frames.size();
  if (stopped_early) {
    fmt::print(stderr, "slam: warning: stopped early after {} of {} frames: the outputs cover those\n", read, frames.size());
    frames.resize(read);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  write_trajectory(out / "trajectory.txt", system.trajectory(), "orslam slam: world_from_cam of every tracked frame");
  write_trajectory(out / "keyframes.txt", system.keyframe_trajectory(), "orslam slam: world_from_cam of the keyframes");
  write_ply(out / "map.ply", system.landmark_cloud());
  const auto records = system.records();
  std::string lost = "# timestamp frame_index reason\n";
  for (const auto& r : records) {
    if (!r.tracked) lost += fmt::format("{:.6f} {} {}\n", r.timestamp, r.index, r.note.empty() ? "lost" : r.note);
  }
  write_text_file(out / "lost.txt", lost);
  const slam::SlamStats s = system.stats();
  const double duration = frames.empty() ? 0.0 : frames.back().timestamp - frames.front().timestamp;
  nlohmann::json j;
  j["frames"] = s.frames;
  j["tracked"] = s.tracked;
  j["lost"] = s.lost;
  j["keyframes"] = s.keyframes;
  j["landmarks"] = s.landmarks;
  j["loops_closed"] = s.loops_closed;
  j["relocalizations"] = s.relocalizations;
  j["tracking_ms"] = {{"median", s.tracking_ms_median}, {"p95", s.tracking_ms_p95}, {"max", s.tracking_ms_max}};
  j["tracking_cpu_ms"] = {{"median", s.tracking_cpu_ms_median}, {"p95", s.tracking_cpu_ms_p95}};
  j["wall_time_s"] = wall_s;
  j["sequence_duration_s"] = duration;
  j["real_time_factor"] = wall_s > 0 ? duration / wall_s : 0.0;
  j["mode"] = options.sequential ? "sequential" : "threaded";
  j["stopped_early"] = stopped_early;
  j["dynamic_mode"] = options.tracking.dynamic_mode;
  j["mapping"] = {{"culled_landmarks", s.mapping.culled_landmarks}, {"triangulated", s.mapping.triangulated},
                  {"fused", s.mapping.fused}, {"culled_keyframes", s.mapping.culled_keyframes},
                  {"held_keyframes", s.mapping.held_keyframes}, {"refused_keyframes", s.mapping.refused_keyframes}};
  nlohmann::json per_frame = nlohmann::json::array();
  for (const auto& r : records) {
    per_frame.push_back({{"index", r.index}, {"timestamp", r.timestamp}, {"tracked", r.tracked}, {"inliers", r.inliers},
                         {"dynamic_rejected", r.dynamic_rejected}, {"tracking_ms", r.tracking_ms}});
  }
  j["per_frame"] = per_frame;
  write_text_file(out / "stats.json", j.dump(2) + "\n");
  if (args.json) {
    nlohmann::json summary = j;
    summary.erase("per_frame");
    fmt::print("{}\n", summary.dump(2));
  } else if (!args.quiet) {
    fmt::print("slam: {} frames, {} tracked, {} lost, {} keyframes, {} landmarks, {} loops, {} relocalizations\n",
               s.frames, s.tracked, s.lost, s.keyframes, s.landmarks, s.loops_closed, s.relocalizations);
    fmt::print("tracking per frame: median {:.1f} ms, p95 {:.1f} ms, max {:.1f} ms; wall {:.1f} s ({:.2f}x real time)\n",
               s.tracking_ms_median, s.tracking_ms_p95, s.tracking_ms_max, wall_s, duration / wall_s);
  }
  return stopped_early ? cli::kStoppedEarlyStatus : 0;
}

const cli::CommandRegistration kSlam{
    "slam", "ORB-feature RGB-D SLAM on a TUM or rig sequence", [](CLI::App& sub) {
      auto args = std::make_shared<SlamArgs>();
      auto* tum = sub.add_option("--tum", args->tum, "TUM RGB-D sequence folder");
      auto* intrinsics = sub.add_option("--intrinsics", args->intrinsics, "fr1|fr2|fr3 or an intrinsics YAML file (with --tum)");
      auto* rig = sub.add_option("--rig", args->rig, "rig sequence folder");
      auto* camera = sub.add_option("--camera", args->camera, "camera name in the rig (with --rig)");
      intrinsics->needs(tum);
      camera->needs(rig);
      tum->excludes(rig);
      rig->excludes(tum);
      sub.add_option("--out", args->out, "output folder")->required();
      sub.add_option("--config", args->config, "SLAM options YAML");
      sub.add_option("--dynamic", args->dynamic, "dynamic landmark rejection: none|semantic|crf|crf+semantic");
      sub.add_flag("--sequential", args->sequential, "run the stages in order (deterministic)");
      sub.add_flag("--json", args->json, "print the statistics as JSON");
      sub.add_flag("--quiet", args->quiet, "no progress output");
      return [args]() {
        if (args->tum.empty() == args->rig.empty()) throw ConfigError("give exactly one of --tum DIR or --rig DIR");
        if (args->quiet || args->json) spdlog::set_level(spdlog::level::err);
        return run_slam(*args);
      };
    }};

}  // namespace
