# pytest set-up of the Python binding tests (run by ctest: tests/CMakeLists.txt sets
# PYTHONPATH to build/python, EZLIFT_BINARY to the CLI and EZLIFT_TEST_DATA_DIR).
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def data_dir():
    return pathlib.Path(os.environ.get("EZLIFT_TEST_DATA_DIR", pathlib.Path(__file__).parent.parent / "data"))


@pytest.fixture(scope="session")
def ezlift_binary():
    path = os.environ.get("EZLIFT_BINARY")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("EZLIFT_BINARY (the ezlift command) not set")
    return path


def ran_during(call):
    """Runs call() in a thread while this thread keeps executing Python bytecode; returns
    (result, True) when this thread ran in the middle part of the call (from 30 % to 90 % of its
    duration): impossible unless the call releases the GIL, since a call holding it blocks every
    other Python thread from its start (give or take one switch interval, 5 ms) to its end."""
    import threading
    import time

    box = {}

    def work():
        box["t0"] = time.perf_counter()
        box["result"] = call()
        box["t1"] = time.perf_counter()

    t = threading.Thread(target=work)
    stamps = []
    t.start()
    while t.is_alive():
        stamps.append(time.perf_counter())
        for _ in range(200):
            pass
    t.join()
    t0, t1 = box["t0"], box["t1"]
    lo, hi = t0 + 0.3 * (t1 - t0), t0 + 0.9 * (t1 - t0)
    return box["result"], t1 - t0 > 0.02 and any(lo < s < hi for s in stamps)
