"""Generator of the built-in maps (run once; its output is committed under ``maps/data``).

``python -m hybrid_rrt.maps.generate`` rewrites the files. The maps are stored rather than
generated at import time so that a NumPy release that changes its random streams cannot change
the maps every result refers to.

* 2-D maps are 128 x 128 cells (16,384 bits, one RAMB18); 3-D maps are 64 x 64 x 8 cells
  (32,768 bits, one RAMB36).
* Map 1: scattered obstacles. Map 2: narrow passages (walls with gaps of 3 cells).
  Map 3: rooms joined by doors (a maze of rooms).
* Every map's free space is one connected component (4-connected in 2-D, 6-connected in 3-D):
  the generator fills pockets that are cut off.
"""

import os

import numpy as np
from scipy import ndimage

from .grid import OccupancyGrid

SIZE_2D = (128, 128)
SIZE_3D = (64, 64, 8)
DATA = os.path.join(os.path.dirname(__file__), "data")


def _keep_largest_component(blocked):
    free = ~blocked
    structure = ndimage.generate_binary_structure(blocked.ndim, 1)
    labels, count = ndimage.label(free, structure=structure)
    if count <= 1:
        return blocked
    sizes = ndimage.sum_labels(free, labels, index=np.arange(1, count + 1))
    keep = 1 + int(np.argmax(sizes))
    return labels != keep


def map1_2d(rng):
    b = np.zeros(SIZE_2D[::-1], dtype=bool)
    yy, xx = np.mgrid[0 : SIZE_2D[1], 0 : SIZE_2D[0]]
    for _ in range(34):
        w, h = rng.integers(3, 11, size=2)
        x, y = rng.integers(4, SIZE_2D[0] - 14, size=2)
        b[y : y + h, x : x + w] = True
    for _ in range(14):
        r = rng.integers(2, 6)
        cx, cy = rng.integers(8, SIZE_2D[0] - 8, size=2)
        b |= (xx - cx) ** 2 + (yy - cy) ** 2 <= r * r
    b[0:12, 0:12] = False  # keep the corners open for start states
    b[-12:, -12:] = False
    return b


def map2_2d(rng):
    b = np.zeros(SIZE_2D[::-1], dtype=bool)
    n = SIZE_2D[0]
    for x in (30, 62, 94):  # vertical walls, 3 cells thick, two 3-cell gaps each
        b[:, x : x + 3] = True
        for gy in rng.choice(np.arange(6, n - 9), size=2, replace=False):
            b[gy : gy + 3, x : x + 3] = False
    for y, (x0, x1) in ((40, (0, 30)), (84, (33, 62)), (52, (65, 94)), (90, (97, n))):
        b[y : y + 3, x0:x1] = True  # horizontal walls inside the bays, one gap each
        gx = rng.integers(x0 + 3, x1 - 6)
        b[y : y + 3, gx : gx + 3] = False
    return b


def map3_2d(rng):
    n = SIZE_2D[0]
    rooms = 4
    size = n // rooms
    b = np.zeros(SIZE_2D[::-1], dtype=bool)
    for k in range(1, rooms):
        b[:, k * size - 1 : k * size + 1] = True
        b[k * size - 1 : k * size + 1, :] = True
    # Doors: a random spanning tree of the room graph plus two extra doors.
    edges = []
    for i in range(rooms):
        for j in range(rooms):
            if i + 1 < rooms:
                edges.append(((i, j), (i + 1, j)))
            if j + 1 < rooms:
                edges.append(((i, j), (i, j + 1)))
    order = rng.permutation(len(edges))
    parent = {(i, j): (i, j) for i in range(rooms) for j in range(rooms)}

    def find(a):
        while parent[a] != a:
            a = parent[a]
        return a

    doors, extra = [], []
    for e in order:
        a, c = edges[e]
        if find(a) != find(c):
            parent[find(a)] = find(c)
            doors.append(edges[e])
        else:
            extra.append(edges[e])
    doors += extra[:2]
    for (i, j), (i2, j2) in doors:
        off = rng.integers(6, size - 10)
        if i2 == i + 1:  # door in the vertical wall between column i and i+1
            x = i2 * size - 1
            b[j * size + off : j * size + off + 4, x : x + 2] = False
        else:  # door in the horizontal wall between row j and j+1
            y = j2 * size - 1
            b[y : y + 2, i * size + off : i * size + off + 4] = False
    for _ in range(20):  # furniture
        w, h = rng.integers(2, 6, size=2)
        x, y = rng.integers(2, n - 8, size=2)
        b[y : y + h, x : x + w] = True
    b[1:8, 1:8] = False
    return b


