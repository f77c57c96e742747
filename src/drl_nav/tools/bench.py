"""Performance figures of drl_nav as one JSON line (a benchmark, not a test).

    rosrun drl_nav bench [--steps N] [--world train]

core_steps_per_s           the ROS-free core alone (physics, planar scan, odometry)
mapper_update_ms(_p99)     grid + scan matcher per scan, on the scripted cluttered drive (ROS-free)
octomap_insert_ms          one full cloud into the OctoMap, same drive
slam_rmse_m/_deg, odom_rmse_m/_deg, map_f1   the mapper's accuracy on that drive
map_f1_movers10, map_precision_movers10  the same drive among 10 movers, the map scored against the static
                           geometry (its precision falls by the cells the movers left occupied)
lockstep_steps_per_s       lockstep steps from drl_nav.ros.sim_client, as training steps (the simulator's step
                           socket), training configuration (state scan only; nothing subscribed), sim and client
                           on one core
lockstep_2core_steps_per_s the same with sim and client free to use both cores
lockstep_service_2core_steps_per_s  the same through the ~step service (rospy's service call)
lockstep_cloud_steps_per_s step round trips with the full 16-ring cloud published to a subscriber
lockstep_cloud_state_steps_per_s  lockstep_2core's run with the state's sectors from the projected cloud
                           (state/source: cloud), just after it; cloud_state_share_of_scan: the ratio of the two;
                           core_cloud_state_steps_per_s: the core alone so
lockstep_movers20_steps_per_s  lockstep_2core's run in the same world with 20 movers of every behaviour added
                           (drl_nav_movers), just after it; movers20_share_of_static: the ratio of the two
                           (goal >= 0.8); core_movers20_steps_per_s: the core alone in that world
lockstep_meshes_steps_per_s  lockstep_2core's run in the same world with each obstacle's box collision (not the
                           walls: boxes longer than 4 m) a binary STL of about 2,000 triangles (mesh_triangles in
                           all), beside lockstep_boxes_steps_per_s, the boxes timed between the mesh runs, in 3
                           back-to-back rounds; meshes_share_of_boxes: the median of the rounds' ratios (goal >=
                           0.7; each round's in meshes_shares), the rates their runs' medians;
                           core_meshes_steps_per_s: the core alone in that world.
                           lockstep_mesh_walls_steps_per_s / mesh_walls_share_of_boxes (_shares): the same with the
                           walls meshes too (mesh_walls_triangles), every ray then walking a hierarchy
step_latency_ms_mean/_p99  per-step round trip in the training configuration
cloud_ms                   cast and publish of one full cloud, from the cloud run
train_env_steps_per_s      NavEnv steps through ROS (sim + mapper + dense reward), random actions
updates_per_s              gradient updates per second for each algorithm, batch 256, 256x256 networks,
                           one torch thread (learner's updates_256x256_batch256, kept under its old name)
learner                    drl_nav.tools.bench_learner: this machine's matrix-multiply GFLOP/s (torch, one
                           thread), and per algorithm at the training config's sizes and at 256x256 / batch 256:
                           updates/s, MFLOP per update, and the share of the matrix-multiply rate that makes;
                           with --peers, Stable-Baselines3's SAC update timed in turns with ours
train_launch_steps_per_s   roslaunch drl_nav train.launch (SAC, dense reward: simulator, mapper and learner
                           together, the training config's sizes), steps per second once it learns
lockstep_share_of_core     lockstep_2core_steps_per_s / the core's rate measured just before and after it: how
                           much of the core's rate gets through ROS (lockstep_service_share_of_core: the service's)

--peers PYTHON: the interpreter of a venv that has Stable-Baselines3 beside Debian's torch, for example
    /usr/bin/python3 -m venv --system-site-packages ~/sb3
    ~/sb3/bin/pip install --no-deps stable-baselines3==2.3.2 gymnasium==0.29.1 cloudpickle farama-notifications
    apt-get install python3-pandas
    rosrun drl_nav bench --peers ~/sb3/bin/python
--cluster: instead of the above, drl_nav.tools.bench_cluster's figures: the wall time of one small grid
    (config/train_tiny.yaml, 2 algorithms x 2 seeds) on a Ray cluster of one single-CPU node and of two, on this
    machine (cluster_grid_1node_s, cluster_grid_2nodes_s), and their ratio, cluster_speedup_2nodes (goal >= 1.8).
    Needs make venv.
plan_ms                    one global plan (costmap and Dijkstra potential) across a 20 x 20 m map of 5 cm
                           cells with 40 boxes: the path guide and the baseline make one every second
"""
import argparse
import json
import os
import shutil
import subprocess
import tempfile
import time

