"""Sphinx configuration of the hybrid_rrt documentation.

Build it as CI does (warnings are errors): ``python -m sphinx -W -b html docs OUT``.
The pages are Markdown (MyST); the API reference is autodoc of the installed package; the
command-line reference is rendered from the ``hybrid-rrt`` argparse parsers by the
``hybrid-rrt-help`` directive defined below, so it cannot drift from the code.
"""

import contextlib
import io
import os

from docutils import nodes
from sphinx.util.docutils import SphinxDirective

import hybrid_rrt

project = "hybrid_rrt"
author = "the hybrid_rrt authors"
copyright = "the hybrid_rrt authors, BSD-2-Clause"
release = hybrid_rrt.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",  # the NumPy-style "Parameters" sections of the docstrings
    "sphinx.ext.viewcode",
]
source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]

html_theme = "furo"
html_title = f"hybrid_rrt {release}"

autodoc_member_order = "bysource"
# Members are the names a module defines, not the names it re-exports (packages list theirs in
# __all__), so each object is documented once, under the module that defines it.
autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
autodoc_typehints = "description"
napoleon_google_docstring = False
napoleon_numpy_docstring = True
# The Amaranth components document their ports in a "Members" section, as amaranth's own
# library does; rendered like "Parameters".
napoleon_custom_sections = [("Members", "params_style")]


class HybridRrtHelp(SphinxDirective):
    """``hybrid-rrt --help`` and every subcommand's help, as literal blocks under rubrics."""

    has_content = False

    def run(self):
        from hybrid_rrt.cli import build_parser

        parser = build_parser()
        out = []
        for words, sub in _walk(parser, ["hybrid-rrt"]):
            out.append(nodes.rubric(text=" ".join(words)))
            text = _help(sub)
            out.append(nodes.literal_block(text, text, language="text"))
        return out


def _walk(parser, words):
    yield words, parser
    for action in parser._actions:
        choices = getattr(action, "choices", None)
        if action.__class__.__name__ == "_SubParsersAction" and choices:
            for name, sub in choices.items():
                yield from _walk(sub, [*words, name])


def _help(parser):
    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "96"  # argparse wraps to $COLUMNS: a fixed, readable width
    try:
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            parser.print_help()
        return buf.getvalue()
    finally:
        if saved is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = saved


def setup(app):
    app.add_directive("hybrid-rrt-help", HybridRrtHelp)
    return {"parallel_read_safe": True}
