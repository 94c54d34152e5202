"""Shared fixtures of the bicycle_kane tests."""

import pytest

import bicycle_kane as bk


@pytest.fixture(scope="session")
def benchmark():
    """The Whipple bicycle with the Meijaard et al. (2007) benchmark parameters."""
    return bk.System("whipple", "benchmark")
