#!/usr/bin/env python3
"""Entry point of ezlift's figure tools (see ezlift_figures/cli.py for the commands).

Checks for numpy and matplotlib first, so a missing package is one clear line naming the Debian
package to install (exit 6), not a traceback.
"""
import importlib.util
import os
import signal
import sys

EXIT_MISSING_DEPENDENCY = 6


def _exit_on_signal(signum, _frame):
    # SIGTERM/SIGHUP (ezlift stopping this child, or `timeout`): unwind like an exception, so
    # every temporary output is removed (AtomicOutputs' __exit__), then exit 128 + signal.
    raise SystemExit(128 + signum)


def main():
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _exit_on_signal)
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    from ezlift_figures import cli  # plain Python: imports neither numpy nor matplotlib
    missing = [m for m in ("numpy", "matplotlib") if importlib.util.find_spec(m) is None]
    if missing:
        print(cli.missing_dependency_message(missing), file=sys.stderr)
        return EXIT_MISSING_DEPENDENCY
    return cli.main()  # a module that is found but fails to import is reported there


if __name__ == "__main__":
    sys.exit(main())
