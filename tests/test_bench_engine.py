"""The benchmark engine without simulators: resuming sweeps, speed-ups, synthesis time-outs."""

import contextlib
import dataclasses
import json
import subprocess
from concurrent.futures import ThreadPoolExecutor

import pytest

from hybrid_rrt.bench import figures, report, sweep as sweep_mod
from hybrid_rrt.bench.report import summarize
from hybrid_rrt.bench.sweep import RunSpec, load_runs, sweep


def _fake_result(spec, cycles):
    return {
        "key": spec.key,
        "spec": spec.to_dict(),
        "cycles": cycles,
        "arch": spec.arch,
        "n": spec.n,
        "m": spec.m,
        "match": True,
        "nodes": spec.nodes,
        "combinatorial_cores": [],
    }


SPECS = [RunSpec("map1", "differential", "core", 1, None, seed, 100) for seed in (1, 2)] + [
    RunSpec("map1", "differential", arch, 4, None, seed, 100)
    for arch in ("combinatorial", "hierarchical")
    for seed in (1, 2)
]
CYCLES = {
    ("core", 1): 4000,
    ("core", 2): 4400,
    ("combinatorial", 1): 1000,
    ("combinatorial", 2): 1100,
    ("hierarchical", 1): 2000,
    ("hierarchical", 2): 2000,
}


def test_sweep_resumes_and_retries_failures(tmp_path, monkeypatch):
    calls = []

    def first(specs):
        calls.append([s.key for s in specs])
        if any(s.arch == "hierarchical" for s in specs):
            raise RuntimeError("simulator crashed")
        return [_fake_result(s, CYCLES[(s.arch, s.seed)]) for s in specs]

    monkeypatch.setattr(sweep_mod, "run_batch", first)
    with ThreadPoolExecutor(2) as ex:
        runs, failures = sweep(SPECS, tmp_path, executor=ex, progress=False)
    # one batch per design, its two seeds together; a failed batch fails both of its runs
    assert sorted(calls) == sorted([[s.key for s in SPECS[k : k + 2]] for k in (0, 2, 4)])
    assert [f[0] for f in failures] == SPECS[4:]
    assert all("simulator crashed" in str(f[1]) for f in failures)
    assert [r["key"] for r in runs] == [s.key for s in SPECS]
    assert all("error" in r for r in runs[4:]) and all("error" not in r for r in runs[:4])
    with open(tmp_path / "runs.jsonl", "a") as f:
        f.write('{"key": "torn')  # an interrupted write
    assert len(load_runs(tmp_path)) == 6

    calls.clear()

    def second(specs):
        calls.append([s.key for s in specs])
        return [_fake_result(s, CYCLES[(s.arch, s.seed)]) for s in specs]

    monkeypatch.setattr(sweep_mod, "run_batch", second)
    with ThreadPoolExecutor(2) as ex:
        runs, failures = sweep(SPECS, tmp_path, executor=ex, progress=False, batch=1)
    # only the failed runs again, one per batch at batch=1
    assert sorted(calls) == sorted([[s.key] for s in SPECS[4:]]) and failures == []
    assert all("error" not in r for r in runs)
    assert [r["cycles"] for r in runs] == [CYCLES[(s.arch, s.seed)] for s in SPECS]


def test_batches_group_a_designs_seeds_and_interleave_the_designs():
    specs = [
        RunSpec("map1", "differential", arch, 4, None, seed, 100)
        for arch in ("combinatorial", "hierarchical")
        for seed in (1, 2, 3, 4, 5)
    ]
    got = [[(s.arch, s.seed) for s in b] for b in sweep_mod.batches(specs, 2)]
    assert got == [
        [("combinatorial", 1), ("combinatorial", 2)],
        [("hierarchical", 1), ("hierarchical", 2)],
        [("combinatorial", 3), ("combinatorial", 4)],
        [("hierarchical", 3), ("hierarchical", 4)],
        [("combinatorial", 5)],
        [("hierarchical", 5)],
    ]
    assert [len(b) for b in sweep_mod.batches(specs, 10)] == [5, 5]
    assert sweep_mod.batches([], 3) == []
    with pytest.raises(ValueError, match="^Batch size must be at least 1, not 0$"):
        sweep_mod.batches(specs, 0)


