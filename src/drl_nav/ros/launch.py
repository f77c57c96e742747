"""Running ROS processes on loopback for the grid, tools and tests: a private master on a free port, nodes and
launches in process groups of their own, one way to stop them, and waiting for services. Nothing here imports
rospy: the grid and the tools that start ROS processes do not talk to ROS themselves."""
import contextlib
import os
import random
import signal
import socket
import subprocess
import time

import rosgraph  # the master's API: asking it needs no rospy


LOOPBACK_LIBRARY = "libdrl_nav_loopback.so"  # src/loopback: wildcard binds go to loopback


# Masters' ports come from below the kernel's ephemeral range: a port the kernel handed out (bind to 0) is free
# again the moment it is returned, and every node of a running grid takes its XML-RPC and TCPROS ports from that
# range, so one of them could take a master's port in the second before roslaunch binds it. Ray's workers use
# 10002-19999 by default, hence the floor.
PORT_FLOOR = 20000


def _ephemeral_low():
    try:
        with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
            return int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return 32768


def free_port(rng=random.SystemRandom()):
    """A loopback TCP port nobody listens on now, for a private master, drawn below the ephemeral range (the
    kernel's own pick where that range leaves no room)."""
    low = _ephemeral_low()
    for _ in range(100 if low > PORT_FLOOR + 100 else 0):
        port = rng.randrange(PORT_FLOOR, low)
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
            return port
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def loopback_env(port, extra=None):
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    # localhost (not 127.0.0.1): so roscpp binds TCPROS and UDPROS to loopback; its XML-RPC server the launches'
    # preload keeps there (src/loopback).
    env["ROS_HOSTNAME"] = "localhost"
    env.pop("ROS_IP", None)
    # The launches preload it into the nodes they declare; roslaunch's own rosout and the master are started
    # before that, and get it from here.
    if LOOPBACK_LIBRARY not in env.get("LD_PRELOAD", "").split():
        env["LD_PRELOAD"] = " ".join([LOOPBACK_LIBRARY] + env.get("LD_PRELOAD", "").split())
    # Debian's torch and numpy start an OpenBLAS thread pool that fights the simulator for the two cores.
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    env.update(extra or {})
    return env


def _wait_for_port(port, timeout, proc):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc.poll() is not None:
            raise RuntimeError("rosmaster exited with code %s before it listened on port %d" % (proc.returncode, port))
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.05)
    raise RuntimeError("rosmaster did not listen on 127.0.0.1:%d within %.0f s" % (port, timeout))


def stop(proc, grace=5.0):
    """Ends a child started in a process group of its own as Ctrl-C in its terminal would: SIGINT to the group
    (roslaunch shuts its nodes down; a trainer has its checkpoint to resume from), SIGKILL after grace seconds."""
    if proc is None or proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(grace)
    except ProcessLookupError:
        pass
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


@contextlib.contextmanager
def ros_master(port=None, quiet=True):
    """A private rosmaster on 127.0.0.1; sets this process's ROS env while it runs."""
    port = port or free_port()
    env = loopback_env(port)
    out = subprocess.DEVNULL if quiet else None
    proc = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env, stdout=out, stderr=out,
                            start_new_session=True)
    saved = {k: os.environ.get(k) for k in ("ROS_MASTER_URI", "ROS_HOSTNAME", "ROS_IP")}
    try:
        _wait_for_port(port, 20.0, proc)
        os.environ.update({k: v for k, v in env.items() if k in ("ROS_MASTER_URI", "ROS_HOSTNAME")})
        os.environ.pop("ROS_IP", None)
        yield port
    finally:
        stop(proc)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def start_node(cmd, log_path=None, cpu=None):
    """Starts a node in its own process group; `cpu` pins it to one core."""
    out = open(log_path, "w") if log_path else subprocess.DEVNULL
    preexec = (lambda: os.sched_setaffinity(0, {cpu})) if cpu is not None else None
    return subprocess.Popen(cmd, env=loopback_env(int(os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1])),
                            stdout=out, stderr=subprocess.STDOUT, start_new_session=True, preexec_fn=preexec)


def wait_for_service(name, proc=None, timeout=30.0):
    """Blocks until the master knows the service `name`; raises if proc (its node) exits first."""
    master = rosgraph.Master("/drl_nav_wait_for_service")
    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc is not None and proc.poll() is not None:
            raise RuntimeError("the node serving %s exited with code %s" % (name, proc.returncode))
        try:
            if master.lookupService(name):
                return
        except (rosgraph.MasterError, OSError):  # not registered yet, or the master not up yet
            pass
        time.sleep(0.1)
    raise RuntimeError("service %s did not appear within %.0f s" % (name, timeout))


def start_launch(args, out, preexec_fn=None, extra_env=None, prefix=()):
    """roslaunch drl_nav <args> on a master of its own (loopback, a free port), output to `out`, in a process
    group of its own, which stop() ends: a Ctrl-C meant for the caller reaches each child once, through it.
    preexec_fn: run in the child before roslaunch starts; extra_env: variables its nodes get (a DISPLAY); prefix: a
    command that runs roslaunch (a cluster task's guard)."""
    port = free_port()
    return subprocess.Popen(list(prefix) + ["roslaunch", "-p", str(port), "drl_nav"] + args,
                            env=loopback_env(port, extra_env), stdout=out, stderr=subprocess.STDOUT,
                            start_new_session=True, preexec_fn=preexec_fn)


def wait_launch(proc, grace=60.0):
    """Waits for a child; stopped itself (Ctrl-C, SIGTERM), it stops the child before it goes. roslaunch escalates
    to SIGKILL of its nodes within about 20 s, so grace leaves it the time."""
    try:
        return proc.wait()
    except BaseException:
        stop(proc, grace)
        raise
