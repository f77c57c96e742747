"""A sensor link that is worse than the simulator's: scan_relay republishes `in` on `out` late and with gaps, as a
robot's LiDAR driver over a loaded network delivers it, to test that the navigator never drives on a stale scan.
Each message keeps its stamp (the time it was taken) and leaves after a delay drawn from [~latency_min,
~latency_max] seconds, or with probability ~drop not at all; ~blackout: [start, length] pairs of seconds,
counted from the stamp of the first message it relays, during which nothing leaves. Delays are of ROS time,
slept on the wall clock divided by ~time_scale (the simulator's real-time factor): the simulator's clock only
advances once per control period. Draws are seeded by ~seed."""
import heapq
import random
import threading
import time

import rospy
import rostopic


class Relay:
    def __init__(self, latency, drop, blackout, seed, time_scale):
        self.latency, self.drop, self.blackout, self.scale = latency, drop, blackout, time_scale
        self.random = random.Random(seed)
        self.queue, self.count, self.lock = [], 0, threading.Condition()
        self.sent = self.dropped = 0
        self.first = None
        cls, _, _ = rostopic.get_topic_class(rospy.resolve_name("in"), blocking=True)
        self.pub = rospy.Publisher("out", cls, queue_size=10)
        rospy.Subscriber("in", cls, self.on_message, queue_size=10)
        threading.Thread(target=self.send, daemon=True).start()

    def dark(self, t):
        if self.first is None:
            self.first = t
        return any(start <= t - self.first < start + length for start, length in self.blackout)

    def on_message(self, msg):
        if self.random.random() < self.drop or self.dark(msg.header.stamp.to_sec()):
            self.dropped += 1
            return
        delay = self.random.uniform(*self.latency)
        with self.lock:
            self.count += 1
            heapq.heappush(self.queue, (time.monotonic() + delay / self.scale, self.count, msg))
            self.lock.notify()

    def send(self):
        while not rospy.is_shutdown():
            with self.lock:
                while not self.queue:
                    self.lock.wait(0.5)
                    if rospy.is_shutdown():
                        return
                due, _, msg = self.queue[0]
                wait = due - time.monotonic()
                if wait > 0:
                    self.lock.wait(wait)
                    continue
                heapq.heappop(self.queue)
            self.pub.publish(msg)
            self.sent += 1


def main():
    rospy.init_node("scan_relay")
    latency = (float(rospy.get_param("~latency_min", 0.05)), float(rospy.get_param("~latency_max", 0.1)))
    drop, scale = float(rospy.get_param("~drop", 0.05)), float(rospy.get_param("~time_scale", 1.0))
    blackout = [tuple(map(float, b)) for b in rospy.get_param("~blackout", [])]
    if not (0 <= latency[0] <= latency[1] and 0 <= drop < 1 and scale > 0):
        rospy.logfatal("scan_relay: need 0 <= latency_min <= latency_max, 0 <= drop < 1, time_scale > 0")
        return 2
    relay = Relay(latency, drop, blackout, int(rospy.get_param("~seed", 0)), scale)
    rospy.spin()
    rospy.loginfo("scan_relay: %d sent, %d dropped", relay.sent, relay.dropped)
    return 0
