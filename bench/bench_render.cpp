// Rendering speed of the simulator (issue 3: >= 20 frames/s per camera at 640 x 480
// on one core). Reports frames/s of the rasterizer alone and of a full camera frame
// (render + colour/depth/IR sensor models), on the dynamic scene with 3 people.
#include <benchmark/benchmark.h>

#include "sim/motion.h"
#include "sim/scene.h"
#include "sim/sensor.h"
#include "sim/sim_options.h"

namespace {

using namespace orslam;
using namespace orslam::sim;

struct Fixture {
  SimOptions options;
  std::unique_ptr<OrScene> scene;
  RobotMotion motion = RobotMotion::docking(12.0);
  explicit Fixture(int people) {
    options.width = 640;
    options.height = 480;
    SceneOptions so;
    so.texture_dir = std::filesystem::path(ORSLAM_BENCH_SHARED_DATA) / "textures";
    so.people = people;
    scene = std::make_unique<OrScene>(so, 1);
  }
};

void render_frames(benchmark::State& state, bool sensors) {
  static Fixture fixture(3);
  Renderer renderer(fixture.options.camera());
  RenderBuffers buffers;
  const SensorModel model;
  int k = 0;
  for (auto _ : state) {
    const double t = (k++ % 300) / 30.0;
    const Pose world_from_base = fixture.motion.world_from_base(t);
    const RobotJoints joints = fixture.motion.joints(t);
    const Pose world_from_cam = world_from_base * op_from_base(joints).inverse() * cam_op_from_op().inverse();
    renderer.render(fixture.scene->draw_items(t, world_from_base, joints), fixture.scene->materials(),
                    fixture.scene->lighting(), world_from_cam, buffers);
    if (sensors) {
      benchmark::DoNotOptimize(make_color_image(buffers.radiance, model, 1));
      benchmark::DoNotOptimize(make_depth_image(buffers.depth, buffers.cos_incidence, model, 2));
      benchmark::DoNotOptimize(make_ir_image(buffers.ir, model, 3));
    }
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Render640x480(benchmark::State& state) { render_frames(state, false); }
void BM_RenderWithSensors640x480(benchmark::State& state) { render_frames(state, true); }

BENCHMARK(BM_Render640x480)->Unit(benchmark::kMillisecond)->Iterations(60)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_RenderWithSensors640x480)->Unit(benchmark::kMillisecond)->Iterations(60)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