def test_run_batch_refuses_two_designs():
    with pytest.raises(ValueError, match="^A batch's runs must be of one design$"):
        sweep_mod.run_batch(SPECS[:3])


def test_speedup_is_t1_over_tn_per_seed():
    runs = [_fake_result(s, CYCLES[(s.arch, s.seed)]) for s in SPECS]
    rows = {(r["arch"], r["n"]): r for r in summarize(runs) if r["arch"] != "single"}
    comb = rows[("combinatorial", 4)]
    assert comb["speedup_mean"] == pytest.approx(4.0)  # 4000/1000 and 4400/1100
    assert comb["speedup_std"] == 0.0 and comb["reps"] == 2
    hier = rows[("hierarchical", 4)]
    assert hier["speedup_mean"] == pytest.approx((2.0 + 2.2) / 2, abs=1e-3)
    assert hier["speedup_std"] == pytest.approx(0.1414, abs=1e-3)
    assert hier["cycles_mean"] == 2000.0


def test_rows_and_predictions_of_a_cell_come_in_order_of_m():
    specs = [RunSpec("map1", "differential", "core", 1, None, 1, 100)] + [
        RunSpec("map1", "differential", arch, 4, m, 1, 100)
        for arch, m in (("hybrid", 16), ("hybrid", 2), ("hybrid", 0), ("combinatorial", None))
    ]
    runs = [_fake_result(s, 1000) for s in specs]
    rows = [(r["arch"], r["m"]) for r in summarize(runs) if r["arch"] != "single"]
    assert rows == [("combinatorial", None), ("hybrid", 0), ("hybrid", 2), ("hybrid", 16)]

    def cell(arch, m=None):  # 16 cores of 10 records each, the first m of them combinatorial
        spec = RunSpec("map1", "differential", arch, 16, m, 1, 160)
        comb = list(range(m or 0))
        return {**_fake_result(spec, 100), "nodes_per_core": [10] * 16, "combinatorial_cores": comb}

    runs = [cell("combinatorial")] + [cell("hybrid", m) for m in (16, 2, 0)]
    assert [p["m"] for p in report.predictions(runs)] == [0, 2, 16]  # not as text: 0, 16, 2


def test_design_resources_lists_a_timed_out_design(tmp_path, monkeypatch):
    messages = []

    @contextlib.contextmanager
    def progress(message):
        messages.append(message)
        yield

    def fake(mp, kin, arch, n, m, **kw):
        assert kw["timeout"] == 5
        with kw["progress"]("block 1/1: the core"):  # a block reports inside its design
            pass
        if arch == "combinatorial":
            raise subprocess.TimeoutExpired("yosys", kw["timeout"])
        assert n > 1  # T(1) designs are not synthesised
        if arch == "hierarchical" and kw.get("starts_seed") == 2:
            raise RuntimeError("Yosys failed on write_network twice; last log lines:\n...")
        total = {
            "lut": 1000 * n,
            "ff": 500 * n,
            "carry4": 10,
            "dsp": 4 * n,
            "bram18": n,
            "bram36": 0,
            "lutram": 0,
            "fits_xc7z020": True,
        }
        return {"blocks": {"core": {**total, "count": n}}, "total": total, "comb_cores": []}

    monkeypatch.setattr(report, "resources_system", fake)
    failing = RunSpec("map1", "differential", "hierarchical", 4, None, 1, 100, starts_seed=2)
    runs = [_fake_result(s, 1) for s in SPECS + [failing]]
    out = figures.design_resources(runs, tmp_path, timeout=5, progress=progress)
    assert len(out) == 3  # one per design with N > 1: not the two seeds, not T(1)
    assert messages == [
        "design 1/3: map1 differential combinatorial N = 4",
        "design 1/3, block 1/1: the core",
        "design 2/3: map1 differential hierarchical N = 4",
        "design 2/3, block 1/1: the core",
        "design 3/3: map1 differential hierarchical N = 4",  # the other starts seed
        "design 3/3, block 1/1: the core",
    ]
    comb, hier, bad = out
    assert comb["arch"] == "combinatorial" and comb["error"] == "Yosys did not finish within 5 s"
    assert comb["power_w"] is None
    assert hier["arch"] == "hierarchical" and hier["resources"]["lut"] == 4000
    assert hier["power_w"] > 0
    assert bad["error"] == "Yosys failed on write_network twice; last log lines:"
    assert json.loads((tmp_path / "designs.json").read_text()) == out


