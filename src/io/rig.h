#pragma once
// Rig sequences, orslam's multi-camera format (DESIGN.md "Data formats"):
//   rig.yaml, kinematics.txt, base_groundtruth.txt, cameras/<name>/{rgb,depth,ir,labels}.txt
//   with the images and groundtruth.txt, and calibration/ for calibration captures.
// Every camera folder is itself a TUM RGB-D sequence.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/intrinsics.h"
#include "io/trajectory.h"
#include "io/tum_sequence.h"

namespace orslam {

enum class Mount { base, op };

struct RigCamera {
  std::string name;
  CameraIntrinsics intrinsics;  // depth_scale 1000 (mm) in orslam's own sequences
  Mount mount = Mount::base;
};

// Poses under calibration: (estimated) or ground_truth: (synthetic data). X and Y
// place the first camera on their mount (rig.yaml order, as orslam calibrate takes
// them); a rig with more than one camera on a mount gives the others a pose of their
// own under `cameras:` (name: cam_from_mount, the camera from its mount's link: the
// robot base, or the OP link at T_kin).
struct RigExtrinsics {
  std::optional<Pose> X_cam_op_from_op;
  std::optional<Pose> Y_cam_base_from_base;
  std::map<std::string, Pose> cam_from_mount;
  // The pose that places a camera on this mount: X for op, Y for base.
  const std::optional<Pose>& of_mount(Mount mount) const {
    return mount == Mount::op ? X_cam_op_from_op : Y_cam_base_from_base;
  }
  bool empty() const { return !X_cam_op_from_op && !Y_cam_base_from_base && cam_from_mount.empty(); }
};

// Where `camera` sits on its mount: its own cam_from_mount entry, else X (op) or Y (base)
// when it is the first camera of `cameras` on that mount. nullopt otherwise; `why`
// (when given) then says what is missing.
std::optional<Pose> camera_on_mount(const RigExtrinsics& extrinsics, const std::vector<RigCamera>& cameras,
                                    const RigCamera& camera, std::string* why = nullptr);

// InputError naming `path` when a `<where>.cameras` entry names no camera of the rig
// (a typo would leave the pose unused).
void check_camera_names(const RigExtrinsics& extrinsics, const std::vector<RigCamera>& cameras,
                        const std::filesystem::path& path, const std::string& where);

struct RigGroundTruth : RigExtrinsics {
  std::optional<Pose> marker_from_base;
  std::optional<Pose> board_from_base;  // calibration captures
  std::optional<double> square_size;    // metres
  std::optional<int> board_rows;        // inner corners along y (e.g. 6)
  std::optional<int> board_cols;        // inner corners along x (e.g. 9)
};

// Label ids fixed by DESIGN.md.
enum LabelId : int {
  kBackground = 0,
  kOrTable = 1,
  kHuman = 2,
  kCeilingLight = 3,
  kMayoStand = 4,
  kSterileTable = 5,
  kPatientSideCart = 6,
  kOtherEquipment = 7,
};
std::map<int, std::string> default_classes();

struct RigConfig {
  std::vector<RigCamera> cameras;
  std::map<int, std::string> classes = default_classes();
  RigExtrinsics calibration;
  std::optional<RigGroundTruth> ground_truth;

  // Throws ConfigError naming the camera when absent.
  const RigCamera& camera(const std::string& name) const;
  // Throws ConfigError when no class has that name.
  int class_id(const std::string& name) const;
};

RigConfig read_rig_yaml(const std::filesystem::path& path);
// The `calibration:` poses of a YAML file (a rig.yaml that `orslam calibrate --out`
// wrote): calibrate once, run every sequence of the rig with it.
struct RigCalibrationFile {
  RigExtrinsics poses;
  std::vector<RigCamera> cameras;  // the cameras it calibrated, where it lists them (a rig.yaml copy)
};
// InputError naming the file when it holds no pose.
RigCalibrationFile read_rig_calibration(const std::filesystem::path& path);
void write_rig_yaml(const std::filesystem::path& path, const RigConfig& config);
// InputError naming `path` unless `theirs` (the cameras a calibration was made for) are
// the rig's: the same names on the same mounts in the same order, since X and Y place the
// first camera on each mount.
void check_same_cameras(const std::vector<RigCamera>& rig, const std::vector<RigCamera>& theirs,
                        const std::filesystem::path& path);

struct RigCameraStream {
  RigCamera camera;
  std::vector<RgbdFrame> frames;  // rgb+depth associated; ir/labels by nearest timestamp where present
  Trajectory ground_truth;        // world_from_cam; empty when unknown
};

struct RigSequence {
  std::filesystem::path dir;
  RigConfig config;
  Trajectory kinematics;         // op_from_base(t); empty when the file is absent
  Trajectory base_ground_truth;  // world_from_marker; empty when unknown
  std::vector<RigCameraStream> streams;  // in rig.yaml order

  const RigCameraStream& stream(const std::string& camera_name) const;
};

// Reads rig.yaml, kinematics.txt and every camera's lists (not the images).
RigSequence open_rig_sequence(const std::filesystem::path& dir);

// check_first_frames (tum_sequence.h) of the camera's frames against its rig.yaml size.
void check_first_frame(const RigCameraStream& stream);

// Paths inside a rig sequence.
std::filesystem::path rig_camera_dir(const std::filesystem::path& dir, const std::string& camera_name);

}  // namespace orslam