import numpy as np
import rospy
import yaml
from sensor_msgs.msg import PointCloud2

from drl_nav.common import files
from drl_nav.common.paths import executable, package_path
from drl_nav.planning.costmap import CostMap
from drl_nav.planning.params import PlannerParams
from drl_nav.planning.potential import Potential
from drl_nav.rl.config import load_train_file
from drl_nav.rl.env import NavEnv
from drl_nav.rl.rewards import Reward, load_config
from drl_nav.ros import launch as rosenv
from drl_nav.ros.mapper_client import MapperClient
from drl_nav.ros.sim_client import SimClient
from drl_nav.tools.bench_cluster import cluster_figures
from drl_nav.tools.bench_learner import learner_figures


def devel_lib():
    # catkin's devel space puts executables beside the package's libraries.
    return os.path.dirname(executable("sim_node"))


def lockstep_run(libdir, world, steps, cloud, cpu, log_dir, use_socket=True, state="scan"):
    cmd = [os.path.join(libdir, "sim_node"), "__name:=sim", "_world:=" + world, "_lockstep:=true",
           "_lidar/publish_cloud:=%s" % ("true" if cloud else "false"), "_state/source:=" + state]
    node = rosenv.start_node(cmd, os.path.join(log_dir, "bench_sim_%s.log" % ("cloud" if cloud else "state")), cpu)
    try:
        rosenv.wait_for_service("/sim/step", node)
        received = [0]
        sub = None
        if cloud:
            sub = rospy.Subscriber("/velodyne_points", PointCloud2, lambda m: received.__setitem__(0, received[0] + 1),
                                   queue_size=1000)
            deadline = time.time() + 10
            while sub.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.05)
        client = SimClient("/sim", use_socket=use_socket)
        rng = np.random.default_rng(0)
        actions = np.column_stack([rng.uniform(0, 1, steps), rng.uniform(-1.5, 1.5, steps)])
        client.reset(seed=0)
        lat = np.empty(steps)
        t0 = time.perf_counter()
        for i in range(steps):
            a = time.perf_counter()
            obs = client.step(actions[i, 0], actions[i, 1])
            lat[i] = time.perf_counter() - a
            if obs.collision or obs.step >= 500:
                client.reset()
        total = time.perf_counter() - t0
        client.close()
        if sub is not None:
            time.sleep(0.5)
            sub.unregister()
        return {"steps_per_s": steps / total, "lat": lat, "clouds": received[0]}
    finally:
        rosenv.stop(node)


def movers_world(world_file, folder, count=20):
    """The world with `count` movers of every behaviour added, written into `folder`."""
    with open(world_file) as f:
        text = f.read()
    plugin = ("<plugin name='drl_nav_movers' filename='drl_nav_movers'><count>%d</count><region>-9.2 -9.2 9.2 9.2"
              "</region><shape>mixed</shape><size>0.15 0.3</size><speed>0.2 1.2</speed><behaviour>bounce patrol "
              "pedestrian</behaviour></plugin>" % count)
    path = os.path.join(folder, "movers%d.sdf" % count)
    files.write_text(path, text.replace("</world>", plugin + "</world>"))
    return path


