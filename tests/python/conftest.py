import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def build_dir():
    return pathlib.Path(os.environ.get("COPO_BUILD_DIR", ROOT / "build"))


@pytest.fixture(scope="session")
def root():
    return ROOT
