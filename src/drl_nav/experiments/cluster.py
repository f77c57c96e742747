"""The grid's trainings, validations and evaluations as Ray tasks, on this machine or on a cluster.

Each task takes one CPU (and memory) and starts its own private ROS master on a free loopback port of the node
that runs it (drl_nav.ros.launch). A run's directory lives where its task runs: on the head (the node the grid's
driver is connected to, which holds --runs) in place, elsewhere in a scratch folder that is filled from the head's
copy when the task starts and sent back to it at every checkpoint and when the task ends (drl_nav.experiments.sync),
unless --shared-runs says that --runs is the same folder on every node. A node that dies loses the steps since the
last checkpoint it sent: Ray runs the task again on another node (up to --retries times), which takes up from the
head's copy. Ray is imported here only, and only by the grid's commands: make demo and make results need none.
"""
import contextlib
import os
import shutil
import subprocess
import sys
import tempfile
import time

from drl_nav.common.paths import package_path
from drl_nav.experiments import sync
from drl_nav.experiments.pipeline import start_evaluation, train_command
from drl_nav.ros.launch import start_launch, stop

RAY_VERSION = "2.61.0"
RETRIES = 3
SYNC_POLL_S = 1.0
EVALUATION_SYNC_S = 30.0  # an evaluation's validation rows and test worlds, sent while it runs
STOP_GRACE_S = 60
# What a training holds (simulator, mapper, torch, the replay buffer) and an evaluation (simulator, mapper,
# planner, one agent), with room: Ray places no more tasks on a node than its memory takes.
TRAIN_MEMORY = 1536 * 2 ** 20
EVALUATE_MEMORY = 1024 * 2 ** 20


def venv_python():
    """The project's virtual environment (make venv), or DRL_NAV_VENV's: Debian's packages and Ray from PyPI."""
    # The source tree's root: the devel space's package folder links its package.xml there.
    source = os.path.dirname(os.path.realpath(package_path("package.xml")))
    venv = os.environ.get("DRL_NAV_VENV") or os.path.join(source, ".venv")
    return os.path.join(venv, "bin", "python")


def import_ray(argv):
    """Ray, from this interpreter or else by starting the command again in the project's venv (rosrun starts
    Debian's /usr/bin/python3, which has no Ray); a SystemExit saying how to install it where neither has it."""
    try:
        import ray
        return ray
    except ImportError:
        python = venv_python()
        venv = os.path.dirname(os.path.dirname(python))
        # Its python links to /usr/bin/python3: the venv is told by the prefix it runs with.
        if os.path.exists(python) and os.path.abspath(sys.prefix) != os.path.abspath(venv):
            os.execv(python, [python] + list(argv))
        raise SystemExit("experiments: the grid runs on Ray, which %s does not have: `make venv` installs ray==%s "
                         "into %s (or set DRL_NAV_VENV to a venv made with --system-site-packages that has it)"
                         % (sys.executable, RAY_VERSION, venv))


def keep_loopback():
    """Ray turns a loopback address into the machine's network one (services.resolve_ip_for_localhost), so that
    a cluster on one machine (the local Ray, the tests', the bench's) would listen on the network and be reached
    there: here a loopback address stays as given. Nodes of a real cluster name their own addresses."""
    import ray._private.services as services
    services.resolve_ip_for_localhost = lambda host: host


# `ray start` with keep_loopback(): the nodes of a cluster on this machine alone (tests, bench).
RAY_START = ("import sys; from drl_nav.experiments.cluster import keep_loopback; keep_loopback(); "
             "from ray.scripts.scripts import main; sys.argv[0] = 'ray'; sys.exit(main())")