def test_design_resources_in_parallel_lists_the_same_designs_in_the_same_order(
    tmp_path, monkeypatch
):
    import os

    def fake(mp, kin, arch, n, m, **kw):
        if arch == "combinatorial":
            raise subprocess.TimeoutExpired("yosys", kw["timeout"])
        total = {"lut": 1000 * n, "ff": 10, "carry4": 1, "dsp": 0, "bram18": 0, "bram36": 0}
        total.update(lutram=0, fits_xc7z020=True, pid=os.getpid())
        return {"blocks": {}, "total": total, "comb_cores": []}

    monkeypatch.setattr(report, "resources_system", fake)  # forked workers inherit it
    specs = SPECS + [RunSpec("map1", "differential", "hierarchical", 8, None, 1, 100)]
    runs = [_fake_result(s, 1) for s in specs]
    one = figures.design_resources(runs, tmp_path, timeout=5)
    two = figures.design_resources(runs, tmp_path, timeout=5, jobs=2)
    assert [(d["arch"], d["n"], d.get("error")) for d in two] == [
        ("combinatorial", 4, "Yosys did not finish within 5 s"),
        ("hierarchical", 4, None),
        ("hierarchical", 8, None),
    ]
    strip = [{**d, "resources": d["resources"] and {**d["resources"], "pid": 0}} for d in two]
    assert strip == [
        {**d, "resources": d["resources"] and {**d["resources"], "pid": 0}} for d in one
    ]
    assert {d["resources"]["pid"] for d in one[1:]} == {os.getpid()}
    assert os.getpid() not in {d["resources"]["pid"] for d in two[1:]}  # in worker processes


def test_measurements_csv_feeds_plan_fit(tmp_path):
    from hybrid_rrt.bench.report import write_measurements
    from hybrid_rrt.planning.measurements import read_measurements

    rows = [
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": a,
            "n": n,
            "m": None,
            "speedup_mean": s,
            "reps": 1,
        }
        for a, pts in (
            ("combinatorial", ((4, 4.1), (16, 16.3), (32, 34.3))),
            ("hierarchical", ((4, 4.0), (16, 16.2), (32, 34.1))),
        )
        for n, s in pts
    ]
    rows.append(
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "single",
            "n": 1,
            "m": None,
            "speedup_mean": 1.0,
            "reps": 1,
        }
    )
    designs = [
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": r["arch"],
            "n": r["n"],
            "m": None,
            "power_w": 0.1 * r["n"] if r["n"] != 32 else None,
        }
        for r in rows
    ]
    written = write_measurements(rows, designs, tmp_path)
    assert [(w["arch"], w["n"]) for w in written] == [
        ("combinatorial", 4),
        ("combinatorial", 16),
        ("hierarchical", 4),
        ("hierarchical", 16),
    ]
    got = read_measurements(tmp_path / "measurements.csv")
    assert [(g.arch, g.n, g.speedup, g.power) for g in got] == [
        ("combinatorial", 4, 4.1, 0.4),
        ("combinatorial", 16, 16.3, 1.6),
        ("hierarchical", 4, 4.0, 0.4),
        ("hierarchical", 16, 16.2, 1.6),
    ]


