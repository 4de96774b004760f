"""Collision check of a new node and of the edge to it: exact cell traversal, no division.

A cell is one map cell = 256 raw Q24.8 units, so the cell of a coordinate is ``c >> 8``. The edge
from ``p0`` (the parent, already in the tree and therefore in a free cell) to ``p1`` (the new node)
is checked by visiting, in order, every cell the segment passes through (Amanatides & Woo's
traversal, written in integers). Its exactness is the guarantee the issue asks for: every cell
whose interior the segment meets is visited, so no accepted edge passes through a blocked cell.
The new node's own cell is the last cell visited.

Per axis ``a`` (x, y[, z]):

* ``c_a = p0_a >> 8`` (current cell), ``e_a = p1_a >> 8`` (end cell),
  ``n_a = |e_a - c_a|`` (cell steps still to take on this axis), ``d_a = |p1_a - p0_a|``;
* ``b_a``: raw distance from ``p0`` to the first cell boundary in the direction of travel:
  ``((c_a + 1) << 8) - p0_a`` when moving up, ``p0_a - (c_a << 8)`` when moving down.

The segment reaches the ``k``-th boundary on axis ``a`` at parameter ``t = (b_a + 256 k) / d_a``.
Comparing ``t_a < t_b`` is done by cross-multiplying, so the traversal keeps, for each pair of
axes ``a < b``, ``E_ab = b_a * d_b - b_b * d_a`` (``t_a <= t_b`` iff ``E_ab <= 0``). A step on axis
``a`` moves its next boundary 256 further (``b_a += 256``): every ``E_aq`` (``q > a``) gains
``d_q << 8`` and every ``E_qa`` (``q < a``) loses ``d_q << 8``. The loop needs only adds and
shifts; the initial products are ``9 x 14``-bit multiplies (``b <= 256``, ``d < 2**14``).

Each step takes the axis with the earliest boundary among those with ``n_a > 0``; ties go to the
lowest axis (x, then y, then z). After the step ``c_a`` moves by one cell and that cell is read.
The traversal stops at the first blocked (or out-of-grid) cell: the edge is rejected. The
parent's cell is not read (it is known free), so an edge inside one cell costs no read.

``check_edge`` returns ``(free, reads)`` where ``reads`` counts map reads (out-of-grid cells are
decided without a read).
"""

__all__ = ["check_edge", "edge_cells", "CELL_SHIFT"]

#: log2 of raw units per cell.
CELL_SHIFT = 8
CELL = 1 << CELL_SHIFT


def edge_cells(p0, p1):
    """The cells visited from ``p0`` to ``p1``, in order, excluding ``p0``'s cell."""
    dims = len(p0)
    c = [v >> CELL_SHIFT for v in p0]
    n, d, s, b = [], [], [], []
    for a in range(dims):
        e = p1[a] >> CELL_SHIFT
        step = 1 if e > c[a] else -1
        n.append(abs(e - c[a]))
        d.append(abs(p1[a] - p0[a]))
        s.append(step)
        b.append(((c[a] + 1) << CELL_SHIFT) - p0[a] if step > 0 else p0[a] - (c[a] << CELL_SHIFT))
    # E[a][b] = b_a * d_b - b_b * d_a, kept for a < b.
    E = {(a, q): b[a] * d[q] - b[q] * d[a] for a in range(dims) for q in range(a + 1, dims)}
    cells = []
    while True:
        pick = -1
        for a in range(dims):
            if n[a] == 0:
                continue
            earliest = True
            for q in range(dims):
                if q == a or n[q] == 0:
                    continue
                if q > a and E[(a, q)] > 0:  # t_a > t_q
                    earliest = False
                elif q < a and E[(q, a)] <= 0:  # t_q <= t_a: the lower axis wins ties
                    earliest = False
            if earliest:
                pick = a
                break
        if pick < 0:
            return cells
        a = pick
        c[a] += s[a]
        n[a] -= 1
        for q in range(dims):
            if q > a:
                E[(a, q)] += d[q] << CELL_SHIFT
            elif q < a:
                E[(q, a)] -= d[q] << CELL_SHIFT
        cells.append(tuple(c))


def check_edge(grid_blocked, shape, p0, p1):
    """Whether the edge ``p0 -> p1`` (raw Q24.8 tuples) is free, and the map reads it cost.

    ``grid_blocked`` is indexed ``[y, x]`` or ``[z, y, x]``; ``shape`` is ``(x, y[, z])``.
    """
    reads = 0
    for cell in edge_cells(p0, p1):
        for v, lim in zip(cell, shape):
            if not 0 <= v < lim:
                return False, reads
        reads += 1
        if grid_blocked[cell[::-1]]:
            return False, reads
    return True, reads
