#!/usr/bin/env python3
"""The simulator as a process: bad input exits non-zero naming the key, SIGINT during
recording leaves a bag that `rosbag info` reads, holding the scenario and every sample due, and
a full disk exits 4 with a bag that `rosbag reindex` recovers."""
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
import yaml

BAG_RATE_HZ = 2000.0


class NodeProcessTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_process", anonymous=True)
        cls.simulator = rospy.get_param("~simulator")
        cls.scenario = rospy.get_param("~scenario")
        cls.tmp = tempfile.mkdtemp(prefix="vtd_node_test_")

    def run_node(self, name, *params, timeout=60.0):
        """Runs the node to its end; returns (exit code, combined output)."""
        log = os.path.join(self.tmp, name + ".log")
        with open(log, "w") as out:
            rc = subprocess.call([self.simulator, "__name:=" + name, "__ns:=/" + name] +
                                 list(params), stdout=out, stderr=subprocess.STDOUT,
                                 timeout=timeout)
        with open(log) as f:
            return rc, f.read()

    def test_bad_scenario_path(self):
        rc, log = self.run_node("bad_path", "_scenario:=/nonexistent/missing.yaml")
        self.assertNotEqual(rc, 0, log)
        self.assertIn("/nonexistent/missing.yaml", log)

    def test_bad_scenario_key(self):
        rc, log = self.run_node("bad_key", "_scenario:=" + self.scenario, "_solver/no_such_key:=1")
        self.assertNotEqual(rc, 0, log)
        self.assertIn("solver.no_such_key", log)

    def test_bad_scenario_value(self):
        rc, log = self.run_node("bad_value", "_scenario:=" + self.scenario,
                                "_solver/method:=fastest")
        self.assertNotEqual(rc, 0, log)
        self.assertIn("solver.method", log)
        self.assertIn("fastest", log)

    def test_bad_node_parameter(self):
        rc, log = self.run_node("bad_factor", "_scenario:=" + self.scenario,
                                "_real_time_factor:=-1")
        self.assertNotEqual(rc, 0, log)
        self.assertIn("real_time_factor", log)

    def test_sigint_during_recording_leaves_a_complete_bag(self):
        bag = os.path.join(self.tmp, "interrupted.bag")
        log = os.path.join(self.tmp, "recorder.log")
        with open(log, "w") as out:
            process = subprocess.Popen(
                [self.simulator, "__name:=recorder", "__ns:=/recorder", "_scenario:=" + self.scenario,
                 "_duration_s:=1000", "_real_time_factor:=0", "_record:=true", "_bag:=" + bag,
                 "_bag_rate_hz:=%g" % BAG_RATE_HZ],
                stdout=out, stderr=subprocess.STDOUT)
            deadline = time.time() + 60.0
            while not os.path.exists(bag) and time.time() < deadline:
                time.sleep(0.1)
            time.sleep(3.0)
            process.send_signal(signal.SIGINT)
            rc = process.wait(timeout=60.0)
        with open(log) as f:
            text = f.read()
        self.assertEqual(rc, 130, text)
        found = re.search(r"simulated_time_s=([0-9.]+)", text)
        self.assertIsNotNone(found, text)
        simulated_s = float(found.group(1))
        self.assertGreater(simulated_s, 0.0)

        info = subprocess.run(["rosbag", "info", "--yaml", bag], capture_output=True, text=True)
        self.assertEqual(info.returncode, 0, info.stderr)
        self.assertNotIn("reindex", info.stdout + info.stderr)
        description = yaml.safe_load(info.stdout)
        expected = simulated_s * BAG_RATE_HZ
        topics = {t["topic"]: t["messages"] for t in description["topics"]}
        # The scenario once, at the start; then the four sample topics.
        self.assertEqual(topics.pop("/recorder/scenario", None), 1, description["topics"])
        self.assertEqual(len(topics), 4, topics)
        for topic, count in topics.items():
            self.assertLessEqual(abs(count - expected), 1.0,
                                 "%s: %d messages for %.6f s at %g Hz" %
                                 (topic, count, simulated_s, BAG_RATE_HZ))
        sys.stderr.write("SIGINT after %.4f s simulated: %s\n" % (simulated_s, topics))

    def test_full_disk_exits_four_and_leaves_a_reindexable_bag(self):
        # RLIMIT_FSIZE stands in for a full disk without privileges: a write beyond 2 MB fails
        # with EFBIG (SIGXFSZ ignored, as a full disk raises no signal).
        bag = os.path.join(self.tmp, "full.bag")
        log = os.path.join(self.tmp, "full.log")

        def limited():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            hard = resource.getrlimit(resource.RLIMIT_FSIZE)[1]
            resource.setrlimit(resource.RLIMIT_FSIZE, (2 << 20, hard))

        with open(log, "w") as out:
            rc = subprocess.call(
                [self.simulator, "__name:=full", "__ns:=/full", "_scenario:=" + self.scenario,
                 "_duration_s:=20", "_real_time_factor:=0", "_record:=true", "_bag:=" + bag],
                stdout=out, stderr=subprocess.STDOUT, preexec_fn=limited, timeout=120)
        with open(log) as f:
            text = f.read()
        self.assertEqual(rc, 4, text)
        self.assertIn("cannot write bag '%s'" % bag, text)
        self.assertIn("File too large", text)
        self.assertIn("rosbag reindex", text)
        subprocess.run(["rosbag", "reindex", "-q", bag], check=True)
        info = subprocess.run(["rosbag", "info", "--yaml", bag], capture_output=True, text=True)
        self.assertEqual(info.returncode, 0, info.stderr)
        topics = {t["topic"]: t["messages"] for t in yaml.safe_load(info.stdout)["topics"]}
        for name in ("wheelsets", "contacts", "vehicle", "solver"):
            self.assertGreater(topics.get("/full/" + name, 0), 100, topics)

    def test_kill_9_leaves_a_bag_that_reindex_recovers(self):
        # SIGKILL closes nothing: the samples still queued (at most bag_queue_size) and the
        # chunk being written are lost, everything before is recovered by rosbag reindex.
        from rosgraph_msgs.msg import Clock
        bag = os.path.join(self.tmp, "killed.bag")
        queue = 16
        clock = []
        subscriber = rospy.Subscriber("/clock", Clock, lambda m: clock.append(m.clock.to_sec()))
        process = subprocess.Popen(
            [self.simulator, "__name:=killed", "__ns:=/killed", "_scenario:=" + self.scenario,
             "_duration_s:=1000", "_real_time_factor:=0", "_record:=true", "_bag:=" + bag,
             "_bag_rate_hz:=%g" % BAG_RATE_HZ, "_bag_queue_size:=%d" % queue],
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        deadline = time.time() + 60.0
        while not (os.path.exists(bag) and clock) and time.time() < deadline:
            time.sleep(0.1)
        time.sleep(3.0)
        simulated_s = clock[-1]  # the node is at least this far when it is killed
        process.kill()
        self.assertEqual(process.wait(timeout=30.0), -signal.SIGKILL)
        subscriber.unregister()
        subprocess.run(["rosbag", "reindex", "-q", bag], check=True)
        info = subprocess.run(["rosbag", "info", "--yaml", bag], capture_output=True, text=True)
        self.assertEqual(info.returncode, 0, info.stderr)
        description = yaml.safe_load(info.stdout)
        topics = {t["topic"]: t["messages"] for t in description["topics"]}
        self.assertEqual(topics.get("/killed/scenario"), 1, topics)
        samples = min(topics.get("/killed/" + name, 0)
                      for name in ("wheelsets", "contacts", "vehicle", "solver"))
        # rosbag's chunks are 768 KB: the samples of one, from the bag's own size per sample.
        per_chunk = 768 * 1024 / (description["size"] / max(samples, 1))
        expected = simulated_s * BAG_RATE_HZ
        sys.stderr.write("kill -9 after %.3f s simulated: %d samples recovered of at least %.0f "
                         "(queue %d, chunk %.0f)\n" % (simulated_s, samples, expected, queue,
                                                         per_chunk))
        self.assertGreater(samples, 0)
        self.assertGreaterEqual(samples, expected - queue - per_chunk - 1)


if __name__ == "__main__":
    rostest.rosrun("vehicle_track_dynamics", "node_process", NodeProcessTest, sys.argv)
