"""catkin_lint -W2 finds nothing in package.xml and the CMake files (checks deliberately off
are listed, with their reasons, in CMakeLists.txt's #catkin_lint pragmas)."""
import os
import shutil
import subprocess
import tempfile
import unittest

from vtd_test_support import REPO

PACKAGE = 'vehicle_track_dynamics'


class CatkinLintTest(unittest.TestCase):
    def test_clean_at_w2(self):
        linter = shutil.which('catkin_lint', path='/usr/bin:/bin')
        self.assertIsNotNone(linter, 'catkin_lint missing: scripts/build installs catkin-lint')
        # catkin_lint wants the package in a directory of its name; the repository's may differ.
        with tempfile.TemporaryDirectory(prefix='vtd_lint_') as workspace:
            os.symlink(REPO, os.path.join(workspace, PACKAGE))
            result = subprocess.run(
                [linter, '-W2', '--strict', '--offline', os.path.join(workspace, PACKAGE)],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                env=dict(os.environ, PATH='/usr/bin:/bin'), timeout=120)
        report = result.stdout
        self.assertIn('checked 1 packages', report)
        self.assertIn('found 0 problems', report, report)
        self.assertEqual(result.returncode, 0, report)


if __name__ == '__main__':
    unittest.main()
