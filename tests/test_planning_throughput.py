"""The throughput model (:mod:`hybrid_rrt.planning.throughput`) on stamps whose answer is known
by hand; the model against measured systems is a benchmark (``hybrid-rrt bench throughput
--measure``, bench/results/throughput/)."""

import pytest

from hybrid_rrt.planning.throughput import bounds, predict_cycles

EVERY_CYCLE = [list(range(20)) for _ in range(4)]  # 4 cores, a record each per cycle


def test_combinatorial_takes_records_when_the_cores_emit_them():
    stamps = [[0, 2, 4, 6], [1, 3, 5, 7]]
    assert predict_cycles(stamps, 4, "combinatorial") == 4  # records at 0, 1, 2, 3
    assert predict_cycles(stamps, 8, "combinatorial") == 8
    assert predict_cycles(EVERY_CYCLE, 10, "combinatorial") == 3  # 4 per cycle


def test_hierarchy_root_moves_one_record_per_cycle():
    assert predict_cycles(EVERY_CYCLE, 10, "hierarchical") == 10
    # slow cores: the root idles, the cores set the pace
    slow = [[0, 10, 20], [5, 15, 25]]
    assert predict_cycles(slow, 6, "hierarchical") == 26
    # a burst queues: 3 records at cycle 0 leave at 0, 1, 2
    assert predict_cycles([[0], [0], [0]], 3, "hierarchical") == 3


def test_hybrid_adds_its_combinatorial_cores_to_the_root():
    # 2 combinatorial cores (2 per cycle) + the root (1 per cycle of the other two)
    assert predict_cycles(EVERY_CYCLE, 9, "hybrid", comb_cores=[0, 3]) == 3
    assert predict_cycles(EVERY_CYCLE, 9, "hybrid", comb_cores=[]) == 9
    assert predict_cycles(EVERY_CYCLE, 9, "hybrid", comb_cores=range(4)) == predict_cycles(
        EVERY_CYCLE, 9, "combinatorial"
    )


def test_orders_the_architectures_as_the_networks_allow():
    combinatorial = predict_cycles(EVERY_CYCLE, 40, "combinatorial")
    hybrid = predict_cycles(EVERY_CYCLE, 40, "hybrid", comb_cores=[1])
    hierarchical = predict_cycles(EVERY_CYCLE, 40, "hierarchical")
    assert combinatorial < hybrid < hierarchical


def test_bounds():
    b = bounds(EVERY_CYCLE, 10, "hybrid", comb_cores=[0])
    assert b == {"cores": 3, "root": 0}  # core 0 alone delivers 20 >= 10
    assert bounds(EVERY_CYCLE, 30, "hybrid", comb_cores=[0]) == {"cores": 8, "root": 10}
    assert bounds(EVERY_CYCLE, 30, "hierarchical")["root"] == 30
    assert bounds(EVERY_CYCLE, 30, "combinatorial")["root"] == 0


@pytest.mark.parametrize(
    "stamps,target,arch,comb,message",
    [
        ([], 1, "hierarchical", None, "At least one core's stamps are needed"),
        ([[0]], 1, "ring", None, "Architecture must be one of hierarchical, combinatorial, "),
        (
            [[0]],
            2,
            "hierarchical",
            None,
            "Target must be 1 to the 1 records the stamps",
        ),
        ([[0]], 1, "hybrid", None, "A hybrid needs its combinatorial cores"),
        ([[0]], 1, "hybrid", [1], "Combinatorial cores must be indices below 1, not [1]"),
        ([[-1]], 1, "hierarchical", None, "Stamps must be cycles after start (>= 0)"),
    ],
)
def test_errors(stamps, target, arch, comb, message):
    with pytest.raises(ValueError) as info:
        predict_cycles(stamps, target, arch, comb_cores=comb)
    assert str(info.value).startswith(message)


def test_root_queue_matches_its_recurrence_on_random_stamps():
    """predict_cycles' vectorised root against the recurrence it unrolls, served(t) =
    min(served(t - 1) + 1, queued(t)), run cycle by cycle on random bursty stamps."""
    import numpy as np

    from hybrid_rrt.planning.throughput import _arrivals

    rng = np.random.default_rng(7)
    for _ in range(20):
        stamps = [sorted(rng.integers(0, 300, rng.integers(1, 120)).tolist()) for _ in range(5)]
        total = sum(len(s) for s in stamps)
        target = int(rng.integers(1, total + 1))
        horizon = max(max(s) for s in stamps) + target + 2
        queued = _arrivals(stamps, horizon)
        served, prev = [], 0
        for t in range(horizon):
            prev = min(prev + 1, int(queued[t]))
            served.append(prev)
        expected = next(t for t in range(horizon) if served[t] >= target) + 1
        assert predict_cycles(stamps, target, "hierarchical") == expected
