"""The ``hybrid-rrt`` command line.

Each subcommand lives in its own module of this package and exports ``register(subparsers)``,
which adds its parser and sets ``func`` (a callable taking the parsed args and returning an exit
code). Conventions, shared by every command:

* exit 0 on success, 1 when a check the user asked for fails (e.g. ``--check``) or a
  simulation fails (:class:`hybrid_rrt.sim.runner.SimulationFailed`: a testbench's assertion, a
  watchdog, a build; one ``hybrid-rrt: simulation failed: ...`` line naming the log), 2 with a
  one-line ``hybrid-rrt: error: ...`` message on bad input (no traceback);
* ``--json`` prints exactly one JSON object on stdout;
* library errors (:class:`ValueError` and its subclasses such as
  :class:`hybrid_rrt.maps.MapError`, :class:`CliError`, missing files) are bad input.
"""

import argparse
import importlib
import sys

__all__ = ["main", "CliError", "COMMANDS"]

#: Subcommand modules, in help order.
COMMANDS = (
    "maps",
    "explore",
    "plan",
    "configure",
    "generate",
    "simulate",
    "resources",
    "bench",
    "build",
)


class CliError(Exception):
    """Bad input detected by a command: printed as one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"hybrid-rrt: error: {message}\n")


def build_parser():
    parser = _Parser(
        prog="hybrid-rrt", description="Parallel RRT accelerators in Amaranth for the Zedboard."
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # usage errors (2) and --help (0)
        return exc.code if isinstance(exc.code, int) else 2
    try:
        return int(args.func(args) or 0)
    except (
        CliError,
        ValueError,
        OverflowError,
        FileNotFoundError,
        IsADirectoryError,
        PermissionError,
    ) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if (
            isinstance(exc, (FileNotFoundError, IsADirectoryError, PermissionError))
            and exc.filename
        ):
            msg = f"{exc.strerror}: {exc.filename}"
        print(f"hybrid-rrt: error: {msg}", file=sys.stderr)
        return 2
    except RuntimeError as exc:
        from ..sim.runner import SimulationFailed  # imported by the command that raised it

        if not isinstance(exc, SimulationFailed):
            raise
        print(f"hybrid-rrt: simulation failed: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("hybrid-rrt: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
