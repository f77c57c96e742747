"""The mapper's per-scan gain, waited for by stamp: in lockstep, the gain of
a step is the MapGain whose stamp equals the step's observation stamp. Its
grid (dynamic_map), for the classical baseline and the path guide (drl_nav.ros.guide)."""
import time
import xmlrpc.client

import numpy as np
import rosgraph
import rospy
from nav_msgs.srv import GetMap, GetMapRequest, GetMapResponse
from rospy.numpy_msg import numpy_msg

from drl_nav.msg import MapGain
from drl_nav.ros.stamped import Stamped
from drl_nav.srv import ResetMapper


def wait_connected(node, topics, deadline):
    """Blocks until `node` has a live inbound connection on each topic (its slave API's bus info)."""
    master = rosgraph.Master(rospy.get_name())
    missing = set(topics)
    while missing:
        try:
            bus = xmlrpc.client.ServerProxy(master.lookupNode(node)).getBusInfo(rospy.get_name())[2]
            live = {c[4] for c in bus if c[2] == "i" and (len(c) < 6 or c[5])}
            missing = set(topics) - live
        except (rosgraph.MasterError, OSError):
            pass
        if missing and time.monotonic() > deadline:
            raise RuntimeError("%s is not connected to %s" % (node, ", ".join(sorted(missing))))
        if missing:
            time.sleep(0.02)


class MapperClient:
    def __init__(self, ns="/mapper", timeout=30.0, keep=256):
        self._gains = Stamped(ns + "/gain", MapGain, "mapper gain for the scan", keep)
        rospy.wait_for_service(ns + "/reset", timeout)
        self._reset = rospy.ServiceProxy(ns + "/reset", ResetMapper, persistent=True)
        # Wall time: in lockstep, sim time stands still until someone steps.
        deadline = time.monotonic() + timeout
        self._gains.wait_connected(deadline)
        # A message published before the mapper's subscriber has connected is lost, and in
        # lockstep nothing comes again: wait until the mapper hears the scans and tf.
        wait_connected(ns, [rospy.resolve_name("scan"), "/tf"], deadline)

    def gain(self, stamp, timeout=5.0):
        """The MapGain of the scan stamped `stamp`; blocks until it arrives."""
        return self._gains.get(stamp, timeout)

    def reset(self):
        """Clears the maps for a new episode; returns how long that took (ms)."""
        res = self._reset()
        self._gains.clear()
        return res.duration_ms

    def close(self):
        self._gains.close()
        self._reset.close()


class MapReader:
    """The mapper's grid as it stands (nav_msgs/GetMap on dynamic_map, the SLAM map as of the last scan)."""

    def __init__(self, map_service="/dynamic_map", timeout=30.0):
        class NumpyGetMap:
            """GetMap whose response's cells arrive as one numpy array: rospy's tuple of one int per cell
            (160,000 for a 20 m map) took ~10 ms to unpack and convert, and the path guide reads the map every
            second, the baseline every step."""
            _type, _md5sum = GetMap._type, GetMap._md5sum
            _request_class, _response_class = GetMapRequest, numpy_msg(GetMapResponse)

        rospy.wait_for_service(map_service, timeout)
        self.get_map = rospy.ServiceProxy(map_service, NumpyGetMap, persistent=True)

    def grid(self):
        """(occupancy, rows along y, read-only; resolution; origin) of the map."""
        m = self.get_map().map
        return (np.asarray(m.data, np.int8).reshape(m.info.height, m.info.width), m.info.resolution,
                (m.info.origin.position.x, m.info.origin.position.y))