def test_build_order_gives_parallel_workers_different_designs():
    specs = [
        RunSpec("map1", "differential", arch, n, None, seed, 100)
        for arch in ("combinatorial", "hierarchical")
        for n in (16, 4)
        for seed in (3, 1, 2)
    ]
    order = sweep_mod.build_order(specs)
    assert sorted(order, key=specs.index) == specs  # the same runs
    designs = [(s.n, s.arch) for s in order]
    first = [(4, "combinatorial"), (4, "hierarchical"), (16, "combinatorial"), (16, "hierarchical")]
    assert designs == first * 3  # every design once before any design twice
    assert [s.seed for s in order] == [1] * 4 + [2] * 4 + [3] * 4
    # the seed and check are inputs, not parts of the design; the rest is
    a = RunSpec("map1", "differential", "hybrid", 4, 2, seed=1)
    assert a.design == RunSpec("map1", "differential", "hybrid", 4, 2, seed=7, check=False).design
    assert a.design != RunSpec("map1", "differential", "hybrid", 4, 3, seed=1).design
    assert a.design != RunSpec("map2", "differential", "hybrid", 4, 2, seed=1).design


def _cell_run(arch, seed, cycles, per_core, comb=(), m=None):
    spec = RunSpec("map1", "differential", arch, 2, m, seed, sum(per_core))
    return {
        **_fake_result(spec, cycles),
        "m": m,
        "nodes_per_core": list(per_core),
        "combinatorial_cores": list(comb),
    }


def test_predictions_from_the_combinatorial_run_of_the_same_cell_and_seed():
    # the combinatorial run: 2 cores, 100 records each in 100 cycles (1 per cycle per core)
    runs = [
        _cell_run("combinatorial", 1, 100, (100, 100)),
        # the root carries 1 record per cycle: 200 records need 200 cycles
        _cell_run("hierarchical", 1, 210, (100, 100)),
        # core 0 direct, core 1 through the root at its own pace: 100 cycles
        _cell_run("hybrid", 1, 80, (100, 100), comb=(0,), m=1),
        # no combinatorial run of seed 2: no prediction for it
        _cell_run("hierarchical", 2, 999, (100, 100)),
        # a mismatching run is left out; an unchecked one counts (see the hybrid below)
        {**_cell_run("hybrid", 1, 5, (100, 100), comb=(0,), m=1), "match": False},
        {**_cell_run("hybrid", 1, 80, (100, 100), comb=(0,), m=2), "match": None},
    ]
    preds = {(p["arch"], p["m"]): p for p in report.predictions(runs)}
    assert set(preds) == {("hierarchical", None), ("hybrid", 1), ("hybrid", 2)}
    assert preds[("hybrid", 2)]["predicted_mean"] == 100
    preds = {a: preds[(a, m)] for a, m in (("hierarchical", None), ("hybrid", 1))}
    hier, hyb = preds["hierarchical"], preds["hybrid"]
    assert (hier["predicted_mean"], hier["measured_mean"], hier["seeds"]) == (200, 210, 1)
    assert hier["error_percent"] == pytest.approx(-4.76, abs=0.01)
    assert (hyb["predicted_mean"], hyb["measured_mean"], hyb["m"]) == (100, 80, 1)
    assert hyb["error_percent"] == 25.0
    text = report.predictions_markdown(report.predictions(runs))
    assert "| map1 | differential | 2 | hierarchical | - | 1 | 210 | 200 | -4.8 % |" in text
    assert "| map1 | differential | 2 | hybrid | 1 | 1 | 80 | 100 | +25.0 % ** |" in text


def test_power_rows_per_map(tmp_path):
    rows = [
        {
            "map": mp,
            "kinematics": "differential",
            "arch": "hybrid",
            "n": 4,
            "m": 2,
            "speedup_mean": 3.0,
        }
        for mp in ("map1", "map2")
    ]
    power = {
        ("map1", "differential", "hybrid", 4, 2): 1.25,
        ("map2", "differential", "hybrid", 4, 2): 2.5,
        ("map1", "differential", "hybrid", 4, 3): 9.0,  # another M: not this row's design
    }
    text = report.paper_table_markdown(rows, maps=("map1", "map2"), ns=(4,), power=power)
    assert "| power (W), map1 | 1.25/" in text and "| power (W), map2 | 2.50/" in text