def box_triangles(size, triangles=2000):
    """A box of `size` centred on its origin as about `triangles` triangles ([T, 3, 3]): each face a grid of
    near-square quads (a long wall's are not slivers, which no mesh exporter makes)."""
    size = np.asarray(size, dtype=float)
    area = 2 * (size[0] * size[1] + size[1] * size[2] + size[2] * size[0])
    cell = np.sqrt(2 * area / triangles)
    div = np.maximum(1, np.ceil(size / cell - 1e-9)).astype(int)
    tris = []
    for k in range(3):
        a, b = (k + 1) % 3, (k + 2) % 3
        for side in (-0.5, 0.5):
            ua, ub = np.linspace(-0.5, 0.5, div[a] + 1) * size[a], np.linspace(-0.5, 0.5, div[b] + 1) * size[b]
            grid = np.zeros((div[a] + 1, div[b] + 1, 3))
            grid[..., k] = side * size[k]
            grid[..., a], grid[..., b] = np.meshgrid(ua, ub, indexing="ij")
            p00, p10, p11, p01 = grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]
            first, second = (p00, p10, p11), (p00, p11, p01)
            if side < 0:  # outward winding on both sides
                first, second = (p00, p11, p10), (p00, p01, p11)
            tris.append(np.stack(first, axis=2).reshape(-1, 3, 3))
            tris.append(np.stack(second, axis=2).reshape(-1, 3, 3))
    return np.concatenate(tris)


