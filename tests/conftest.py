"""Shared test fixtures and helpers."""

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_MAPS = REPO.parent / "shared" / "maps"
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")

if str(REPO) not in sys.path:           # boards/ and bench/ live at the repository root
    sys.path.insert(0, str(REPO))


def shared_map(folder, name):
    path = SHARED_MAPS / folder / name
    if not path.exists():
        if IN_CI:
            pytest.fail(f"{path} is missing: CI must have shared/ beside the repository")
        pytest.skip(f"{path} not available")
    return path
