"""The README's `rosrun vehicle_track_dynamics <tool>` works after the build: rosrun (Debian's
rosbash, which the scripts install) finds the package's executables in the devel space."""
import shutil
import subprocess
import unittest


class RosrunTest(unittest.TestCase):
    def test_rosrun_runs_the_tools(self):
        self.assertIsNotNone(shutil.which('rosrun'),
                             'rosrun is not installed (Debian package rosbash)')
        for tool, first_word in (('simulate', 'simulate'),
                                 ('wheel_rail_contact', 'wheel_rail_contact')):
            done = subprocess.run(['rosrun', 'vehicle_track_dynamics', tool, '--help'],
                                  capture_output=True, text=True, timeout=120)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn(first_word, done.stdout, done.stdout[:500])


if __name__ == '__main__':
    unittest.main()
