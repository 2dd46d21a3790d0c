#!/usr/bin/env python3
"""Entry point of ezlift's figure tools (see ezlift_figures/cli.py for the commands).

Checks for numpy and matplotlib first, so a missing package is one clear line naming the Debian
package to install (exit 6), not a traceback.
"""
import importlib.util
import os
import sys

EXIT_MISSING_DEPENDENCY = 6


def main():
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
