from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from fakes import FakeBackend  # noqa: E402

from sumo_env.env import DrivingEnv  # noqa: E402


@pytest.fixture
def fake_env():
    """A DrivingEnv over the fake backend (no simulator)."""

    def make(backend: FakeBackend | None = None, **options):
        return DrivingEnv(backend=backend or FakeBackend(), **options)

    return make
