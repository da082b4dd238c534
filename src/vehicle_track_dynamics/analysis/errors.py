"""Error type of the analysis tools and the command-line wrapper that maps errors to the exit
codes every front end of the package uses (core/common/exit_code.hpp; a test checks that the
values agree)."""
import sys

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
EXIT_OUTPUT_FAILED = 4
EXIT_INTERRUPTED = 130


class AnalysisError(Exception):
    """Bad input (missing, truncated or foreign bag, bad option): one line for the user."""


def run_main(main, argv=None, tool='analysis'):
    """Call main(argv) and map errors to one stderr line and an exit code, never a traceback.

    AnalysisError and unreadable input give 2; Ctrl-C gives 130. Any other exception is a
    bug, but the user still gets one line, and the run counts as failed (3).
    """
    try:
        return main(argv if argv is not None else sys.argv[1:]) or EXIT_OK
    except AnalysisError as e:
        sys.stderr.write('%s: error: %s\n' % (tool, e))
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        sys.stderr.write('%s: interrupted\n' % tool)
        return EXIT_INTERRUPTED
    except (IOError, OSError) as e:
        sys.stderr.write('%s: error: %s\n' % (tool, e))
        return EXIT_BAD_INPUT
    except Exception as e:  # last resort: the rule is one line, not a traceback
        sys.stderr.write('%s: internal error: %s: %s (set VTD_TRACEBACK=1 for details)\n'
                         % (tool, type(e).__name__, e))
        import os
        if os.environ.get('VTD_TRACEBACK'):
            raise
        return EXIT_FAILED
