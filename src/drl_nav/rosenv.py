"""Running ROS processes on loopback for tools and tests: a private master,
nodes that die with their parent, and waiting for services."""
import contextlib
import os
import signal
import socket
import subprocess
import time


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def loopback_env(port, extra=None):
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    env["ROS_HOSTNAME"] = "127.0.0.1"
    env.pop("ROS_IP", None)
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


def stop(proc, timeout=5.0):
    if proc is None or proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout)
    except (subprocess.TimeoutExpired, ProcessLookupError):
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
    import rosservice  # noqa: deferred so that importing this module needs no ROS

    deadline = time.time() + timeout
    while time.time() < deadline:
        if proc is not None and proc.poll() is not None:
            raise RuntimeError("the node serving %s exited with code %s" % (name, proc.returncode))
        try:
            if rosservice.get_service_uri(name):
                return
        except Exception:  # master not ready yet
            pass
        time.sleep(0.1)
    raise RuntimeError("service %s did not appear within %.0f s" % (name, timeout))
