#include "sim/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/progress.h"
#include "io/frame_list.h"
#include "io/images.h"
#include "io/rig.h"
#include "io/trajectory.h"
#include "sim/random.h"

namespace orslam::sim {
namespace {

constexpr int kBoardCols = 9;  // inner corners along board x
constexpr int kBoardRows = 6;  // inner corners along board y

struct CameraRig {
  std::string name;
  Mount mount;
  Pose cam_from_mount;  // Y, X, or the pose of a mount's second camera
  double time_offset;
};

// base, op, then the mounts' second cameras, whose frames come half a camera_time_offset
// after base's and after op's, so that every camera has timestamps of its own.
std::vector<CameraRig> rig_cameras(const SimOptions& options) {
  std::vector<CameraRig> cams = {{"base", Mount::base, cam_base_from_base(), 0.0},
                                 {"op", Mount::op, cam_op_from_op(), options.camera_time_offset}};
  if (options.base_cameras > 1) cams.push_back({"base2", Mount::base, cam_base2_from_base(), 0.0});
  if (options.op_cameras > 1) cams.push_back({"op2", Mount::op, cam_op2_from_op(), 0.0});
  for (std::size_t i = 2; i < cams.size(); ++i) cams[i].time_offset = options.camera_time_offset * (static_cast<double>(i) - 1.5);
  return cams;
}

Pose base_from_camera(const CameraRig& cam, const RobotJoints& joints) {
  return cam.mount == Mount::base ? cam.cam_from_mount.inverse()
                                  : op_from_base(joints).inverse() * cam.cam_from_mount.inverse();
}

std::vector<Eigen::Vector3d> board_corners(double square) {
  std::vector<Eigen::Vector3d> corners;
  for (int r = 0; r < kBoardRows; ++r) {
    for (int c = 0; c < kBoardCols; ++c) corners.emplace_back(c * square, r * square, 0.0);
  }
  return corners;
}

// The whole board (corners and a half-square margin) inside the image, facing the camera.
bool board_in_view(const PinholeCamera& camera, const Pose& cam_from_board, double square, double margin_px) {
  const Eigen::Vector3d normal_cam = cam_from_board.linear() * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d centre = cam_from_board * Eigen::Vector3d(4 * square, 2.5 * square, 0);
  if (normal_cam.dot(-centre.normalized()) < std::cos(55.0 * M_PI / 180.0)) return false;
  if (centre.norm() < 0.35 || centre.norm() > 1.6) return false;
  for (double x : {-0.6 * square, 8.6 * square}) {
    for (double y : {-0.6 * square, 5.6 * square}) {
      const Eigen::Vector3d p = cam_from_board * Eigen::Vector3d(x, y, 0);
      if (p.z() < 0.1 || !camera.in_image(camera.project(p), margin_px)) return false;
    }
  }
  return true;
}

// Every inner corner visible (not occluded) in a rendered view.
bool corners_unoccluded(const RenderBuffers& buffers, const PinholeCamera& camera, const Pose& cam_from_board,
                        double square) {
  for (const Eigen::Vector3d& corner : board_corners(square)) {
    const Eigen::Vector3d p = cam_from_board * corner;
    const Eigen::Vector2d uv = camera.project(p);
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) return false;
    const float z = buffers.depth.at<float>(v, u);
    if (std::abs(z - p.z()) > 0.01) return false;
  }
  return true;
}

cv::Mat render_capture(Renderer& renderer, const OrScene& scene, const std::vector<DrawItem>& items,
                       const Pose& world_from_cam, const SimOptions& options, const PinholeCamera& camera,
                       std::uint64_t key, RenderBuffers& buffers) {
  renderer.render(items, scene.materials(), scene.lighting(), world_from_cam, buffers);
  cv::Mat radiance;
  cv::resize(buffers.radiance, radiance, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
  SensorModel model = options.sensor;
  model.noise = options.calibration_noise && options.sensor.noise;
  return make_color_image(radiance, model, key);
}

}  // namespace

CalibrationPlan plan_calibration(const SimOptions& options) {
  CalibrationPlan plan;
  plan.world_from_base = planar_pose(3.8, 1.0, M_PI / 2);
  const PinholeCamera camera = options.camera();
  const double s = options.square_size;
  // Board 1 m in front of the BASE camera, turned toward both cameras; the OP
  // camera's nominal configuration looks at its centre.
  const Pose base_from_cam_base = cam_base_from_base().inverse();
  const Eigen::Vector3d centre = base_from_cam_base * Eigen::Vector3d(0, 0, 1.0);
  RobotJoints nominal;
  nominal.column_height = 1.55;
  double best = 1e9;
  for (double pitch = -0.6; pitch <= 0.6; pitch += 0.005) {
    RobotJoints j = nominal;
    j.platform_pitch = pitch;
    const Eigen::Vector3d p = cam_op_from_op() * op_from_base(j) * centre;
    const double off_axis = std::hypot(p.x(), p.y()) / p.z();
    if (p.z() > 0 && off_axis < best) best = off_axis, nominal.platform_pitch = pitch;
  }
  const Pose base_from_cam_op = op_from_base(nominal).inverse() * cam_op_from_op().inverse();
  const Eigen::Vector3d viewers = 0.5 * (base_from_cam_op.translation() + base_from_cam_base.translation());
  const Eigen::Vector3d z = (centre - viewers).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d base_R_board;
  base_R_board << x, y, z;
  base_R_board = base_R_board * Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                 Eigen::AngleAxisd(-0.09, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Pose base_from_board = make_pose(base_R_board, centre - base_R_board * Eigen::Vector3d(4 * s, 2.5 * s, 0));
  plan.world_from_board = plan.world_from_base * base_from_board;
  // Rejection sampling of joint configurations around the nominal one.
  Rng rng(options.seed * 7919 + 17);
  std::vector<Eigen::Matrix3d> accepted;
  for (int attempt = 0; attempt < 20000 && static_cast<int>(plan.configurations.size()) < options.calibration_captures;
       ++attempt) {
    RobotJoints j = nominal;
    if (attempt > 0) {
      j.column_height += rng.uniform(-0.1, 0.1);
      j.boom_yaw = rng.uniform(-0.25, 0.25);
      j.platform_yaw = rng.uniform(-0.35, 0.35);
      j.platform_pitch += rng.uniform(-0.3, 0.3);
      j.platform_roll = rng.uniform(-0.4, 0.4);
    }
    const Pose cam_from_base = cam_op_from_op() * op_from_base(j);
    if (!board_in_view(camera, cam_from_base * base_from_board, s, 12.0)) continue;
    const Eigen::Matrix3d R = cam_from_base.linear();
    bool distinct = true;
    for (const Eigen::Matrix3d& other : accepted) distinct = distinct && rotation_angle(R * other.transpose()) > 0.1;
    if (!distinct) continue;
    accepted.push_back(R);
    plan.configurations.push_back(j);
  }
  if (static_cast<int>(plan.configurations.size()) < options.calibration_captures) {
    throw DegenerateInputError(fmt::format("calibration: only {} of {} OP configurations show the whole board",
                                           plan.configurations.size(), options.calibration_captures));
  }
  return plan;
}

SimSummary simulate(const SimOptions& options, const std::filesystem::path& out_dir) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const bool calibration = options.preset == "calibration";
  const PinholeCamera camera = options.camera();
  std::filesystem::create_directories(out_dir);

  CalibrationPlan plan;
  SceneOptions scene_options;
  scene_options.texture_dir = options.texture_dir;
  scene_options.people = options.effective_people();
  scene_options.light_scale = options.light_scale();
  scene_options.square_size = options.square_size;
  if (calibration) {
    plan = plan_calibration(options);
    scene_options.checkerboard = true;
    scene_options.world_from_board = plan.world_from_board;
  }
  const OrScene scene(scene_options, options.seed);
  const RobotMotion motion = calibration ? RobotMotion::through_configurations(plan.world_from_base, plan.configurations, 1.0)
                                         : options.motion == "loop" ? RobotMotion::loop(options.loop_duration)
                                                                    : RobotMotion::docking(options.dock_duration);

  const std::vector<CameraRig> cams = rig_cameras(options);
  RigConfig rig;
  for (const CameraRig& c : cams) {
    RigCamera rc;
    rc.name = c.name;
    rc.mount = c.mount;
    rc.intrinsics.camera = camera;
    rc.intrinsics.depth_scale = 1000.0;
    rig.cameras.push_back(rc);
  }
  RigGroundTruth gt;
  gt.X_cam_op_from_op = cam_op_from_op();
  gt.Y_cam_base_from_base = cam_base_from_base();
  for (std::size_t i = 2; i < cams.size(); ++i) gt.cam_from_mount[cams[i].name] = cams[i].cam_from_mount;
  gt.marker_from_base = marker_from_base();
  if (calibration) {
    gt.board_from_base = plan.world_from_board.inverse() * plan.world_from_base;
    gt.square_size = options.square_size;
    gt.board_rows = kBoardRows;
    gt.board_cols = kBoardCols;
  }
  rig.ground_truth = gt;
  write_rig_yaml(out_dir / "rig.yaml", rig);
  SimOptions effective = options;  // the preset's defaults spelled out
  effective.frames = options.effective_frames();
  effective.people = options.effective_people();
  write_options_yaml(out_dir / "sim_config.yaml", effective);

  SimSummary summary;
  summary.cameras = static_cast<int>(cams.size());
  summary.photos_loaded = scene.photos_loaded();
  Progress progress("simulate", static_cast<std::size_t>(effective.frames) * cams.size() +
                                    (calibration ? plan.configurations.size() : 0), options.quiet);
  struct Stamped {
    double timestamp, t;
  };
  std::vector<Stamped> all_times;
  // Frames render and encode in parallel (one renderer per thread); every file is a
  // function of (seed, camera, frame) only, so the output does not depend on threads.
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  tbb::enumerable_thread_specific<Renderer> renderers([&] { return Renderer(camera); });
  for (std::size_t ci = 0; ci < cams.size(); ++ci) {
    const CameraRig& cam = cams[ci];
    const auto cam_dir = rig_camera_dir(out_dir, cam.name);
    const auto n = static_cast<std::size_t>(effective.frames);
    std::vector<StampedFile> rgb(n), depth(n), ir(n), labels(n);
    Trajectory ground_truth(n);
    for (std::size_t k = 0; k < n; ++k) {
      // Round to the microsecond written in file names, so every file agrees on the time.
      const double t = static_cast<double>(k) / options.fps + cam.time_offset;
      ground_truth[k].timestamp = std::round((options.start_time + t) * 1e6) / 1e6;
      all_times.push_back({ground_truth[k].timestamp, ground_truth[k].timestamp - options.start_time});
    }
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
        const double timestamp = ground_truth[k].timestamp;
        const double t = timestamp - options.start_time;
        const Pose world_from_base = motion.world_from_base(t);
        const RobotJoints joints = motion.joints(t);
        const Pose world_from_cam = world_from_base * base_from_camera(cam, joints);
        RenderBuffers buffers;
        renderers.local().render(scene.draw_items(t, world_from_base, joints), scene.materials(), scene.lighting(),
                                 world_from_cam, buffers);
        const std::string name = timestamp_file_name(timestamp);
        const std::uint64_t frame_key = noise_key(options.seed, ci, k);
        // Sensor images are noisy and hardly compress: stored uncompressed, they decode fast.
        constexpr PngCompression kSensor = PngCompression::none;
        write_png(cam_dir / "rgb" / name, make_color_image(buffers.radiance, options.sensor, noise_key(frame_key, 1)),
                  kSensor);
        write_png(cam_dir / "depth" / name,
                  make_depth_image(buffers.depth, buffers.cos_incidence, options.sensor, noise_key(frame_key, 2)), kSensor);
        write_png(cam_dir / "ir" / name, make_ir_image(buffers.ir, options.sensor, noise_key(frame_key, 3)), kSensor);
        write_png(cam_dir / "labels" / name, buffers.labels);
        rgb[k] = {timestamp, cam_dir / "rgb" / name};
        depth[k] = {timestamp, cam_dir / "depth" / name};
        ir[k] = {timestamp, cam_dir / "ir" / name};
        labels[k] = {timestamp, cam_dir / "labels" / name};
        ground_truth[k].pose = world_from_cam;
        progress.step();
      });
    });
    write_frame_list(cam_dir / "rgb.txt", rgb, "color images (orslam simulate)");
    write_frame_list(cam_dir / "depth.txt", depth, "depth images, uint16 mm, registered to color (orslam simulate)");
    write_frame_list(cam_dir / "ir.txt", ir, "active IR images, uint16 (orslam simulate)");
    write_frame_list(cam_dir / "labels.txt", labels, "label images, uint8 class ids (orslam simulate)");
    write_trajectory(cam_dir / "groundtruth.txt", ground_truth, "world_from_cam (world = room), orslam simulate");
  }
  // Kinematics and tracker at every camera timestamp, so each frame has its exact T_kin.
  std::sort(all_times.begin(), all_times.end(), [](const Stamped& a, const Stamped& b) { return a.timestamp < b.timestamp; });
  Trajectory kinematics, base_gt;
  for (const Stamped& s : all_times) {
    if (!kinematics.empty() && s.timestamp <= kinematics.back().timestamp) continue;
    kinematics.push_back({s.timestamp, op_from_base(motion.joints(s.t))});
    base_gt.push_back({s.timestamp, motion.world_from_base(s.t) * marker_from_base().inverse()});
  }
  write_trajectory(out_dir / "kinematics.txt", kinematics, "op_from_base (forward kinematics), orslam simulate");
  write_trajectory(out_dir / "base_groundtruth.txt", base_gt, "world_from_marker (tracker), orslam simulate");
  summary.frames = effective.frames;

  if (calibration) {
    // Captures at t = k s (the motion holds each configuration there), supersampled.
    const int ss = options.calibration_supersample;
    const PinholeCamera big = camera.scaled(camera.width * ss, camera.height * ss);
    tbb::enumerable_thread_specific<Renderer> big_renderers([&] { return Renderer(big); });
    const auto calib_dir = out_dir / "calibration";
    std::filesystem::create_directories(calib_dir);
    std::ofstream captures(calib_dir / "captures.txt");
    if (!captures) throw InputError(calib_dir / "captures.txt", "cannot be written");
    captures << "# capture_id tx ty tz qx qy qz qw (op_from_base at the capture), orslam simulate\n";
    const std::size_t n = plan.configurations.size();
    std::vector<int> base_seen(n, 0);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
        const RobotJoints& joints = plan.configurations[k];
        const auto items = scene.draw_items(static_cast<double>(k), plan.world_from_base, joints);
        RenderBuffers buffers;
        for (std::size_t ci = 0; ci < cams.size(); ++ci) {
          const Pose world_from_cam = plan.world_from_base * base_from_camera(cams[ci], joints);
          const Pose cam_from_board = world_from_cam.inverse() * plan.world_from_board;
          if (!board_in_view(camera, cam_from_board, options.square_size, 4.0)) continue;
          const cv::Mat image = render_capture(big_renderers.local(), scene, items, world_from_cam, options, camera,
                                               noise_key(options.seed, 100 + ci, k), buffers);
          if (!corners_unoccluded(buffers, big, cam_from_board, options.square_size)) continue;
          write_png(calib_dir / cams[ci].name / fmt::format("{:03d}.png", k), image);
          if (cams[ci].mount == Mount::base) base_seen[k] = 1;
        }
        progress.step();
      });
    });
    for (std::size_t k = 0; k < n; ++k) {
      const auto tq = pose_to_tq(op_from_base(plan.configurations[k]));
      captures << fmt::format("{:03d} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", k, tq[0], tq[1], tq[2],
                              tq[3], tq[4], tq[5], tq[6]);
      summary.base_captures += base_seen[k];
    }
    summary.captures = static_cast<int>(n);
  }
  progress.finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace orslam::sim