def write_binary_stl(path, triangles):
    """Binary STL (80-byte header, count, then normal, three vertices and a 2-byte attribute per triangle)."""
    e1, e2 = triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
    normals = np.cross(e1, e2)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    record = np.zeros(len(triangles), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["n"], record["v"] = normals, triangles
    with open(path, "wb") as f:
        f.write(b"drl_nav bench box".ljust(80, b" "))
        f.write(np.uint32(len(triangles)).tobytes())
        f.write(record.tobytes())


WALL_LENGTH = 4.0  # m: a box longer than this is a wall to mesh_world(walls=False)


def mesh_world(world_file, folder, triangles=2000, walls=True):
    """The world with each of its box collisions replaced by a binary STL of the same box, of about `triangles`
    triangles, written into `folder`: the same layout, so that its lockstep rate beside the boxes' is the price
    of the mesh path alone. Returns the path and the total of triangles."""
    import xml.etree.ElementTree as ET
    tree = ET.parse(world_file)
    os.makedirs(os.path.join(folder, "meshes"), exist_ok=True)
    total = 0
    collided = {c.find("geometry") for c in tree.getroot().iter("collision")}  # not the visuals' geometries
    for i, geometry in enumerate(tree.getroot().iter("geometry")):
        box = geometry.find("box")
        if box is None or geometry not in collided:
            continue
        size = [float(v) for v in box.find("size").text.split()]
        if not walls and max(size) > WALL_LENGTH:
            continue
        mesh = box_triangles(size, triangles)
        name = "box_%d.stl" % i
        write_binary_stl(os.path.join(folder, "meshes", name), mesh)
        total += len(mesh)
        geometry.remove(box)
        ET.SubElement(ET.SubElement(geometry, "mesh"), "uri").text = "meshes/" + name
    path = os.path.join(folder, os.path.basename(world_file))
    tree.write(path)
    return path, total


MESH_ROUNDS = 3


def mesh_figures(libdir, world, world_file, steps, log_dir, rounds=MESH_ROUNDS):
    """The meshed layouts beside the boxes, in `rounds` back-to-back rounds of the three lockstep runs: one run's
    rate wanders by a tenth from one to the next on this machine, so each share is the median of the rounds'
    shares (each round's, in `*_shares`, shows the spread), and each rate the median of its runs."""
    with tempfile.TemporaryDirectory() as folder, tempfile.TemporaryDirectory() as walled:
        meshed, triangles = mesh_world(world_file, folder, walls=False)
        all_meshed, all_triangles = mesh_world(world_file, walled)
        rates = {"meshes": [], "mesh_walls": [], "boxes": []}
        for _ in range(rounds):
            for key, target in (("meshes", meshed), ("boxes", world), ("mesh_walls", all_meshed)):
                rates[key].append(lockstep_run(libdir, target, steps, False, None, log_dir)["steps_per_s"])
        core = core_rate(libdir, meshed, steps)
    shares = {key: [a / b for a, b in zip(rates[key], rates["boxes"])] for key in ("meshes", "mesh_walls")}
    return {
        "lockstep_meshes_steps_per_s": round(float(np.median(rates["meshes"])), 1),
        "lockstep_boxes_steps_per_s": round(float(np.median(rates["boxes"])), 1),
        "lockstep_mesh_walls_steps_per_s": round(float(np.median(rates["mesh_walls"])), 1),
        "meshes_share_of_boxes": round(float(np.median(shares["meshes"])), 3),
        "mesh_walls_share_of_boxes": round(float(np.median(shares["mesh_walls"])), 3),
        "meshes_shares": [round(x, 3) for x in shares["meshes"]],
        "mesh_walls_shares": [round(x, 3) for x in shares["mesh_walls"]],
        "core_meshes_steps_per_s": round(core, 1),
        "mesh_triangles": triangles, "mesh_walls_triangles": all_triangles,
    }


def core_rate(libdir, world_file, steps):
    return json.loads(subprocess.check_output([os.path.join(libdir, "sim_core_bench"), world_file,
                                               str(steps)]).decode())["core_steps_per_s"]


def train_launch_steps_per_s(log_dir, steps=1500, timeout=300):
    """Steps per second of a real train.launch (SAC, dense reward, the shipped config's sizes), measured over
    `steps` steps once the random-action phase has ended, from the rows its trainer logs; the launch is stopped
    there."""
    run_dir = tempfile.mkdtemp(prefix="drl_nav_bench_", dir=log_dir)
    config = os.path.join(run_dir, "config_override.yaml")
    start = 500
    with open(config, "w") as f:
        yaml.safe_dump({"start_steps": start, "eval_every": 0, "checkpoint_every": 0, "steps": 10 ** 6}, f)
    updates = os.path.join(run_dir, "run", "updates.csv")
    with open(os.path.join(log_dir, "bench_train_launch.log"), "w") as out:
        launch = rosenv.start_launch(["train.launch", "algorithm:=sac", "reward:=dense", "config:=" + config,
                                      "run_dir:=" + os.path.join(run_dir, "run")], out)
        try:
            marks, deadline = [], time.monotonic() + timeout
            while time.monotonic() < deadline and launch.poll() is None:
                rows = files.read_csv(updates)
                if rows:
                    done = int(rows[-1]["total_steps"])
                    if not marks and done >= start + 200:
                        marks.append((time.monotonic(), done))
                    elif marks and done >= marks[0][1] + steps:
                        return (done - marks[0][1]) / (time.monotonic() - marks[0][0])
                time.sleep(0.1)
            raise RuntimeError("train.launch did not train %d steps within %d s (see %s)" % (steps, timeout, out.name))
        finally:
            rosenv.stop(launch, grace=20)
            shutil.rmtree(run_dir, ignore_errors=True)


def plan_ms(n=20):
    """Median time of one global plan, as PathGuide and ClassicalPlanner make it, on a seeded map."""
    res, rng = 0.05, np.random.default_rng(0)
    occ = np.zeros((400, 400), np.int8)
    occ[:2, :] = occ[-2:, :] = occ[:, :2] = occ[:, -2:] = 100
    for _ in range(40):
        (r, c), (h, w) = rng.integers(20, 370, 2), rng.integers(10, 30, 2)
        occ[r:r + h, c:c + w] = 100
    params, times = PlannerParams(), []
    for _ in range(n):
        t0 = time.perf_counter()
        Potential(CostMap(occ, res, (-10.0, -10.0), params), (9.0, 9.0), (-9.0, -9.0))
        times.append(time.perf_counter() - t0)
    return 1000.0 * float(np.median(times))


def env_steps_per_s(libdir, log_dir, steps):
    sim = rosenv.start_node([os.path.join(libdir, "sim_node"), "__name:=sim", "_world:=train", "_lockstep:=true",
                             "_lidar/publish_cloud:=false"], os.path.join(log_dir, "bench_env_sim.log"))
    mapper = rosenv.start_node([os.path.join(libdir, "mapper_node"), "__name:=mapper", "_octomap/enabled:=false"],
                               os.path.join(log_dir, "bench_env_mapper.log"))
    try:
        rosenv.wait_for_service("/sim/step", sim)
        rosenv.wait_for_service("/mapper/reset", mapper)
        reward = Reward("dense", load_config())
        env = NavEnv(SimClient("/sim"), reward, MapperClient("/mapper"), max_steps=300)
        rng = np.random.default_rng(0)
        env.reset(seed=0)
        t0 = time.perf_counter()
        for i in range(steps):
            _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2))
            if terminated or truncated:
                env.reset(seed=i)
        return steps / (time.perf_counter() - t0)
    finally:
        rosenv.stop(mapper)
        rosenv.stop(sim)


