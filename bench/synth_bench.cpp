// Rendering one 640x480 frame of the simulated Astra, on one core: the ray cast alone, and the whole
// frame with the sensor model, for a door (the busiest scene) and the bare building.
#include <cbostm/synth/render.hpp>
#include <cbostm/synth/world.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>

namespace {

using namespace cbostm::synth;

const World& world() {
  static const World w = standard_world();
  return w;
}

// The scene and pose of a door_101 frame at 45 deg, as render_object_frame builds them.
struct DoorView {
  Scene scene;
  Eigen::Isometry3d W_T_S;
};

DoorView door_view() {
  const World& w = world();
  const ObjectSetup& door = w.object("door_101");
  std::mt19937_64 rng(1);
  DoorView v{w.building, door.stop * w.robot("r1").R_T_S_true};
  add_object(v.scene, door, sample_state(door, "open_45", Split::test, rng), rng);
  for (const ObjectSetup& o : w.objects)
    if (o.id != door.id) add_object(v.scene, o, sample_state(o, o.labels.front(), Split::test, rng), rng);
  return v;
}

void BM_RenderDoorFrame(benchmark::State& state) {
  const DoorView v = door_view();
  const SensorModel sensor;
  std::mt19937_64 rng(2);
  std::size_t returns = 0;
  for (auto _ : state) {
    const cbostm::Frame f = render(v.scene, v.W_T_S, sensor, rng);
    returns = 0;
    for (const auto& p : f.points) returns += std::isfinite(p.z()) ? 1 : 0;
    benchmark::DoNotOptimize(returns);
  }
  if (returns < 200000) throw std::runtime_error("door frame has too few returns");
  state.counters["primitives"] = static_cast<double>(v.scene.size());
  state.counters["returns"] = static_cast<double>(returns);
}
BENCHMARK(BM_RenderDoorFrame)->Unit(benchmark::kMillisecond);

void BM_RayCastOnlyDoorFrame(benchmark::State& state) {
  const DoorView v = door_view();
  const SensorModel sensor;
  for (auto _ : state) benchmark::DoNotOptimize(render_exact_depth(v.scene, v.W_T_S, sensor));
}
BENCHMARK(BM_RayCastOnlyDoorFrame)->Unit(benchmark::kMillisecond);

void BM_RenderObjectFrameEndToEnd(benchmark::State& state) {
  std::uint64_t seed = 0;
  for (auto _ : state) {
    FrameRequest req;
    req.object = "door_101";
    req.label = "open_45";
    req.seed = ++seed;
    benchmark::DoNotOptimize(render_object_frame(world(), req));
  }
}
BENCHMARK(BM_RenderObjectFrameEndToEnd)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
