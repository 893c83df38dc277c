"""Shared fixtures: the module under test (built tree or installed package) and the C++ golden outputs."""
import json
import os

import numpy as np
import pytest

import feeler


def pytest_report_header(config):
    return "feeler module: " + feeler.__file__


@pytest.fixture(scope="session", autouse=True)
def module_under_test():
    """The ctests say which copy they mean to test; a stray feeler on sys.path must not pass for it."""
    where = os.path.dirname(os.path.abspath(feeler.__file__))
    expected = os.environ.get("FEELER_EXPECT_MODULE_DIR")
    if expected:
        assert os.path.samefile(where, expected), "testing " + feeler.__file__ + ", expected one in " + expected
    if os.environ.get("FEELER_EXPECT_INSTALLED"):
        assert "site-packages" in where, "expected the pip-installed package, got " + feeler.__file__
    return feeler


@pytest.fixture(scope="session")
def golden():
    path = os.environ.get("FEELER_GOLDEN")
    if not path or not os.path.exists(path):
        pytest.skip("FEELER_GOLDEN is not set: run through ctest (it writes the golden file with the C++ program)")
    with open(path) as f:
        g = json.load(f)
    g["objects"] = [np.asarray(o, dtype=np.float32) for o in g["objects"]]
    g["plan_input"] = np.asarray(g["plan_input"], dtype=np.float32)
    return g


def labels_of(flags):
    return [feeler.Label.Traversable if f else feeler.Label.NotTraversable for f in flags]


@pytest.fixture
def rng():
    return np.random.default_rng(20261221)