def peers(python, n):
    """peer_ratio in the interpreter that has Stable-Baselines3, this package on its path."""
    code = ("import json; from drl_nav.tools.bench_learner import peer_ratio; "
            "print(json.dumps(peer_ratio((256, 256), 256, %d)))" % n)
    p = subprocess.run([python, "-c", code], capture_output=True, text=True)
    if p.returncode != 0:
        return "%s could not time Stable-Baselines3: %s" % (python, (p.stderr.strip().splitlines() or ["?"])[-1])
    return json.loads(p.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--world", default="train")
    ap.add_argument("--log-dir", default=os.environ.get("ROS_LOG_DIR", "/tmp"))
    ap.add_argument("--peers", default="", metavar="PYTHON",
                    help="an interpreter that can import Stable-Baselines3 (see above): time its SAC update too")
    ap.add_argument("--updates", type=int, default=60, help="updates per timed learner figure")
    ap.add_argument("--cluster", action="store_true", help="only the grid on one Ray node against two (see above)")
    args = ap.parse_args()
    if args.cluster:
        print(json.dumps(cluster_figures()))
        return

    libdir = devel_lib()
    world_file = package_path("worlds", args.world + ".sdf")
    core = json.loads(subprocess.check_output([os.path.join(libdir, "sim_core_bench"), world_file,
                                               str(args.steps)]).decode())
    core_before = core["core_steps_per_s"]
    out = {"world": args.world, "steps": args.steps, "core_steps_per_s": round(core["core_steps_per_s"], 1),
           "core_cloud_steps_per_s": round(core["core_cloud_steps_per_s"], 1),
           "core_cloud_state_steps_per_s": round(core["core_cloud_state_steps_per_s"], 1)}
    cluttered = package_path("worlds", "cluttered.sdf")
    mapping = json.loads(subprocess.check_output([os.path.join(libdir, "mapper_eval"), cluttered, "5"]).decode())
    out.update({k: mapping[k] for k in ("mapper_update_ms", "mapper_update_ms_p99", "octomap_insert_ms", "slam_rmse_m",
                                        "slam_rmse_deg", "odom_rmse_m", "odom_rmse_deg", "map_f1")})
    # The same drive among 10 movers, the map scored against the static geometry: what the movers leave behind.
    with tempfile.TemporaryDirectory() as folder:
        among = json.loads(subprocess.check_output([os.path.join(libdir, "mapper_eval"),
                                                    movers_world(cluttered, folder, 10), "0"]).decode())
    out.update({"map_f1_movers10": among["map_f1"], "map_precision_movers10": among["map_precision"],
                "map_precision": mapping["map_precision"]})
    with rosenv.ros_master():
        rospy.init_node("drl_nav_bench", anonymous=True, disable_signals=True)
        os.sched_setaffinity(0, {0})
        one = lockstep_run(libdir, args.world, args.steps, False, 0, args.log_dir)
        os.sched_setaffinity(0, set(range(os.cpu_count())))
        # The machine's speed drifts: the core is timed again between the lockstep runs, for the shares.
        two = lockstep_run(libdir, args.world, args.steps, False, None, args.log_dir)
        with tempfile.TemporaryDirectory() as folder:
            crowded = movers_world(world_file, folder)
            movers20 = lockstep_run(libdir, crowded, args.steps, False, None, args.log_dir)
            out["core_movers20_steps_per_s"] = round(core_rate(libdir, crowded, args.steps), 1)
        out.update(mesh_figures(libdir, args.world, world_file, args.steps, args.log_dir))
        cloud_state = lockstep_run(libdir, args.world, args.steps, False, None, args.log_dir, state="cloud")
        core_between = core_rate(libdir, world_file, args.steps)
        service = lockstep_run(libdir, args.world, args.steps, False, None, args.log_dir, use_socket=False)
        cloud_steps = max(500, args.steps // 5)
        cloud = lockstep_run(libdir, args.world, cloud_steps, True, None, args.log_dir)
        out["train_env_steps_per_s"] = round(env_steps_per_s(libdir, args.log_dir, max(500, args.steps // 2)), 1)
        rospy.signal_shutdown("bench done")
    out.update({
        "lockstep_steps_per_s": round(one["steps_per_s"], 1),
        "lockstep_2core_steps_per_s": round(two["steps_per_s"], 1),
        "lockstep_cloud_steps_per_s": round(cloud["steps_per_s"], 1),
        "lockstep_movers20_steps_per_s": round(movers20["steps_per_s"], 1),
        "lockstep_cloud_state_steps_per_s": round(cloud_state["steps_per_s"], 1),
        "cloud_state_share_of_scan": round(cloud_state["steps_per_s"] / two["steps_per_s"], 3),
        "movers20_share_of_static": round(movers20["steps_per_s"] / two["steps_per_s"], 3),
        "clouds_received": cloud["clouds"],
        "cloud_ms": round(1000.0 * (1.0 / cloud["steps_per_s"] - 1.0 / two["steps_per_s"]), 3),
        "step_latency_ms_mean": round(1000.0 * float(one["lat"].mean()), 4),
        "step_latency_ms_p99": round(1000.0 * float(np.percentile(one["lat"], 99)), 4),
    })
    out["train_launch_steps_per_s"] = round(train_launch_steps_per_s(args.log_dir, 300 if args.steps < 1000 else 1500),
                                            1)
    beside = (core_before + core_between) / 2
    out["lockstep_service_2core_steps_per_s"] = round(service["steps_per_s"], 1)
    out["lockstep_share_of_core"] = round(two["steps_per_s"] / beside, 3)
    out["lockstep_service_share_of_core"] = round(service["steps_per_s"] / beside, 3)
    shipped = load_train_file(package_path("config", "train.yaml"))
    out["learner"] = learner_figures((shipped.hidden, shipped.batch_size), args.updates)
    out["updates_per_s"] = {a: f["updates_per_s"] for a, f in out["learner"]["updates_256x256_batch256"].items()
                            if isinstance(f, dict)}
    if args.peers:
        out["learner"]["peers"] = peers(args.peers, args.updates)
    out["plan_ms"] = round(plan_ms(), 2)
    print(json.dumps(out))