def start_node(head_port, temp_dir, cpus=1, node_manager_port=None, timeout=180):
    """A node of a Ray cluster on loopback: the head (node_manager_port None) on head_port, keeping its files in
    temp_dir, or a node joining it whose raylet listens on node_manager_port (so that it can be found and killed).
    Each holds `cpus` CPUs and a small object store."""
    args = ["start", "--node-ip-address=127.0.0.1", "--num-cpus=%d" % cpus, "--object-store-memory=%d" % 2 ** 27,
            "--disable-usage-stats"]
    if node_manager_port is None:
        args += ["--head", "--port=%d" % head_port, "--include-dashboard=false", "--temp-dir=" + temp_dir]
    else:
        args += ["--address=127.0.0.1:%d" % head_port, "--node-manager-port=%d" % node_manager_port]
    env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0")
    if node_manager_port is None:
        # Ray 2.61 authenticates every cluster by a token, and `ray start --head` refuses to make one (the other
        # nodes would need it): on one machine every node reads the same file (~/.ray/auth_token, or
        # RAY_AUTH_TOKEN_PATH's), which `ray get-auth-token --generate` writes where there is none yet, as the
        # local Ray's ray.init does. It prints the token: kept out of every log.
        ray_cli(["get-auth-token", "--generate"], env, timeout)
    ray_cli(args, env, timeout)


def ray_cli(args, env, timeout):
    p = subprocess.run([venv_python(), "-c", RAY_START] + args, env=env, capture_output=True, text=True,
                       timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError("ray %s failed:\n%s" % (" ".join(args), (p.stdout + p.stderr)[-3000:]))


def node_processes(marker):
    """The pids of this machine's processes whose command line holds marker (a cluster's temp dir: every process
    of its nodes names it; a raylet's --node_manager_port=N)."""
    out = []
    for pid in os.listdir("/proc"):
        if pid.isdigit() and int(pid) != os.getpid():
            try:
                with open("/proc/%s/cmdline" % pid, "rb") as f:
                    if marker.encode() in f.read():
                        out.append(int(pid))
            except OSError:
                continue
    return out


def kill_processes(marker):
    import signal
    for pid in node_processes(marker):
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)


def _child_setup():
    """In a task's child (the guard below), before exec. A Ray worker runs with SIGINT blocked, and a blocked
    signal stays blocked across exec, down to roslaunch and its nodes: stop()'s SIGINT would wait there until the
    SIGKILL, and the trainer would never write its checkpoint. So the mask is cleared and SIGINT and SIGTERM take
    their default action (the guard, roslaunch and the nodes install their own). Then a SIGTERM when the Ray worker
    dies, which the guard turns into the SIGINT a stop would send."""
    import ctypes
    import signal
    signal.pthread_sigmask(signal.SIG_SETMASK, set())
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, signal.SIG_DFL)
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


# The task's child, between the Ray worker and the launch (or `experiments evaluate`), which it runs as its own
# child and waits for. A worker whose raylet has died SIGKILLs its children as it goes: roslaunch, killed so,
# leaves its master, simulator and trainer running, and a training that nobody watches goes on writing into the
# run that the task's next attempt resumes. Its launch has this guard's death as PDEATHSIG SIGINT instead, which
# roslaunch meets as a Ctrl-C: it stops its nodes and the trainer writes its checkpoint. The SIGTERM of
# _child_setup (the worker died first) is passed on as that SIGINT; a SIGINT to the process group (stop()) reaches
# the launch by itself, so the guard only waits. Its exit code is the launch's (128 + N for a signal N).
GUARD = r"""
import ctypes, signal, subprocess, sys
def child():
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGINT)  # PR_SET_PDEATHSIG
signal.signal(signal.SIGINT, lambda *_: None)
launch = subprocess.Popen(sys.argv[1:], preexec_fn=child)
signal.signal(signal.SIGTERM, lambda *_: launch.send_signal(signal.SIGINT))
rc = launch.wait()
sys.exit(rc if rc >= 0 else 128 - rc)
"""


def guard_prefix():
    """The command line that runs a task's child under the guard."""
    return [sys.executable, "-c", GUARD]


def scratch_folder(runs, node_id):
    """Where a node other than the head keeps its copies of the runs of --runs while it trains or evaluates them."""
    base = os.environ.get("DRL_NAV_SCRATCH") or os.path.join(tempfile.gettempdir(), "drl_nav_runs")
    return os.path.join(base, node_id[:12], os.path.abspath(runs).strip("/").replace("/", "_"))


def _write_inputs(folder, inputs):
    """The reward and training configurations a new run starts from and the domain randomisation every start
    gives the simulator, as files on this node."""
    paths = {}
    for key, text in inputs.items():
        if text is not None:
            paths[key] = os.path.join(folder, key + ".yaml")
            with open(paths[key], "w") as f:
                f.write(text)
    return paths


