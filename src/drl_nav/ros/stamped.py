"""Messages kept by stamp and waited for: in lockstep, what a step produced (the mapper's gain, the scan) carries
the stamp of the step's observation, and arrives on its own thread some time after the step returns."""
import threading
import time

import rospy


class Stamped:
    """The last `keep` messages of a topic, by their stamp (msg.stamp, else msg.header.stamp)."""

    def __init__(self, topic, kind, what, keep=256):
        self._cond = threading.Condition()
        self._by_stamp, self._order, self._keep, self._what = {}, [], keep, what
        self._sub = rospy.Subscriber(topic, kind, self._on_message, queue_size=100, tcp_nodelay=True)

    def wait_connected(self, deadline):
        """Blocks until a publisher is connected: in lockstep, what is published before is lost for good."""
        while self._sub.get_num_connections() == 0:
            if time.monotonic() > deadline:
                raise RuntimeError("no connection to %s" % self._sub.resolved_name)
            time.sleep(0.01)

    def _on_message(self, msg):
        stamp = msg.stamp if hasattr(msg, "stamp") else msg.header.stamp
        with self._cond:
            self._by_stamp[stamp] = msg
            self._order.append(stamp)
            while len(self._order) > self._keep:
                self._by_stamp.pop(self._order.pop(0), None)
            self._cond.notify_all()

    def get(self, stamp, timeout=5.0):
        """The message stamped `stamp`; blocks until it arrives."""
        with self._cond:
            if not self._cond.wait_for(lambda: stamp in self._by_stamp, timeout):
                raise TimeoutError("no %s at %.3f s within %.1f s" % (self._what, stamp.to_sec(), timeout))
            return self._by_stamp[stamp]

    def clear(self):
        with self._cond:
            self._by_stamp.clear()
            self._order.clear()

    def close(self):
        self._sub.unregister()
