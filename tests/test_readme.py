"""The README's commands and library example work as written."""

import re

from conftest import REPO


def _blocks(lang):
    text = (REPO / "README.md").read_text()
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def test_library_example_runs():
    (code,) = [b for b in _blocks("python") if "RrtSystem" in b]
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert "module my_top" in namespace["text"]
    assert "rrt" in namespace["text"]


def test_readme_opens_with_the_two_fresh_machine_commands():
    first = _blocks("sh")[0]
    commands = [line for line in first.splitlines() if line and not line.startswith("#")]
    assert len(commands) == 2
    # the main job is the default Zedboard design (tests/test_hdl_regen.py checks what it writes)
    assert commands[0] == (
        "python3 -m pip install -e . && hybrid-rrt build zedboard --out build/zedboard"
    )
    assert commands[1] == 'python3 -m pip install -e ".[test]" && python3 -m pytest'
    ci = (REPO / ".ci" / "run").read_text()
    assert commands[1] in ci, ".ci/run must run the README's test command"
