"""Shared test fixtures and helpers.

* CI detection is :func:`hybrid_rrt.sim.in_ci` (``CI=true``): there a missing simulator, tool,
  package or data file fails the test instead of skipping it (:func:`hybrid_rrt.sim.unavailable`).
* Every test that uses a simulator through :mod:`hybrid_rrt.sim` (``require``, ``build`` or
  ``run``, also from a fixture) must carry ``@pytest.mark.sim``; the hooks below fail one that
  does not, so ``-m "not sim"`` really leaves out every simulator.
* ``HYBRID_RRT_SCALE`` multiplies the stimulus of the ``slow`` tests
  (:func:`hybrid_rrt.sim.scale`).
"""

import sys
from pathlib import Path

import pytest

from hybrid_rrt import sim

REPO = Path(__file__).resolve().parents[1]
SHARED_MAPS = REPO.parent / "shared" / "maps"

if str(REPO) not in sys.path:  # boards/ and bench/ live at the repository root
    sys.path.insert(0, str(REPO))


def shared_map(folder, name):
    path = SHARED_MAPS / folder / name
    if not path.exists():
        if sim.in_ci():
            pytest.fail(f"{path} is missing: CI must have shared/ beside the repository")
        pytest.skip(f"{path} not available")
    return path


def _check_sim_marker(item, before):
    if sim.usage != before and item.get_closest_marker("sim") is None:
        used = ", ".join(
            f"{k} {sim.usage[k] - before[k]}" for k in sim.usage if sim.usage[k] != before[k]
        )
        pytest.fail(
            f"{item.nodeid} uses a simulator through hybrid_rrt.sim ({used}) but has "
            "no @pytest.mark.sim",
            pytrace=False,
        )


@pytest.hookimpl(wrapper=True)
def pytest_runtest_setup(item):
    before = dict(sim.usage)
    try:
        return (yield)
    finally:
        _check_sim_marker(item, before)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    before = dict(sim.usage)
    try:
        return (yield)
    finally:
        _check_sim_marker(item, before)