def run_stage(store, head_node, kind, name, job, shared):
    """One training or evaluation on whichever node Ray chose (a Ray task's body): claims the run, brings the
    head's copy here, runs it, sends it back. Returns {"returncode", "node_ip", "superseded"}."""
    import ray
    context = ray.get_runtime_context()
    node_id, node_ip = context.get_node_id(), ray.util.get_node_ip_address()
    token = ray.get(store.claim.remote(name, kind, node_id, node_ip))
    in_place = shared or node_id == head_node
    root = job["runs"] if in_place else scratch_folder(job["runs"], node_id)
    os.makedirs(root, exist_ok=True)
    if not in_place:
        sync.replace(root, name, ray.get(store.get.remote(name)))
    sent = sync.listing(root, name)
    scratch_inputs = tempfile.mkdtemp(prefix="drl_nav_inputs_")
    log = open(os.path.join(root, name + (".train.log" if kind == "train" else ".evaluate.log")), "a")
    if kind == "train":
        inputs = _write_inputs(scratch_inputs, job["inputs"])
        args = train_command(os.path.join(root, name), job["algorithm"], job["reward"], job["seed"], job["steps"],
                             job["world"], job["guidance"], inputs.get("rewards", ""), inputs.get("config", ""),
                             job["device"], inputs.get("perturb", ""))
        buffers = sorted(n for n in os.listdir(os.path.join(root, name)) if n.startswith("buffer_")) \
            if any(a.startswith("resume:=") for a in args) else []
        # On a line of its own: the last attempt's progress bar ended without one.
        log.write(("\n" if log.tell() else "") + "[experiments] %s on %s (%s), attempt %s\n" % (
            "resume from %s" % buffers[-1] if buffers else "new", node_ip, node_id[:12], token))
        log.flush()
        proc = start_launch(args, log, preexec_fn=_child_setup, prefix=guard_prefix())
    else:
        proc = start_evaluation(root, name, job["steps"], log, job["test_worlds"], job["validation_worlds"],
                                preexec_fn=_child_setup, prefix=guard_prefix(),
                                baseline_state_source=job.get("baseline_state_source", "scan"))

    def push():
        nonlocal sent
        changed, keep = sync.snapshot(root, name, sent)
        if changed or set(keep) != set(sent):
            if not ray.get(store.put.remote(name, token, changed, keep)):
                return False
            sent = keep
        return True

    stamp, pushed_at, superseded = sync.checkpoint_stamp(root, name), time.time(), False
    try:
        while proc.poll() is None:
            time.sleep(SYNC_POLL_S)
            if in_place:
                continue
            now_stamp = sync.checkpoint_stamp(root, name)
            due = now_stamp != stamp if kind == "train" else time.time() - pushed_at >= EVALUATION_SYNC_S
            if due:
                log.flush()
                if not push():
                    superseded = True  # a later attempt owns the run: this one is a node cut off and back
                    stop(proc, STOP_GRACE_S)
                    break
                stamp, pushed_at = now_stamp, time.time()
    except BaseException:  # cancelled (the grid stopped): stop as Ctrl-C would, keep what it got to
        stop(proc, STOP_GRACE_S)
        log.close()
        if not in_place:
            push()
        raise
    finally:
        shutil.rmtree(scratch_inputs, ignore_errors=True)
    log.close()
    if not in_place and not superseded and push():
        sync.remove(root, name)  # the head has it all: the node's copy would only fill its disk
    ray.get(store.finish.remote(name, token, proc.returncode))
    return {"returncode": proc.returncode, "node_ip": node_ip, "superseded": superseded}


class Task:
    """A task's handle as the scheduler holds a process: poll() is None until it ends, then its exit code (-1
    where Ray gave up on it: its retries spent); stop() cancels it as a Ctrl-C would."""

    def __init__(self, ray, ref, name):
        self.ray, self.ref, self.name = ray, ref, name
        self.returncode, self.error = None, None

    def poll(self):
        if self.returncode is None and self.ray.wait([self.ref], timeout=0)[0]:
            try:
                self.returncode = self.ray.get(self.ref)["returncode"]
            except self.ray.exceptions.RayError as e:
                self.returncode, self.error = -1, str(e).strip().splitlines()[0]
        return self.returncode

    def stop(self, grace=STOP_GRACE_S):
        if self.poll() is None:
            self.ray.cancel(self.ref)
            self.ray.wait([self.ref], timeout=grace)


