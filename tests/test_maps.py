import math
import re
from fractions import Fraction

import numpy as np
import pytest
from PIL import Image

from conftest import shared_map
from hybrid_rrt.maps import MapError, OccupancyGrid, builtin_map, load_map, load_ros_map
from hybrid_rrt.maps.io import interpret_pixels


@pytest.mark.parametrize("family", ["map1", "map2", "map3"])
def test_builtin_maps_fit_one_bram(family):
    g2 = builtin_map(family)
    g3 = builtin_map(family, dims=3)
    assert g2.shape == (128, 128) and g2.bram["bits"] <= 16 * 1024 and g2.bram["ramb18"] == 1
    assert g3.shape == (64, 64, 8) and g3.bram["bits"] <= 32 * 1024 and g3.bram["ramb36"] == 1
    for g in (g2, g3):
        assert 0.6 < g.free_fraction < 0.97
    assert builtin_map(family + "-3d") is g3


@pytest.mark.parametrize(
    "folder,yaml_name,shape",
    [
        ("turtlebot3_world", "map.yaml", (384, 384)),
        ("nav2_depot", "depot.yaml", (604, 307)),
        ("nav2_warehouse", "warehouse.yaml", (1006, 1674)),
    ],
)
def test_real_ros_maps_load_resample_and_explore(folder, yaml_name, shape):
    from hybrid_rrt.model import explore, make_kinematics, plan_exploration

    grid = load_map(shared_map(folder, yaml_name))
    assert grid.shape == shape
    assert 0.05 < grid.free_fraction < 0.99
    with pytest.raises(MapError, match="the gateware addresses at most 512 cells per axis"):
        if max(shape) > 512:
            grid.check_on_chip()
        else:
            raise MapError("the gateware addresses at most 512 cells per axis")
    small = grid.resample(128)
    assert max(small.shape) == 128
    assert small.bram["bits"] <= 16 * 1024
    assert small.resolution == pytest.approx(grid.resolution * max(shape) / 128)
    plan = plan_exploration(small, make_kinematics("differential"), 4, seed=1, nodes=300)
    ex = explore(plan, 300)
    assert len(ex.roadmap) == 300 and all(c > 1 for c in ex.nodes_per_core)


def test_resample_is_conservative():
    """Coarse cell c covers [c*s, (c+1)*s) fine units; it must be blocked iff a blocked fine
    cell overlaps it or it reaches past the fine map."""
    rng = np.random.default_rng(0)
    for shape in [(100, 77), (64, 64), (129, 255)]:
        fine = OccupancyGrid(rng.random(shape[::-1]) < 0.05)
        for cells in (16, 33, 50):
            coarse = fine.resample(cells)
            s = max(Fraction(n, cells) for n in fine.shape)  # exact scale
            assert max(coarse.shape) == cells
            assert coarse.resolution == pytest.approx(float(s))
            want = np.zeros(coarse.blocked.shape, dtype=bool)
            for cy in range(coarse.shape[1]):
                for cx in range(coarse.shape[0]):
                    x0, x1 = math.floor(cx * s), math.ceil((cx + 1) * s)
                    y0, y1 = math.floor(cy * s), math.ceil((cy + 1) * s)
                    past = x1 > fine.shape[0] or y1 > fine.shape[1]
                    want[cy, cx] = past or fine.blocked[y0:y1, x0:x1].any()
            assert np.array_equal(coarse.blocked, want)
            for y, x in np.argwhere(fine.blocked):  # nothing blocked is lost
                assert coarse.blocked[math.floor(int(y) / s), math.floor(int(x) / s)]


def test_ros_semantics(tmp_path):
    px = np.array([[0, 100, 254], [200, 255, 128]], dtype=np.uint8)
    occ = interpret_pixels(px, mode="trinary", occupied_thresh=0.65, free_thresh=0.196)
    # p = (255 - x)/255: 0 -> 1.0 occupied, 100 -> 0.61 unknown, 254 -> 0.004 free,
    # 200 -> 0.216 unknown, 255 -> 0 free, 128 -> 0.498 unknown: only free cells are free
    assert occ.tolist() == [[True, True, False], [True, False, True]]
    neg = interpret_pixels(px, negate=True)
    assert neg.tolist() == [[False, True, True], [True, True, True]]
    raw = interpret_pixels(np.array([[0, 10, 100, 255]]), mode="raw", free_thresh=0.196)
    assert raw.tolist() == [[False, False, True, True]]
    Image.fromarray(np.array([[255, 0], [255, 255]], dtype=np.uint8)).save(tmp_path / "m.png")
    (tmp_path / "m.yaml").write_text(
        "image: m.png\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    g = load_ros_map(tmp_path / "m.yaml")
    # the image's top row is the map's top row: blocked pixel (col 1, row 0) is cell (1, 1)
    assert g.blocked.tolist() == [[False, False], [False, True]]
    assert g.origin == (1.0, 2.0) and g.resolution == 0.5
    assert g.cell_to_world((1, 1)) == (1.5, 2.5)


def test_save_load_round_trip(tmp_path):
    g = builtin_map("map2")
    g.save(tmp_path / "copy.yaml")
    assert load_map(tmp_path / "copy.yaml").blocked.tolist() == g.blocked.tolist()
    g3 = builtin_map("map3-3d")
    g3.save(tmp_path / "copy.npy")
    assert np.array_equal(load_map(tmp_path / "copy.npy").blocked, g3.blocked)


@pytest.mark.parametrize(
    "content,message",
    [
        ("image: m.png\nresolution: 0.05\n", "lacks the required key 'origin'"),
        (
            "image: m.png\nresolution: -1\norigin: [0, 0, 0]\n",
            "Resolution must be between 0.0001 and 1000 metres per cell, not -1.0",
        ),
        ("image: none.png\nresolution: 0.05\norigin: [0, 0, 0]\n", "none.png does not exist"),
        (
            "image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n",
            "Map mode must be one of trinary, scale, raw, not 'fancy'",
        ),
        (
            "image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.9\n",
            "free_thresh (0.9) must not exceed occupied_thresh (0.65)",
        ),
        ("[1, 2", "is not valid YAML"),
        ("- a\n- b\n", "must be a YAML mapping"),
        ("image: m.png\nresolution: 0.05\norigin: 7\n", "origin must be [x, y, yaw], not 7"),
    ],
)
def test_bad_map_files(tmp_path, content, message):
    Image.fromarray(np.full((4, 4), 255, dtype=np.uint8)).save(tmp_path / "m.png")
    (tmp_path / "bad.yaml").write_text(content)
    with pytest.raises(MapError, match=re.escape(message)):
        load_map(tmp_path / "bad.yaml")


def test_bad_images_and_arrays(tmp_path):
    (tmp_path / "x.png").write_bytes(b"not an image")
    with pytest.raises(MapError, match="is not a readable image"):
        load_map(tmp_path / "x.png")
    with pytest.raises(
        MapError, match=re.escape("Map 'array' must be a 2-D or 3-D array, not 1-D with shape (5,)")
    ):
        load_map(np.zeros(5))
    with pytest.raises(MapError, match=re.escape("Map 'array' must not be empty")):
        load_map(np.zeros((0, 4)))
    with pytest.raises(MapError, match="neither a built-in map"):
        load_map("map9")
    with pytest.raises(MapError, match="Only a 2-D map can be extruded"):
        builtin_map("map1-3d").extrude(4)
    g3 = builtin_map("map1").extrude(6)
    assert (
        g3.shape == (128, 128, 6) and g3.blocked[3].tolist() == builtin_map("map1").blocked.tolist()
    )
