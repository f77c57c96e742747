// Steps the ROS-free core as fast as it goes and prints one JSON object:
// steps/s with the state's planar scan only, and with the full cloud cast too. A third argument (scan, cloud or
// cloud_state) times that one alone, for a profiler.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "drl_nav/sim/simulator.h"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: sim_core_bench WORLD.sdf [STEPS [scan|cloud|cloud_state]]\n");
    return 2;
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 5000;
  const std::string only = argc > 3 ? argv[3] : "";
  if (!only.empty() && only != "scan" && only != "cloud" && only != "cloud_state") {
    std::fprintf(stderr, "sim_core_bench: '%s' is not scan, cloud or cloud_state\n", only.c_str());
    return 2;
  }
  try {
    drl_nav::SimConfig config, cloud_state;
    cloud_state.state.source = drl_nav::StateSource::Cloud;
    const drl_nav::World world = drl_nav::loadWorld(argv[1], config.robot.radius);
    drl_nav::Simulator sim(world, config), projected(world, cloud_state);
    std::mt19937 rng(0);
    std::uniform_real_distribution<double> v(0.0, 1.0), w(-1.5, 1.5);
    auto run = [&](bool with_cloud, drl_nav::Simulator& sim) {
      std::vector<drl_nav::CloudPoint> cloud;
      sim.reset({});
      const auto t0 = Clock::now();
      for (int i = 0; i < steps; ++i) {
        const auto& obs = sim.step(v(rng), w(rng));
        if (with_cloud) sim.cloud(cloud);
        if (obs.collision || obs.step >= 300) sim.reset({});
      }
      return steps / std::chrono::duration<double>(Clock::now() - t0).count();
    };
    if (!only.empty()) {
      const double rate = only == "scan" ? run(false, sim) : only == "cloud" ? run(true, sim) : run(false, projected);
      std::printf("{\"core_%s_steps_per_s\": %.1f}\n", only.c_str(), rate);
      return 0;
    }
    const double state_only = run(false, sim);
    const double with_cloud = run(true, sim);
    const double cloud_state_only = run(false, projected);  // the state's sectors from the projected cloud
    std::printf("{\"core_steps_per_s\": %.1f, \"core_cloud_steps_per_s\": %.1f, \"core_cloud_state_steps_per_s\": "
                "%.1f, \"obstacles\": %zu}\n", state_only, with_cloud, cloud_state_only, sim.world().obstacles.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
