import re

import pytest

from hybrid_rrt.model.lfsr import TAPS, WIDTH, Lfsr, step


def _matrix():
    """Columns of the GF(2) matrix of one LFSR step (step is linear)."""
    return [step(1 << j)[0] for j in range(WIDTH)]


def _apply(m, v):
    out = 0
    j = 0
    while v:
        if v & 1:
            out ^= m[j]
        v >>= 1
        j += 1
    return out


def _mul(a, b):
    return [_apply(a, col) for col in b]


def _power(m, e):
    result = [1 << j for j in range(WIDTH)]
    base = m
    while e:
        if e & 1:
            result = _mul(base, result)
        base = _mul(base, base)
        e >>= 1
    return result


def test_polynomial_is_primitive_so_the_period_is_maximal():
    """The step matrix has order exactly 2**32 - 1: every non-zero state is visited."""
    m = _matrix()
    identity = [1 << j for j in range(WIDTH)]
    order = (1 << 32) - 1
    assert _power(m, order) == identity
    for p in (3, 5, 17, 257, 65537):  # the prime factors of 2**32 - 1
        assert _power(m, order // p) != identity


def test_taps_name_the_polynomial():
    # x^32 + x^22 + x^2 + x + 1 in right-shift Galois form: bits e - 1 for each exponent e > 0.
    assert TAPS == (1 << 31) | (1 << 21) | (1 << 1) | (1 << 0)


def test_draw_packs_step_outputs_lsb_first():
    lfsr = Lfsr(0xACE1)
    state = 0xACE1
    bits = []
    for _ in range(48):
        state, b = step(state)
        bits.append(b)
    assert lfsr.draw(16) == sum(b << i for i, b in enumerate(bits[:16]))
    assert lfsr.draw(32) == sum(b << i for i, b in enumerate(bits[16:48]))
    assert lfsr.state == state


def test_no_short_cycle_and_balanced_bits():
    lfsr = Lfsr(1)
    seen = set()
    ones = 0
    for _ in range(5000):
        v = lfsr.draw(16)
        ones += bin(v).count("1")
        seen.add(lfsr.state)
    assert len(seen) == 5000
    assert abs(ones / (5000 * 16) - 0.5) < 0.01


def test_seed_validation():
    with pytest.raises(ValueError, match=re.escape("Seed must be non-zero (0 locks the LFSR up)")):
        Lfsr(0)
    with pytest.raises(
        ValueError, match=re.escape("Seed must be in the range 1 to 4294967295, not 4294967296")
    ):
        Lfsr(1 << 32)
    with pytest.raises(TypeError, match=re.escape("Seed must be an integer, not '7'")):
        Lfsr("7")