def test_a_swept_m_is_not_shown_as_one_paper_cell():
    rows = [
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "hybrid",
            "n": 4,
            "m": m,
            "speedup_mean": sp,
        }
        for m, sp in ((1, 3.0), (2, 3.5))
    ]
    power = {("map1", "differential", "hybrid", 4, m): 1.25 for m in (1, 2)}
    text = report.paper_table_markdown(rows, maps=("map1",), ns=(4,), power=power)
    hybrid = text[text.index("**hybrid**") :]
    assert "| map1 | M sweep/20, -/15.6, -/15.6 |" in hybrid
    assert "| power (W), map1 | -/2.8, -/3, -/3 |" in hybrid
    one = report.paper_table_markdown(rows[1:], maps=("map1",), ns=(4,), power=power)
    assert "| map1 | 3.5/20, -/15.6, -/15.6 |" in one[one.index("**hybrid**") :]
    assert "| power (W), map1 | 1.25/" in one[one.index("**hybrid**") :]


def test_cells_table_has_spread_power_and_efficiency():
    rows = [
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "hybrid",
            "n": 4,
            "m": 2,
            "reps": 3,
            "cycles_mean": 12345.0,
            "speedup_mean": 4.0,
            "speedup_std": 0.25,
        },
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "hierarchical",
            "n": 4,
            "m": None,
            "reps": 3,
            "cycles_mean": 13000.0,
            "speedup_mean": 3.8,
            "speedup_std": 0.1,
        },
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "single",
            "n": 1,
            "m": None,
            "reps": 1,
            "cycles_mean": 49000,
            "speedup_mean": 1.0,
            "speedup_std": 0.0,
        },
    ]
    designs = [
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "hybrid",
            "n": 4,
            "m": 2,
            "resources": {"lut": 12000},
            "power_w": 0.5,
            "fits_xc7z020": True,
        },
        {
            "map": "map1",
            "kinematics": "differential",
            "arch": "hierarchical",
            "n": 4,
            "m": None,
            "resources": None,
            "power_w": None,
            "fits_xc7z020": None,
            "error": "timed out",
        },
    ]
    lines = report.cells_markdown(rows, designs).splitlines()
    assert (
        "| map1 | differential | hybrid | 4 | 2 | 3 | 12,345 | 4.00 +- 0.25 | 12,000 | 0.500 "
        "| 8.0 | yes |" in lines
    )
    assert (
        "| map1 | differential | hierarchical | 4 | - | 3 | 13,000 | 3.80 +- 0.10 | - | - | - "
        "| - |" in lines
    )
    assert not any("single" in line for line in lines)  # T(1) is the baseline, not a cell


def _report_only_folder(tmp_path):
    """A stopped sweep's folder: 4 of the 6 runs of SPECS finished, one failed, one not run;
    a designs.json with the N = 4 combinatorial design and one of a design not in the runs."""
    out = tmp_path / "res"
    out.mkdir()
    lines = [_fake_result(s, CYCLES[(s.arch, s.seed)]) for s in SPECS[:4]]
    lines.append({"key": SPECS[4].key, "spec": SPECS[4].to_dict(), "error": "build failed"})
    (out / "runs.jsonl").write_text("".join(json.dumps(r) + "\n" for r in lines))
    design = {"map": "map1", "kinematics": "differential", "n": 4, "m": None, "comb_cores": []}
    designs = [
        {**design, "arch": "combinatorial", "power_w": 0.25, "resources": {"lut": 1200}},
        {**design, "arch": "hybrid", "m": 2, "power_w": 0.3, "resources": {"lut": 2400}},
    ]
    (out / "designs.json").write_text(json.dumps(designs))
    return out


