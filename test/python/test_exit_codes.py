"""The Python tools' exit codes are the C++ front ends' (core/common/exit_code.hpp): one
contract for every front end of the package."""
import os
import re
import unittest

import vtd_test_support  # noqa: F401  (puts src/ on the path)
from vtd_test_support import REPO
from vehicle_track_dynamics.analysis import errors


def cpp_exit_codes():
    path = os.path.join(REPO, 'include', 'vehicle_track_dynamics', 'core', 'common',
                        'exit_code.hpp')
    with open(path) as f:
        text = f.read()
    return {name: int(value) for name, value in re.findall(r'\b(kExit\w+) = (\d+)', text)}


class ExitCodeTest(unittest.TestCase):
    def test_python_codes_equal_the_core_ones(self):
        codes = cpp_exit_codes()
        self.assertEqual(set(codes), {'kExitOk', 'kExitBadInput', 'kExitFailed',
                                      'kExitOutputFailed', 'kExitInterrupted'})
        self.assertEqual(errors.EXIT_OK, codes['kExitOk'])
        self.assertEqual(errors.EXIT_BAD_INPUT, codes['kExitBadInput'])
        self.assertEqual(errors.EXIT_FAILED, codes['kExitFailed'])
        self.assertEqual(errors.EXIT_OUTPUT_FAILED, codes['kExitOutputFailed'])
        self.assertEqual(errors.EXIT_INTERRUPTED, codes['kExitInterrupted'])

    def test_run_main_maps_each_class(self):
        def raising(error):
            def main(argv):
                raise error
            return main
        quiet = open(os.devnull, 'w')
        import sys
        stderr, sys.stderr = sys.stderr, quiet
        try:
            self.assertEqual(errors.run_main(lambda argv: 0, []), errors.EXIT_OK)
            self.assertEqual(errors.run_main(raising(errors.AnalysisError('bad bag')), []),
                             errors.EXIT_BAD_INPUT)
            self.assertEqual(errors.run_main(raising(OSError('no such file')), []),
                             errors.EXIT_BAD_INPUT)
            self.assertEqual(errors.run_main(raising(KeyboardInterrupt()), []),
                             errors.EXIT_INTERRUPTED)
            self.assertEqual(errors.run_main(raising(ValueError('a bug')), []),
                             errors.EXIT_FAILED)
        finally:
            sys.stderr = stderr
            quiet.close()


if __name__ == '__main__':
    unittest.main()