def map1_3d(rng):
    nx, ny, nz = SIZE_3D
    b = np.zeros((nz, ny, nx), dtype=bool)
    for _ in range(22):  # pillars of random height
        w, d = rng.integers(2, 7, size=2)
        x, y = rng.integers(2, nx - 8, size=2)
        b[: rng.integers(3, nz + 1), y : y + d, x : x + w] = True
    for _ in range(12):  # floating blocks
        w, d, h = rng.integers(2, 6), rng.integers(2, 6), rng.integers(1, 3)
        x, y, z = rng.integers(2, nx - 7), rng.integers(2, ny - 7), rng.integers(2, nz - 2)
        b[z : z + h, y : y + d, x : x + w] = True
    b[:, 0:6, 0:6] = False
    return b


def map2_3d(rng):
    nx, ny, nz = SIZE_3D
    b = np.zeros((nz, ny, nx), dtype=bool)
    for x in (15, 31, 47):  # walls with two 3x3 windows at random heights
        b[:, :, x : x + 2] = True
        for _ in range(2):
            wy = rng.integers(3, ny - 6)
            wz = rng.integers(0, nz - 3)
            b[wz : wz + 3, wy : wy + 3, x : x + 2] = False
    b[5:6, :, 0:15] = True  # a low ceiling slab in the first bay, with a hole
    b[5:6, 20:24, 4:8] = False
    return b


def map3_3d(rng):
    nx, ny, nz = SIZE_3D
    b = np.zeros((nz, ny, nx), dtype=bool)
    size = nx // 2
    b[:, :, size - 1 : size + 1] = True
    b[:, size - 1 : size + 1, :] = True
    b[4:5, :, :] = True  # a floor between two storeys
    for z0 in (0, 5):  # doors in each storey
        h = 3 if z0 == 0 else 3
        for k in range(2):
            off = rng.integers(4, size - 8)
            b[z0 : z0 + h, k * size + off : k * size + off + 4, size - 1 : size + 1] = False
            off = rng.integers(4, size - 8)
            b[z0 : z0 + h, size - 1 : size + 1, k * size + off : k * size + off + 4] = False
    # Stairwells: holes in the floor, one per room.
    for x, y in ((6, 6), (size + 8, 10), (10, size + 9), (size + 12, size + 12)):
        b[4:5, y : y + 4, x : x + 4] = False
    for _ in range(10):
        w, d = rng.integers(2, 5, size=2)
        x, y, z = rng.integers(2, nx - 6), rng.integers(2, ny - 6), rng.choice([0, 5])
        b[z : z + 2, y : y + d, x : x + w] = True
    b[0:3, 1:5, 1:5] = False
    return b


GENERATORS = {
    "map1": (map1_2d, map1_3d, "scattered obstacles"),
    "map2": (map2_2d, map2_3d, "narrow passages"),
    "map3": (map3_2d, map3_3d, "rooms and doors"),
}


def generate_all(seed=2026):
    maps = {}
    for k, (name, (g2, g3, _)) in enumerate(GENERATORS.items()):
        rng = np.random.default_rng([seed, k])
        maps[name] = OccupancyGrid(_keep_largest_component(g2(rng)), resolution=0.1, name=name)
        maps[name + "-3d"] = OccupancyGrid(
            _keep_largest_component(g3(rng)), resolution=0.1, name=name + "-3d"
        )
    return maps


def main():
    os.makedirs(DATA, exist_ok=True)
    for name, grid in generate_all().items():
        ext = ".npy" if grid.ndim == 3 else ".yaml"
        grid.save(os.path.join(DATA, name + ext))
        print(f"{name}: {grid!r}, BRAM {grid.bram}")


if __name__ == "__main__":
    main()
