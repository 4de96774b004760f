"""``hybrid-rrt maps``: list the built-in maps, or draw one."""

from ..maps.builtin import describe_builtin
from . import CliError
from .common import PICTURE, POSITIVE, print_json, read_map


def register(sub):
    p = sub.add_parser("maps", help="list the built-in maps or draw one")
    p.add_argument("--show", metavar="MAP", help="a built-in map name or a map file to draw")
    p.add_argument(
        "--out",
        metavar="FILE.png",
        type=PICTURE,
        help="where --show writes its picture (.png, .pdf or .svg; .png is added "
        "to a name without a suffix)",
    )
    p.add_argument(
        "--grid",
        type=POSITIVE,
        default=None,
        metavar="CELLS",
        help="resample the shown map conservatively to at most CELLS per axis",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    if args.show is None:
        for flag, value in (("--out", args.out), ("--grid", args.grid)):
            if value is not None:
                raise CliError(f"{flag} needs --show MAP")
        rows = describe_builtin()
        if args.json:
            print_json(
                {
                    "maps": [
                        {
                            "name": n,
                            "dims": d,
                            "shape": list(s),
                            "description": desc,
                            "bram_bits": b["bits"],
                            "ramb18": b["ramb18"],
                            "ramb36": b["ramb36"],
                        }
                        for n, d, s, desc, b in rows
                    ]
                }
            )
        else:
            print(f"{'name':10s} {'dims':>4s} {'cells':>10s}  {'BRAM':>14s}  description")
            for n, d, s, desc, b in rows:
                cells = "x".join(map(str, s))
                unit = f"{b['ramb18']} RAMB18" if b["fits_ramb18"] else f"{b['ramb36']} RAMB36"
                print(f"{n:10s} {d:4d} {cells:>10s}  {unit:>14s}  {desc}")
            print(
                "A family name (map1) means the 2-D map for ground robots and the 3-D one "
                "(map1-3d) for aerial robots."
            )
        return 0
    spec = args.show
    grid = read_map(spec)
    if args.grid:
        grid = grid.resample(args.grid if grid.ndim == 2 else (args.grid, args.grid, grid.shape[2]))
    info = {
        "name": grid.name,
        "dims": grid.ndim,
        "shape": list(grid.shape),
        "resolution_m": grid.resolution,
        "free_fraction": round(grid.free_fraction, 4),
        "bram": grid.bram,
    }
    if args.out:
        from ..plot import draw_map

        draw_map(grid, args.out)
        info["picture"] = args.out
    if args.json:
        print_json(info)
    else:
        b = grid.bram
        print(
            f"{grid!r}\nBRAM image {b['bits']} bits: {b['ramb18']} RAMB18 / {b['ramb36']} "
            f"RAMB36" + (f"\npicture: {args.out}" if args.out else "")
        )
    return 0
