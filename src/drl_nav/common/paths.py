"""Where the package's shipped files lie: found through rospkg (the devel or the install space), so that the
nodes and tools run from either."""
import functools
import os

import rospkg  # reads the ROS package path; it talks to no master


@functools.lru_cache(maxsize=None)
def package_root():
    return rospkg.RosPack().get_path("drl_nav")


def package_path(*parts):
    return os.path.join(package_root(), *parts)


def step_limit(world):
    """(world, limit) of a world key with an episode step limit: "corridors@1000" is corridors' episodes run to at
    most 1,000 steps (evaluate.launch max_steps:=), ("corridors", 1000); without one, (world, None) and the
    evaluation's default limit (the thesis code's 500)."""
    name, sep, limit = world.rpartition("@")
    if sep and name and limit.isdigit() and int(limit) > 0:
        return name, int(limit)
    return world, None


def world_variant(world):
    """A test world and its variant: "sparse+perturb" is sparse's episodes under config/perturb.yaml's domain
    randomisation (evaluate.launch perturb:=), ("sparse", "perturb"); a plain world is (world, ""). A step limit
    ("sparse+perturb@1000", step_limit) is not part of either."""
    world = step_limit(world)[0]
    name, sep, variant = world.rpartition("+")
    if sep and name and variant and os.path.exists(variant_file(variant)):
        return name, variant
    return world, ""


def variant_file(variant):
    return package_path("config", variant + ".yaml")


def world_files(world):
    """(world.sdf, world.episodes.yaml) of a world name in worlds/ or of a path to an SDF file (of a variant's
    world, its own)."""
    world = world_variant(world)[0]
    if world.endswith(".sdf") or "/" in world:
        return world, os.path.splitext(world)[0] + ".episodes.yaml"
    return package_path("worlds", world + ".sdf"), package_path("worlds", world + ".episodes.yaml")


def require_episodes(world):
    """The world's fixed episodes file; an OSError saying how to make it where there is none."""
    sdf, episodes = world_files(world)
    if not os.path.exists(episodes):
        raise OSError("world:=%s has no fixed episodes (%s is missing): rosrun drl_nav make_episodes %s --count 64 "
                      "writes them" % (world, episodes, sdf))
    return episodes


def executable(name):
    """A program the package builds (sim_node, world_footprint, ...): in lib/drl_nav of the devel or the install
    space, found through CMAKE_PREFIX_PATH as setup.bash sets it."""
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        candidate = os.path.join(prefix, "lib", "drl_nav", name)
        if prefix and os.access(candidate, os.X_OK):
            return candidate
    raise OSError("%s not found in lib/drl_nav of CMAKE_PREFIX_PATH: build the workspace (make build) and source "
                  "catkin_ws/devel/setup.bash" % name)
