"""hybrid_rrt.formal.check's own rules: its arguments, the tools it needs (a failure under CI),
and that it reports a failed assertion, an unreached cover and an unclosed induction apart."""

import pytest
from amaranth import Elaboratable, Module, Mux, Signal
from amaranth.hdl import Assert, Cover

from hybrid_rrt import formal
from hybrid_rrt.formal import FormalError, FormalFailed, ToolMissing, check


class Counter(Elaboratable):
    """A 3-bit counter 0, 1, 2, 3, 4, 0, ...; ``claim(c)`` is asserted, ``reach(c)`` covered."""

    def __init__(self, claim, reach):
        self.claim, self.reach = claim, reach

    def elaborate(self, platform):
        m = Module()
        c = Signal(3)
        m.d.sync += c.eq(Mux(c == 4, 0, c + 1))
        m.d.comb += [Assert(self.claim(c), "the claim"), Cover(self.reach(c))]
        return m


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"mode": "live", "depth": 3}, "Mode must be one of prove, bmc, not 'live'"),
        ({"depth": 0}, "Depth must be a positive integer, not 0"),
        ({"depth": 2, "cover_depth": 0}, "Cover depth must be a positive integer or None, not 0"),
        ({"depth": 2, "name": "a b"}, "Name must be letters, digits, '_', '.' or '-', not 'a b'"),
    ],
)
def test_bad_arguments(kwargs, message):
    kwargs = {"name": "x", **kwargs}
    with pytest.raises(ValueError) as err:
        check(Counter(lambda c, s: c < 5, lambda c: c == 4), **kwargs)
    assert str(err.value) == message


def test_unknown_solver():
    with pytest.raises(
        ValueError, match="^Solver must be one of yices, z3, boolector, not 'cvc9'$"
    ):
        formal.solver_available("cvc9")


def test_missing_tools_fail_under_ci(monkeypatch):
    monkeypatch.setenv("CI", "true")
    monkeypatch.setattr(formal, "_path", lambda: "/nonexistent")
    with pytest.raises(ToolMissing, match="^yowasp-sby is required in CI"):
        formal.require("yices")


@pytest.mark.formal
def test_proof_cover_and_their_failures(tmp_path):
    result = check(
        Counter(lambda c: c < 5, lambda c: c == 4),
        name="ok",
        mode="prove",
        depth=1,
        cover_depth=6,
        workdir=tmp_path / "ok",
    )
    assert result.mode == "prove" and result.solver == formal.DEFAULT_SOLVER
    with pytest.raises(FormalFailed) as err:  # 4 is reached at step 4
        check(
            Counter(lambda c: c < 4, lambda c: c == 3),
            name="bad",
            mode="bmc",
            depth=6,
            workdir=tmp_path / "bad",
        )
    assert err.value.properties == ["the claim"]
    with pytest.raises(FormalFailed) as err:  # 5 is never reached
        check(
            Counter(lambda c: c < 5, lambda c: c == 5),
            name="far",
            mode="bmc",
            depth=2,
            cover_depth=8,
            workdir=tmp_path / "far",
        )
    assert "a cover is unreached" in str(err.value)
    # true (5 is unreachable), but not 1-inductive: from 5, where it holds, comes 6
    with pytest.raises(FormalError, match="task proof ended UNKNOWN"):
        check(
            Counter(lambda c: c != 6, lambda c: c == 4),
            name="open",
            mode="prove",
            depth=1,
            workdir=tmp_path / "open",
        )
    check(
        Counter(lambda c: c != 6, lambda c: c == 4),
        name="closed",
        mode="prove",
        depth=2,
        workdir=tmp_path / "closed",
    )
