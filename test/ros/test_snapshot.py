#!/usr/bin/env python3
"""The rviz screenshots of both views (overview and cross-section): the committed figures exist
and are not blank, and scripts/rviz_snapshot makes new ones that are not blank either (skipped
with a message when Xvfb is missing)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import matplotlib.image
import rospy
import rostest

MIN_STD = 0.03  # standard deviation of the grey levels (0..1); a blank screen gives ~0
FIGURES = ("rviz_overview.png", "rviz_cross_section.png")


def grey_std(path):
    pixels = matplotlib.image.imread(path)
    return float(pixels[..., :3].mean(axis=-1).std())


class SnapshotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_snapshot", anonymous=True)
        cls.package_dir = rospy.get_param("~package_dir")
        cls.workspace = rospy.get_param("~workspace")

    def test_committed_figures_are_not_blank(self):
        for name in FIGURES:
            figure = os.path.join(self.package_dir, "docs", "figures", name)
            self.assertTrue(os.path.isfile(figure), figure + " is missing")
            self.assertGreater(grey_std(figure), MIN_STD, name)

    def test_snapshot_script_draws_the_scene(self):
        for tool in ("Xvfb", "rviz", "import"):
            if shutil.which(tool) is None:
                self.skipTest("%s is not installed (apt-get install xvfb rviz imagemagick): "
                              "no rviz snapshot on this machine" % tool)
        output = tempfile.mkdtemp(prefix="vtd_snapshot_")
        env = dict(os.environ, WS=self.workspace)
        env.pop("ROS_MASTER_URI", None)
        run = subprocess.run([os.path.join(self.package_dir, "scripts", "rviz_snapshot"), output],
                             env=env, capture_output=True, text=True, timeout=240)
        if run.returncode == 77:
            self.skipTest(run.stderr.strip())
        self.assertEqual(run.returncode, 0, run.stderr)
        for name in FIGURES:
            std = grey_std(os.path.join(output, name))
            sys.stderr.write("%s grey-level std %.3f\n" % (name, std))
            self.assertGreater(std, MIN_STD, name)


if __name__ == "__main__":
    rostest.rosrun("vehicle_track_dynamics", "rviz_snapshot", SnapshotTest, sys.argv)
