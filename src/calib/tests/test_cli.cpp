// `orslam calibrate` end to end through the binary: results and bad-input messages.
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calib/synthetic.h"
#include "io/rig.h"
#include "synthetic_rig.h"
#include "core/testing/process_scratch.h"

namespace orslam::calib {
namespace {

const std::filesystem::path& tmp() { return test::process_scratch("calib_cli"); }
const std::string kFranka = std::string(ORSLAM_SHARED_DATA) + "/handeye_franka_eye_in_hand";

struct CliRun {
  int code = 0;
  std::string out;  // stdout and stderr
};

CliRun run(const std::string& args) {
  // One log per test: CTest may run this file's tests in parallel processes.
  const auto log = tmp() / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".out.txt");
  const int status = std::system(fmt::format("{} {} > {} 2>&1", ORSLAM_BINARY, args, log.string()).c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {WEXITSTATUS(status), s.str()};
}

// The JSON object printed by --json (the output is only that object).
nlohmann::json json_of(const CliRun& r) { return nlohmann::json::parse(r.out); }

void write_pairs(const std::filesystem::path& path, const HandEyeData& data) {
  std::ofstream f(path);
  f << "# base_from_flange tq, cam_from_board tq\n";
  for (std::size_t i = 0; i < data.board_from_cam.size(); ++i) {
    const auto a = pose_to_tq(data.hand_from_base[i].inverse());
    const auto b = pose_to_tq(data.board_from_cam[i].inverse());
    for (double v : a) f << fmt::format("{:.17g} ", v);
    for (double v : b) f << fmt::format("{:.17g} ", v);
    f << "\n";
  }
}

Pose pose_of(const nlohmann::json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  return pose_from_tq(v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
}

TEST(CalibrateCli, FrankaJson) {
  const CliRun r = run(fmt::format("calibrate handeye --captures {0} --intrinsics {0}/franka_camera.xml --json", kFranka));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j["mode"], "eye_in_hand");
  EXPECT_EQ(j["flange_from_cam"].size(), 7u);
  EXPECT_EQ(j["residuals"].size(), 8u);
  EXPECT_LT(j["mean_pnp_rms_px"].get<double>(), 0.6);
  EXPECT_TRUE(j.contains("base_from_board"));
}

TEST(CalibrateCli, PairsRecoverTheTruthAndRefine) {
  std::mt19937 rng(21);
  const SyntheticHandEye s = simulate_hand_eye(rng, 10, nullptr);
  write_pairs(tmp() / "pairs.txt", s.data);
  for (const char* extra : {"", "--refine", "--method all"}) {
    const CliRun r = run(fmt::format("calibrate handeye --pairs {} --json {}", (tmp() / "pairs.txt").string(), extra));
    ASSERT_EQ(r.code, 0) << r.out;
    const PoseResidual e = pose_error(pose_of(json_of(r)["flange_from_cam"]), s.cam_from_hand.inverse());
    EXPECT_LT(e.translation_mm, 1e-4) << extra;
    EXPECT_LT(e.rotation_deg, 1e-6) << extra;
  }
}

TEST(CalibrateCli, EyeToHandPairs) {
  // Camera fixed on the base, board on the flange: cam_from_board_i = cam_from_base * base_from_flange_i * flange_from_board.
  std::mt19937 rng(8);
  const SyntheticHandEye s = simulate_hand_eye(rng, 8, nullptr);  // reuse its random robot poses
  const Pose base_from_cam = make_pose(so3_exp(Eigen::Vector3d(0.3, 2.5, -0.2)), Eigen::Vector3d(1.2, -0.4, 0.9));
  const Pose flange_from_board = make_pose(so3_exp(Eigen::Vector3d(0.1, 0.0, 0.4)), Eigen::Vector3d(0.0, 0.05, 0.12));
  HandEyeData data;  // written by write_pairs as base_from_flange = hand_from_base^-1, cam_from_board = board_from_cam^-1
  for (const Pose& flange_from_base : s.data.hand_from_base) {
    data.hand_from_base.push_back(flange_from_base);
    data.board_from_cam.push_back((base_from_cam.inverse() * flange_from_base.inverse() * flange_from_board).inverse());
  }
  write_pairs(tmp() / "pairs_to_hand.txt", data);
  const CliRun r = run(fmt::format("calibrate handeye --eye-to-hand --pairs {} --json", (tmp() / "pairs_to_hand.txt").string()));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = json_of(r);
  EXPECT_EQ(j["mode"], "eye_to_hand");
  EXPECT_LT(pose_error(pose_of(j["base_from_cam"]), base_from_cam).translation_mm, 1e-4);
  EXPECT_LT(pose_error(pose_of(j["flange_from_board"]), flange_from_board).translation_mm, 1e-4);
}

TEST(CalibrateCli, RigWritesCalibrationAndResiduals) {
  const auto dir = tmp() / "rig";
  const testing::SyntheticRigTruth truth = testing::write_synthetic_rig(dir, {.captures = 6});
  const CliRun r = run(fmt::format("calibrate --rig {} --method all --out {}", dir.string(), (tmp() / "out_rig.yaml").string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("error against ground truth"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("daniilidis"), std::string::npos) << r.out;
  const RigConfig out = read_rig_yaml(tmp() / "out_rig.yaml");
  ASSERT_TRUE(out.calibration.X_cam_op_from_op && out.calibration.Y_cam_base_from_base);
  EXPECT_LT(pose_error(*out.calibration.X_cam_op_from_op, truth.X_cam_op_from_op).translation_mm, 1.0);
  EXPECT_LT(pose_error(*out.calibration.Y_cam_base_from_base, truth.Y_cam_base_from_base).translation_mm, 1.5);
  std::ifstream residuals(tmp() / "out_rig_residuals.json");
  const nlohmann::json j = nlohmann::json::parse(residuals);
  EXPECT_EQ(j["captures"].size(), 6u);
  EXPECT_EQ(j["methods"].size(), 6u);
  EXPECT_TRUE(j.contains("error_vs_ground_truth"));
}

// A second BASE camera (orslam simulate --base-cameras 2): calibrate gives it a pose of
// its own, printed per capture, written under calibration.cameras and in the residuals.
TEST(CalibrateCli, RigWithASecondBaseCameraGivesItsOwnPose) {
  const auto dir = tmp() / "rig_three";
  const auto config = tmp() / "three_cameras.yaml";
  std::ofstream(config) << "calibration_captures: 15\ntexture_dir: " << ORSLAM_SHARED_DATA << "/textures\n";
  const CliRun sim = run(fmt::format("simulate --preset calibration --frames 1 --width 640 --height 480 --seed 5 "
                                     "--base-cameras 2 --quiet --config {} --out {}", config.string(), dir.string()));
  ASSERT_EQ(sim.code, 0) << sim.out;
  const auto out_file = tmp() / "three_rig.yaml";
  const CliRun r = run(fmt::format("calibrate --rig {} --out {}", dir.string(), out_file.string()));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("camera 'base2' on mount base through board_from_base"), std::string::npos) << r.out;
  const RigConfig out = read_rig_yaml(out_file);
  ASSERT_EQ(out.calibration.cam_from_mount.count("base2"), 1u);
  const PoseResidual e = pose_error(out.calibration.cam_from_mount.at("base2"), out.ground_truth->cam_from_mount.at("base2"));
  EXPECT_LT(e.translation_mm, 3.0);
  EXPECT_LT(e.rotation_deg, 0.2);
  std::ifstream residuals(tmp() / "three_rig_residuals.json");
  const nlohmann::json j = nlohmann::json::parse(residuals);
  EXPECT_EQ(j["cameras"]["base2"]["mount"], "base");
  EXPECT_GE(j["cameras"]["base2"]["captures"].size(), 3u);
  EXPECT_TRUE(j["error_vs_ground_truth"].contains("base2"));
}

TEST(CalibrateCli, BadInputMessages) {
  struct Case {
    std::string args, message;
  };
  {
    std::ofstream(tmp() / "short.txt") << "0 0 0 0 0 0 1\n";
  }
  std::mt19937 rng(3);
  write_pairs(tmp() / "two_pairs.txt", simulate_hand_eye(rng, 2, nullptr).data);
  const std::vector<Case> cases = {
      {"calibrate", "needs --rig DIR"},
      {"calibrate --rig /nonexistent/rig --out x.yaml", "/nonexistent/rig/rig.yaml: file not found"},
      {"calibrate handeye", "exactly one of --captures LIST and --pairs FILE"},
      {fmt::format("calibrate handeye --captures {0} --intrinsics {0}/franka_camera.xml --board 9by6", kFranka),
       "COLSxROWS"},
      {fmt::format("calibrate handeye --captures {}", kFranka), "needs --intrinsics FILE"},
      {"calibrate handeye --pairs " + (tmp() / "short.txt").string(), "short.txt:1: expected 14 numbers"},
      {"calibrate handeye --pairs " + (tmp() / "two_pairs.txt").string(), "at least 3 usable captures"},
      {fmt::format("calibrate handeye --pairs {} --method kabsch", (tmp() / "two_pairs.txt").string()),
       "unknown hand-eye method 'kabsch'"},
      {fmt::format("calibrate handeye --captures {0} --intrinsics {0}/franka_camera.xml --board 7x5", kFranka),
       "at least 3 usable captures, got 0"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
}

}  // namespace
}  // namespace orslam::calib
