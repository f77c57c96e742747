// The mapper's accuracy and speed on the scripted cluttered-world drive, as one JSON object.
#include <cstdio>

#include "drl_nav/mapper/evaluation.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mapper_eval CLUTTERED.sdf [OCTOMAP_EVERY]\n");
    return 2;
  }
  try {
    drl_nav::SimConfig sim;
    const drl_nav::World world = drl_nav::loadWorld(argv[1], sim.robot.radius);
    const int octo = argc > 2 ? std::atoi(argv[2]) : 10;
    const auto r = drl_nav::scriptedDrive(world, sim, drl_nav::MapperConfig{}, drl_nav::clutteredLoop(), octo);
    std::printf(
        "{\"steps\": %d, \"sim_s\": %.1f, \"path_m\": %.2f, \"waypoints_reached\": %d, \"collisions\": %d, "
        "\"slam_rmse_m\": %.4f, \"slam_rmse_deg\": %.3f, \"odom_rmse_m\": %.4f, \"odom_rmse_deg\": %.3f, "
        "\"map_f1\": %.4f, \"map_precision\": %.4f, \"map_recall\": %.4f, "
        "\"mapper_update_ms\": %.4f, \"mapper_update_ms_p99\": %.4f, \"octomap_insert_ms\": %.3f}\n",
        r.steps, r.steps * sim.control_period, r.path_m, r.waypoints_reached, r.collisions, r.slam_rmse_m,
        r.slam_rmse_deg, r.odom_rmse_m, r.odom_rmse_deg, r.map.f1, r.map.precision, r.map.recall, r.update_ms_mean,
        r.update_ms_p99, r.octomap_insert_ms_mean);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
