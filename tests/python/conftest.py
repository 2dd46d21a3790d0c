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