SWEEP_ARGS = ["bench", "sweep", "--map", "map1", "--n", "4", "--reps", "2", "--nodes", "100"]
SWEEP_ARGS += ["--arch", "combinatorial,hierarchical"]


def test_recorded_splits_finished_from_failed_and_missing(tmp_path):
    out = _report_only_folder(tmp_path)
    runs, failed, missing = sweep_mod.recorded(SPECS + SPECS[:1], out)
    assert [r["key"] for r in runs] == [s.key for s in SPECS[:4]]
    assert failed == SPECS[4:5] and missing == SPECS[5:]
    got = figures.recorded_designs(runs, out)
    assert [(d["arch"], d["power_w"]) for d in got] == [("combinatorial", 0.25)]
    assert figures.recorded_designs(runs, tmp_path) == []  # no designs.json there


def test_report_only_writes_the_outputs_of_recorded_runs_and_runs_nothing(tmp_path, capsys):
    from hybrid_rrt.cli import main

    out = _report_only_folder(tmp_path)
    before = (out / "runs.jsonl").read_bytes()
    code = main(SWEEP_ARGS + ["--out", str(out), "--report-only", "--json"])
    assert code == 1  # one run of the selection failed
    assert (out / "runs.jsonl").read_bytes() == before
    printed = json.loads(capsys.readouterr().out)
    assert (printed["runs"], printed["failed"], printed["missing"]) == (4, 1, 1)
    assert "sweep_seconds" not in printed
    summary = json.loads((out / "summary.json").read_text())
    speedups = {(r["arch"], r["n"]): r["speedup_mean"] for r in summary["rows"]}
    assert speedups[("combinatorial", 4)] == pytest.approx((4000 / 1000 + 4400 / 1100) / 2)
    assert [d["arch"] for d in summary["designs"]] == ["combinatorial"]
    assert "power" in (out / "measurements.csv").read_text().splitlines()[0]
    table = (out / "table.md").read_text()
    assert "4 runs, 1 failed, reported from runs.jsonl (1 runs of the selection not there)" in table


