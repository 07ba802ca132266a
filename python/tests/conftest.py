"""Shared pieces of the diskgrav module's tests: the program to compare with, a reproducible density."""
import os
import shutil

import numpy as np
import pytest


@pytest.fixture(scope="session")
def program():
    """The `diskgrav` program of the same build (CTest sets DISKGRAV_PROGRAM)."""
    path = os.environ.get("DISKGRAV_PROGRAM") or shutil.which("diskgrav")
    if not path:
        pytest.fail("DISKGRAV_PROGRAM is not set and no diskgrav program is on PATH")
    return path


def random_density(ny, nx, seed=7):
    """A positive density with structure at every scale, [ny][nx]."""
    return np.random.default_rng(seed).random((ny, nx)) ** 2
