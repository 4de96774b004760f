"""``hybrid-rrt bench ... --scheduler ADDRESS`` on a real Dask ``LocalCluster`` (two worker
processes, one thread each): the same results as the local process pool, per run; a second
sweep into the same folder resumes (runs nothing); bad cluster input is one
``hybrid-rrt: error:`` line and exit 2 before any run."""

import json
import socket
import sys

import pytest

from hybrid_rrt import sim
from hybrid_rrt.bench import cluster
from hybrid_rrt.bench.sweep import load_runs
from hybrid_rrt.cli import main

try:
    import distributed
except ImportError:  # the `cluster` extra (part of `test`): a failure in CI, a skip elsewhere
    if sim.in_ci():
        raise
    pytest.skip("needs the 'distributed' package", allow_module_level=True)

# The smallest sweep of two designs: one core and a 2-core combinatorial system, 60 nodes,
# one seed, so 2 runs, one per worker (about 10 s each once built).
ARGV = [
    "bench",
    "sweep",
    "--map",
    "map1",
    "--arch",
    "combinatorial",
    "--n",
    "2",
    "--nodes",
    "60",
    "--reps",
    "1",
    "--json",
]
# What a run's result says about the design and roadmap (not how long it took).
TIMING = (
    "build_seconds",
    "run_seconds",
    "simulated_cycles_per_second",
    "wall_seconds",
    "phase_seconds",  # the fast path's settle, run, read and check
    "run_cycles_per_second",
)


def _results(folder):
    return {r["key"]: {k: v for k, v in r.items() if k not in TIMING} for r in load_runs(folder)}


@pytest.fixture
def local_cluster():
    # The workers inherit this process's environment, so their builds go to the same
    # HYBRID_RRT_BUILD_DIR (a shared folder on a real cluster).
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as lc:
        yield lc


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]  # closed again: nothing listens there


@pytest.mark.sim
def test_cluster_sweep_equals_local_and_resumes(local_cluster, tmp_path, capsys):
    sim.require("verilator")
    address = local_cluster.scheduler_address
    with distributed.Client(address) as client:
        roots = set(client.run(sim.build_root).values())
    assert roots == {sim.build_root()}, "the workers must use this build cache"

    remote = tmp_path / "cluster"
    assert main(ARGV + ["--out", str(remote), "--scheduler", address]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["runs"] == 2 and out["failed"] == 0

    # the same sweep with the default executor (a local process pool)
    local = tmp_path / "local"
    assert main(ARGV + ["--out", str(local), "--jobs", "2"]) == 0
    capsys.readouterr()
    got, want = _results(remote), _results(local)
    assert len(want) == 2 and got == want
    assert all(r["match"] and r["cycles"] > 0 for r in got.values())

    # resumed: every run is in runs.jsonl, so nothing is submitted and nothing appended
    lines = (remote / "runs.jsonl").read_text()
    assert main(ARGV + ["--out", str(remote), "--scheduler", address]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["runs"] == 2 and again["failed"] == 0
    assert (remote / "runs.jsonl").read_text() == lines


def _one_error(capsys, text):
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if line.startswith("hybrid-rrt: error:")]
    assert len(errors) == 1 and text in errors[0], err
    assert "Traceback" not in err
    return errors[0]


def test_unreachable_scheduler_fails_fast(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 2)
    address = f"tcp://127.0.0.1:{_free_port()}"
    out = tmp_path / "res"
    assert main(ARGV + ["--out", str(out), "--scheduler", address]) == 2
    line = _one_error(capsys, f"cannot connect to the Dask scheduler at '{address}'")
    assert "after 2 s" in line
    assert not out.exists()


def test_scheduler_without_workers_fails_fast(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 2)
    out = tmp_path / "res"
    with distributed.LocalCluster(n_workers=0, dashboard_address=None) as lc:
        assert main(ARGV + ["--out", str(out), "--scheduler", lc.scheduler_address]) == 2
    _one_error(capsys, "has no workers (none joined within 2 s)")
    assert not out.exists()


def test_malformed_address_is_one_line(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(ARGV + ["--out", str(out), "--scheduler", "foo://host:1"]) == 2
    _one_error(capsys, "unknown address scheme 'foo'")
    assert not out.exists()


def test_jobs_and_scheduler_are_exclusive(tmp_path, capsys):
    out = tmp_path / "res"
    argv = ARGV + ["--out", str(out), "--jobs", "2", "--scheduler", "tcp://127.0.0.1:8786"]
    assert main(argv) == 2
    _one_error(capsys, "--jobs 2 and --scheduler are exclusive")
    assert not out.exists()


def test_scheduler_without_distributed_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    out = tmp_path / "res"
    assert main(ARGV + ["--out", str(out), "--scheduler", "tcp://127.0.0.1:8786"]) == 2
    _one_error(capsys, "pip install 'hybrid_rrt[cluster]'")
    assert not out.exists()


@pytest.mark.parametrize("command", ["networks", "paper-table"])
def test_every_sweep_command_takes_scheduler(command, capsys):
    assert main(["bench", command, "--help"]) == 0
    assert "--scheduler ADDRESS" in capsys.readouterr().out