def test_a_sweep_with_a_roadmap_that_differs_exits_1_and_says_so(tmp_path, capsys):
    """A run whose roadmap failed the model check is in no mean, but the sweep says how many
    there were (summary, table, printed line) and exits 1."""
    from hybrid_rrt.cli import main

    out = tmp_path / "res"
    out.mkdir()
    lines = [
        {**_fake_result(s, CYCLES[(s.arch, s.seed)]), "nodes_per_core": [100 // s.n] * s.n}
        for s in SPECS
    ]
    lines[4] = {**lines[4], "match": False}  # hierarchical, seed 1
    (out / "runs.jsonl").write_text("".join(json.dumps(r) + "\n" for r in lines))
    assert main(SWEEP_ARGS + ["--out", str(out), "--report-only"]) == 1
    assert "6 runs in " in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["mismatched"] == 1
    rows = {(r["arch"], r["n"]): r for r in summary["rows"]}
    hier = rows[("hierarchical", 4)]
    assert (hier["reps"], hier["mismatched"], hier["all_match"]) == (1, 1, False)
    assert hier["speedup_mean"] == pytest.approx(4400 / 2000)  # seed 2 alone
    assert rows[("combinatorial", 4)]["all_match"] is True
    table = (out / "table.md").read_text()
    assert "6 runs, 0 failed, 1 whose roadmap differs from the model" in table
    lines[4] = {**lines[4], "match": True}
    (out / "runs.jsonl").write_text("".join(json.dumps(r) + "\n" for r in lines))
    assert main(SWEEP_ARGS + ["--out", str(out), "--report-only"]) == 0


def test_report_only_refuses_a_folder_without_the_selections_runs(tmp_path, capsys):
    from hybrid_rrt.cli import main

    out = tmp_path / "empty"
    out.mkdir()
    assert main(SWEEP_ARGS + ["--out", str(out), "--report-only"]) == 2
    err = capsys.readouterr().err
    assert err == (
        f"hybrid-rrt: error: --report-only: none of the 6 runs of the selection is in "
        f"{out / 'runs.jsonl'} (run the sweep first)\n"
    )
    assert list(out.iterdir()) == []
    argv = SWEEP_ARGS + ["--out", str(out), "--report-only", "--scheduler", "tcp://h:8786"]
    assert main(argv) == 2
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: --report-only runs nothing: --scheduler has no use with it\n"
    )


def test_ordering_counts_pairs_and_lists_those_out_of_order():
    def run(arch, seed, cycles, n=4, m=None):
        spec = RunSpec("map1", "differential", arch, n, m, seed, 100)
        return {**_fake_result(spec, cycles), "m": m}

    runs = [
        run("combinatorial", 1, 1000),
        run("hybrid", 1, 1000, m=2),
        run("hierarchical", 1, 1010),
        run("combinatorial", 2, 1000),
        run("hybrid", 2, 1001, m=2),
        run("hierarchical", 2, 999),  # out of order
        run("combinatorial", 3, 1000),  # no hierarchical run: no pair
        run("hybrid", 3, 1000, m=2),
        run("combinatorial", 1, 500, n=16),
        run("hybrid", 1, 600, n=16, m=7),
        run("hierarchical", 1, 750, n=16),
    ]
    order = report.ordering(runs)
    assert order == {
        4: {
            "pairs": 2,
            "held": 1,
            "hier_over_comb_max_percent": 1.0,
            "exceptions": [
                {
                    "map": "map1",
                    "kinematics": "differential",
                    "seed": 2,
                    "m": 2,
                    "combinatorial": 1000,
                    "hybrid": 1001,
                    "hierarchical": 999,
                }
            ],
        },
        16: {"pairs": 1, "held": 1, "hier_over_comb_max_percent": 50.0, "exceptions": []},
    }
    md = report.ordering_markdown(order)
    assert "| 4 | 2 | 1 | +1.00 % |" in md and "| 16 | 1 | 1 | +50.00 % |" in md
    assert "| map1 | differential | 4 | 2 | 2 | 1,000 | 1,001 | 999 |" in md
    assert report.ordering_markdown({}) == ""


def test_a_runs_key_names_its_optimisation_only_when_it_is_not_the_default():
    spec = RunSpec("map1", "differential", "core", 1, None, 1, 10000)
    assert spec.key == "map1|differential|core|1|None|1|10000|1|2|mid|verilator"
    o3 = RunSpec("map1", "differential", "core", 1, None, 1, 10000, opt="fastest-run")
    assert o3.key == spec.key + "|fastest-run"
    assert o3.design != spec.design  # another build
    # runs recorded before RunSpec had an opt (the 4d3b733 table's) load with the default and
    # keep their keys; the committed table's runs record it and their keys match too
    legacy = {k: v for k, v in dataclasses.asdict(spec).items() if k != "opt"}
    assert RunSpec(**legacy).key == spec.key and RunSpec(**legacy).opt == "fast-run"
    with open("bench/results/paper-table/runs.jsonl") as f:
        recs = [json.loads(line) for line in f]
    assert all(RunSpec(**rec["spec"]).key == rec["key"] for rec in recs)


def test_check_specs_refuses_an_unknown_optimisation():
    spec = RunSpec("map1", "differential", "core", 1, None, 1, 100, opt="-O3")
    with pytest.raises(ValueError) as exc:
        sweep_mod.check_specs([spec])
    assert str(exc.value) == (
        "Unknown optimisation '-O3' in core N=1 on map1 (differential); choose from "
        "fast-build, fast-run, fastest-run"
    )


def test_report_only_with_opt_selects_the_runs_of_that_build(tmp_path, capsys):
    from hybrid_rrt.cli import main

    out = _report_only_folder(tmp_path)  # runs at the default -Os only
    code = main(SWEEP_ARGS + ["--out", str(out), "--report-only", "--opt", "fastest-run"])
    assert code == 2
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: --report-only: none of the 6 runs of the selection is in "
        f"{out / 'runs.jsonl'} (run the sweep first)\n"
    )


