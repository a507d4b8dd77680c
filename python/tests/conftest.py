"""Shared fixtures of the Python module's tests: the source tree and the ctp tool of the build
(CTP_SOURCE_DIR, CTP_BINARY, set by the test Python.pytest)."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(os.environ.get("CTP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def root():
    return ROOT


@pytest.fixture
def ctp_binary():
    binary = os.environ.get("CTP_BINARY")
    if not binary:
        pytest.skip("CTP_BINARY not set (the test Python.pytest sets it)")
    return binary


@pytest.fixture
def ma_map():
    """The INTERACTION MA map, from $CTP_DATA_DIR or ../shared/data; skips where it is absent."""
    data = pathlib.Path(os.environ.get("CTP_DATA_DIR") or ROOT.parent / "shared" / "data")
    osm = data / "interaction_trajgen" / "maps" / "DR_USA_Intersection_MA.osm"
    if not osm.exists():
        pytest.skip("no INTERACTION data (set CTP_DATA_DIR)")
    return osm
