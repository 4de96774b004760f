"""Pictures: maps and roadmaps (matplotlib, no display needed)."""

import numpy as np

__all__ = ["draw_map", "draw_roadmap"]


def _figure(grid, title):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    nx, ny = grid.shape[:2]
    fig, ax = plt.subplots(figsize=(6.4, 6.4 * ny / nx + 0.4))
    img = grid.blocked if grid.ndim == 2 else grid.blocked.mean(axis=0)
    ax.imshow(
        img,
        origin="lower",
        cmap="Greys",
        vmin=0,
        vmax=1,
        extent=(0, nx, 0, ny),
        interpolation="nearest",
    )
    ax.set_xlim(0, nx)
    ax.set_ylim(0, ny)
    ax.set_xlabel("x (cells)")
    ax.set_ylabel("y (cells)")
    ax.set_title(title)
    return fig, ax, plt


def draw_map(grid, path, *, title=None):
    """Save a picture of ``grid`` (3-D maps: grey level = fraction of blocked levels)."""
    fig, ax, plt = _figure(grid, title or f"{grid.name} ({'x'.join(map(str, grid.shape))})")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def draw_roadmap(grid, records, path, *, n_cores=None, title=None, colours=None, labels=None):
    """Save the trees of a roadmap on its map, one colour per core (top view for 3-D).

    ``records`` are ``(core, index, parent, state)``; edges go from each node to its parent.
    ``colours`` maps a core to a colour (default: a qualitative colour map per core);
    ``labels`` maps a colour to a legend label.
    """
    from matplotlib.collections import LineCollection

    recs = list(records)
    n = n_cores or (1 + max((r[0] for r in recs), default=0))
    fig, ax, plt = _figure(grid, title or f"{len(recs)} nodes, {n} cores on {grid.name}")
    pos = {}
    for core, index, _parent, state in recs:
        pos[(core, index)] = (state[0] / 256.0, state[1] / 256.0)
    cmap = plt.get_cmap("tab20" if n > 10 else "tab10")
    segs = {}
    for core, index, parent, _state in recs:
        if index == parent or (core, parent) not in pos:
            continue
        c = colours(core) if colours else cmap(core % cmap.N)
        segs.setdefault(c, []).append([pos[(core, parent)], pos[(core, index)]])
    for c, s in segs.items():
        ax.add_collection(
            LineCollection(s, colors=[c], linewidths=0.6, label=labels.get(c) if labels else None)
        )
    roots = np.array([p for (core, i), p in pos.items() if i == 0])
    if len(roots):
        ax.plot(roots[:, 0], roots[:, 1], "k*", markersize=7, label="starts")
    if labels:
        ax.legend(loc="upper right", fontsize=8)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
