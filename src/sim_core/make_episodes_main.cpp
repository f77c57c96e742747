// rosrun drl_nav make_episodes WORLD.sdf [--count N] [--seed S] [--min-distance D] [--max-distance D]
//                              [--max-path L] [--radius R] [--margin M] [--out FILE] [--force]
// Writes WORLD.episodes.yaml beside the world (or FILE): the fixed episodes that evaluate.launch and
// validate.launch run, each goal reachable from its start by a disc of the robot's radius.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "drl_nav/sim/episodes.h"
#include "drl_nav/sim/world.h"

namespace {

const char* kUsage =
    "usage: make_episodes WORLD.sdf [--count 64] [--seed 0] [--min-distance 1.5] [--max-distance 0 (any)]\n"
    "                     [--max-path 0 (any; 30 m is what 500 steps at 0.6 m/s cover)] [--radius 0.3]\n"
    "                     [--margin 0.2] [--out WORLD.episodes.yaml] [--force]\n";

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

double number(const std::string& flag, const char* value) {
  char* end = nullptr;
  const double v = std::strtod(value, &end);
  if (end == value || *end) throw drl_nav::WorldError(flag + " " + value + ": expected a number");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_file, out;
  bool force = false;
  drl_nav::EpisodeDrawConfig c;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::printf("%s", kUsage);
        return 0;
      }
      if (a == "--force") {
        force = true;
        continue;
      }
      if (a.rfind("--", 0) == 0) {
        if (i + 1 >= argc) throw drl_nav::WorldError(a + " needs a value");
        const char* v = argv[++i];
        if (a == "--out") out = v;
        else if (a == "--count") c.count = static_cast<int>(number(a, v));
        else if (a == "--seed") c.seed = static_cast<std::uint64_t>(number(a, v));
        else if (a == "--min-distance") c.min_distance = number(a, v);
        else if (a == "--max-distance") c.max_distance = number(a, v);
        else if (a == "--max-path") c.max_path = number(a, v);
        else if (a == "--radius") c.radius = number(a, v);
        else if (a == "--margin") c.margin = number(a, v);
        else throw drl_nav::WorldError("unknown option " + a);
        continue;
      }
      if (!world_file.empty()) throw drl_nav::WorldError("one world at a time (got " + world_file + " and " + a + ")");
      world_file = a;
    }
    if (world_file.empty()) {
      std::fprintf(stderr, "%s", kUsage);
      return 2;
    }
    if (out.empty()) {
      const auto dot = world_file.rfind('.');
      const auto slash = world_file.rfind('/');
      const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
      out = (has_ext ? world_file.substr(0, dot) : world_file) + ".episodes.yaml";
    }
    if (exists(out) && !force) throw drl_nav::WorldError(out + " exists: --force replaces it");
    const drl_nav::World world = drl_nav::loadWorld(world_file, c.radius);
    for (const auto& w : world.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const auto episodes = drl_nav::drawEpisodes(world, c);
    const std::string tmp = out + ".tmp";
    {
      std::ofstream f(tmp);
      f << drl_nav::episodesYaml(episodes, world_file, c);
      if (!f) throw drl_nav::WorldError("cannot write " + tmp);
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0) throw drl_nav::WorldError("cannot move " + tmp + " to " + out);
    // Read back as the simulator will, with its own checks.
    drl_nav::World check = world;
    check.episodes = drl_nav::loadEpisodes(out);
    drl_nav::validateEpisodes(check, c.radius);
    std::printf("make_episodes: %zu episodes of %s in %s\n", episodes.size(), world_file.c_str(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_episodes: %s\n", e.what());
    return 1;
  }
  return 0;
}