class Cluster:
    """The grid's view of Ray: a local Ray of `jobs` CPUs, or the cluster at `address`; the head's RunStore; and
    the tasks. A context manager: on leaving it, the local Ray is shut down (a cluster goes on)."""

    def __init__(self, runs, address="", jobs=1, shared=False, retries=RETRIES, gpus_per_run=0.0, argv=()):
        self.ray = import_ray(argv or sys.argv)
        self.runs, self.address, self.jobs, self.shared = os.path.abspath(runs), address, jobs, shared
        self.retries, self.gpus_per_run = retries, gpus_per_run

    def __enter__(self):
        ray = self.ray
        connect(ray, self.address, self.jobs)
        os.makedirs(self.runs, exist_ok=True)
        self.head = ray.get_runtime_context().get_node_id()
        on_head = ray.util.scheduling_strategies.NodeAffinitySchedulingStrategy(self.head, soft=False)
        self.store = ray.remote(sync.RunStore).options(num_cpus=0, scheduling_strategy=on_head).remote(
            self.runs, self.head)
        self.stage = ray.remote(run_stage)
        return self

    def __exit__(self, *exc):
        self.ray.shutdown()

    def capacity(self):
        """Tasks the cluster can run at once: its CPUs now (a node that died no longer counts)."""
        return max(1, int(self.ray.cluster_resources().get("CPU", 0)))

    def _submit(self, kind, name, job, **resources):
        ref = self.stage.options(num_cpus=1, max_retries=self.retries, retry_exceptions=False, **resources).remote(
            self.store, self.head, kind, name, dict(job, runs=self.runs), self.shared)
        return Task(self.ray, ref, name)

    def train(self, name, algorithm, reward, seed, steps, world, guidance, rewards_file="", config_file="",
              perturb_file=""):
        def text(path):
            if not path:
                return None
            with open(path) as f:
                return f.read()
        # Ray gives a task that asked for GPUs its own in CUDA_VISIBLE_DEVICES: the learner's cuda is one of them.
        job = dict(algorithm=algorithm, reward=reward, seed=seed, steps=steps, world=world, guidance=guidance,
                   inputs={"rewards": text(rewards_file), "config": text(config_file), "perturb": text(perturb_file)},
                   device="cuda" if self.gpus_per_run else "cpu")
        extra = {"num_gpus": self.gpus_per_run} if self.gpus_per_run else {}
        return self._submit("train", name, job, memory=TRAIN_MEMORY, **extra)

    def evaluate(self, name, steps, test_worlds, validation_worlds, baseline_state_source="scan"):
        return self._submit("evaluate", name, dict(steps=steps, test_worlds=list(test_worlds),
                                                   validation_worlds=list(validation_worlds),
                                                   baseline_state_source=baseline_state_source),
                            memory=EVALUATE_MEMORY)

    def progress(self, line, eta_s):
        self.store.progress.remote(line, eta_s)


def connect(ray, address, jobs=1):
    """The driver joins the cluster at address, or starts a local Ray of `jobs` CPUs on loopback. No usage report
    goes out, and the tasks' output stays in their logs."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    common = dict(include_dashboard=False, log_to_driver=False, configure_logging=False)
    keep_loopback()
    if address:
        ray.init(address=address, **common)
    else:
        # "local": a Ray of its own; without it ray.init joins any cluster it finds running on this machine (a
        # test's, the bench's, another grid's).
        ray.init(address="local", num_cpus=jobs, _node_ip_address="127.0.0.1", **common)


def cluster_view(address):
    """`experiments status`'s lines on the cluster at address: each node, alive or not, and its CPUs in use."""
    ray = import_ray(sys.argv)
    connect(ray, address)
    try:
        total, free = ray.cluster_resources(), ray.available_resources()
        lines = ["Ray at %s: %d of %d CPUs in use" % (address, total.get("CPU", 0) - free.get("CPU", 0),
                                                     total.get("CPU", 0))]
        for n in ray.nodes():
            lines.append("- node %s (%s): %s, %d CPUs" % (n["NodeManagerAddress"], n["NodeID"][:12],
                                                        "alive" if n["Alive"] else "dead",
                                                        n.get("Resources", {}).get("CPU", 0)))
        return lines
    finally:
        ray.shutdown()

