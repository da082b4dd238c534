#!/usr/bin/env python3
"""A `simulate` bag played back into a visualizer started without ~scenario: the rails carry
the bag scenario's alignment irregularity (the bag's latched scenario message), and without
that message they carry only the elastic displacement."""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from visualization_msgs.msg import MarkerArray

MOTION_SCALE = 50.0
HALF_CONTACT_DISTANCE_M = 0.7465  # the visualizer's default


class PlaybackTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_playback_scenario", anonymous=True)
        cls.tmp = tempfile.mkdtemp(prefix="vtd_playback_")
        simulate = rospy.get_param("~simulate")
        cls.bag = os.path.join(cls.tmp, "run.bag")
        # The rails are drawn 15 m beyond the end wheelsets, so they reach into the first
        # 50 m alignment wave (A = 10 mm) by more than a quarter wavelength.
        subprocess.run([simulate, "--scenario", rospy.get_param("~scenario"), "--set",
                        "duration_s=0.1", "--set", "solver.method=direct", "--bag", cls.bag,
                        "--quiet"], check=True, timeout=120, stdout=subprocess.DEVNULL)
        cls.bare = os.path.join(cls.tmp, "no_scenario.bag")
        with rosbag.Bag(cls.bag) as source, rosbag.Bag(cls.bare, "w") as target:
            for topic, message, stamp in source.read_messages(raw=True):
                if not topic.endswith("/scenario"):
                    target.write(topic, message, stamp, raw=True)

    def largest_rail_offset(self, bag, namespace):
        """Largest |y - d0| (m) of the left rail's drawn points while `bag` plays."""
        offsets = []

        def on_markers(array):
            for m in array.markers:
                if m.ns == "rails" and m.id == 0:
                    offsets.append(max(abs(p.y - HALF_CONTACT_DISTANCE_M) for p in m.points))

        subscriber = rospy.Subscriber(namespace + "/markers", MarkerArray, on_markers)
        visualizer = subprocess.Popen(
            [rospy.get_param("~visualizer"), "__ns:=" + namespace,
             "_motion_scale:=%g" % MOTION_SCALE, "_marker_rate_hz:=1000"])
        try:
            time.sleep(3.0)  # the visualizer subscribes before the bag plays
            # 0.1 s simulated in 5 s: time for the visualizer to load the scenario meanwhile.
            subprocess.run(["rosbag", "play", "--quiet", "--rate=0.02", bag,
                            "/vehicle_track/wheelsets:=%s/wheelsets" % namespace,
                            "/vehicle_track/contacts:=%s/contacts" % namespace,
                            "/vehicle_track/vehicle:=%s/vehicle" % namespace,
                            "/vehicle_track/scenario:=%s/scenario" % namespace],
                           check=True, timeout=60)
            time.sleep(0.5)
        finally:
            visualizer.terminate()
            visualizer.wait(timeout=10)
            subscriber.unregister()
        self.assertTrue(offsets, "no rail markers from the visualizer")
        sys.stderr.write("%s: %d rail markers, largest offset %.4f m\n"
                         % (namespace, len(offsets), max(offsets)))
        return max(offsets)

    def test_irregularity_from_the_bag(self):
        # Beyond a quarter wavelength 0.5 A (1 - cos) exceeds A / 2, drawn 50 times larger
        # (0.40 m measured, 8 mm of the 10 mm wave).
        self.assertGreater(self.largest_rail_offset(self.bag, "/with"), 0.5 * 0.010 * MOTION_SCALE)

    def test_no_irregularity_without_the_message(self):
        # The elastic rail displacement alone: 0.6 mm drawn, against 0.05 m allowed.
        self.assertLess(self.largest_rail_offset(self.bare, "/without"), 0.1 * 0.010 * MOTION_SCALE)


if __name__ == "__main__":
    rostest.rosrun("vehicle_track_dynamics", "playback_scenario", PlaybackTest, sys.argv)