def test_a_run_whose_roadmap_failed_the_check_counts_in_no_summary():
    """summarize, ordering and predictions count the same runs (report.usable): one whose
    roadmap did not match the model is in none of them; one run without a check is."""
    runs = [
        {**_fake_result(s, CYCLES[(s.arch, s.seed)]), "nodes_per_core": [100 // s.n] * s.n}
        for s in SPECS
    ]
    hybrid = RunSpec("map1", "differential", "hybrid", 4, 2, 1, 100)
    runs.append({**_fake_result(hybrid, 1500), "m": 2})
    good = report.summarize(runs)
    assert report.ordering(runs)[4]["pairs"] == 1
    assert any(p["arch"] == "hybrid" for p in report.predictions(runs))
    # the hierarchical run of seed 1 and the hybrid mismatch
    bad = [
        {**r, "match": False}
        if r["spec"]["arch"] in ("hybrid", "hierarchical") and r["spec"]["seed"] == 1
        else r
        for r in runs
    ]
    rows = {(r["arch"], r["n"]): r for r in report.summarize(bad)}
    hier = rows[("hierarchical", 4)]
    assert (hier["reps"], hier["cycles_mean"], hier["mismatched"]) == (1, 2000, 1)
    hybrid_row = rows[("hybrid", 4)]  # its only run failed: a row of 0 reps, no means
    assert (hybrid_row["reps"], hybrid_row["cycles_mean"], hybrid_row["mismatched"]) == (0, None, 1)
    assert hybrid_row["speedup_mean"] is None and not hybrid_row["all_match"]
    assert {(r["arch"], r["reps"]) for r in good if r["n"] == 4} == {
        ("combinatorial", 2),
        ("hierarchical", 2),
        ("hybrid", 1),
    }
    assert report.ordering(bad) == {}
    assert not any(p["arch"] == "hybrid" for p in report.predictions(bad))
    unchecked = [{k: v for k, v in r.items() if k != "match"} for r in runs]
    assert report.summarize(unchecked) == good and report.ordering(unchecked) == report.ordering(
        runs
    )


@pytest.mark.parametrize("mismatch", [None, "hybrid"])
def test_bench_throughput_measure_exits_1_on_a_mismatching_roadmap(
    monkeypatch, capsys, tmp_path, mismatch
):
    """A --measure run whose roadmap differs from the model is a failed check: the figures are
    still written and printed, one line names the system, and the exit code is 1 (not the 2 of
    bad input); all matching gives 0."""
    import hybrid_rrt.bench.core as bench_core
    import hybrid_rrt.sim.system_run as system_run
    from hybrid_rrt import sim
    from hybrid_rrt.cli import main

    monkeypatch.setattr(sim, "available", lambda name: (True, ""))
    # 4 cores, 10 records each at a steady pace: stand-ins for the free-running cores
    monkeypatch.setattr(
        bench_core, "core_stamps", lambda sc, progress=None: [list(range(0, 100, 10))] * 4
    )

    def simulate(sc, arch, **kwargs):
        return {"match": arch != mismatch, "cycles": 120}

    monkeypatch.setattr(system_run, "simulate", simulate)
    argv = ["bench", "throughput", "--n", "4", "--nodes", "40", "--m", "1", "--measure"]
    assert main([*argv, "--out", str(tmp_path), "--json"]) == (1 if mismatch else 0)
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result["mismatched"] == ([mismatch] if mismatch else [])
    assert [r["measured_cycles"] for r in result["rows"]] == [120, 120, 120]
    assert (tmp_path / "throughput-map1-differential-n4.json").exists()
    line = f"hybrid-rrt: the {mismatch} system's roadmap differs from the model"
    assert (line in captured.err.splitlines()) == bool(mismatch)
