"""A thin client of the simulator's lockstep services. Where the simulator also serves its step on a Unix socket
(its ~step_socket_path parameter, drl_nav/sim/step_socket.h), step() goes through it: the same step and the same
StepObservation bytes as the ~step service's, with about half the service call's overhead (rosrun drl_nav bench)."""
import socket
import struct

import rospy
from geometry_msgs.msg import Pose2D

from drl_nav.msg import StepObservation
from drl_nav.srv import Reset, ResetRequest, Step

REQUEST = struct.Struct("<dd")
REPLY_HEAD = struct.Struct("<BI")


class SimRefused(RuntimeError):
    """The simulator refused a step or reset; the message says why."""


class SimClient:
    def __init__(self, ns="/sim", timeout=30.0, use_socket=True):
        rospy.wait_for_service(ns + "/step", timeout)
        rospy.wait_for_service(ns + "/reset", timeout)
        # Persistent connections: a fresh TCP connection per call would cost more than the step.
        self._step = rospy.ServiceProxy(ns + "/step", Step, persistent=True)
        self._reset = rospy.ServiceProxy(ns + "/reset", Reset, persistent=True)
        self._socket = self._connect(rospy.get_param(ns + "/step_socket_path", "")) if use_socket else None
        self._buffer = bytearray(4096)

    @staticmethod
    def _connect(path):
        """The simulator's step socket, or None where it serves none (or a stale parameter names a gone one)."""
        if not path:
            return None
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            s.connect(path)
        except OSError:
            s.close()
            return None
        return s

    @property
    def via_socket(self):
        return self._socket is not None

    def reset(self, start=None, goal=None, seed=None, max_goal_distance=0.0, state_source=""):
        """start: (x, y, yaw) or None to draw; goal: (x, y) or None, drawn within max_goal_distance
        when > 0; seed: reseeds every stream; state_source: scan or cloud from now on ("": as it was)."""
        req = ResetRequest()
        req.max_goal_distance = float(max_goal_distance)
        req.state_source = state_source
        req.random_start = start is None
        if start is not None:
            req.start = Pose2D(*start)
        req.random_goal = goal is None
        if goal is not None:
            req.goal_x, req.goal_y = goal
        req.reseed = seed is not None
        req.seed = seed or 0
        res = self._reset(req)
        if not res.success:
            raise SimRefused(res.message)
        return res.observation

    def step(self, linear, angular):
        if self._socket is not None:
            return self._socket_step(float(linear), float(angular))
        res = self._step(float(linear), float(angular))
        if not res.success:
            raise SimRefused(res.message)
        return res.observation

    def _socket_step(self, linear, angular):
        self._socket.sendall(REQUEST.pack(linear, angular))
        # The reply comes in one write, and almost always in one read.
        got = self._receive(0, REPLY_HEAD.size)
        ok, n = REPLY_HEAD.unpack_from(self._buffer)
        got = self._receive(got, REPLY_HEAD.size + n)
        payload = bytes(self._buffer[REPLY_HEAD.size:REPLY_HEAD.size + n])
        if not ok:
            raise SimRefused(payload.decode(errors="replace"))
        return StepObservation().deserialize(payload)

    def _receive(self, got, at_least):
        """Reads into the buffer until it holds at_least bytes; returns how many it holds."""
        if len(self._buffer) < at_least:
            self._buffer.extend(bytes(at_least - len(self._buffer)))
        while got < at_least:
            k = self._socket.recv_into(memoryview(self._buffer)[got:], len(self._buffer) - got)
            if k == 0:
                raise ConnectionError("the simulator closed its step socket")
            got += k
        return got

    def close(self):
        self._step.close()
        self._reset.close()
        if self._socket is not None:
            self._socket.close()
