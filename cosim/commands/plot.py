"""``ftac plot DIR``: redraw the figures of a run directory from its files."""

from __future__ import annotations

import argparse
import sys

from cosim.plots import draw_run_figures

__all__ = ["HELP", "add_arguments", "run"]

HELP = "redraw the figures of a run directory (written by 'ftac run')"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("run_dir", metavar="DIR", help="run directory")


def run(args: argparse.Namespace) -> int:
    """Draw ``DIR/figures/*.png`` and list them."""
    written = draw_run_figures(args.run_dir)
    for path in written:
        sys.stdout.write(f"{path}\n")
    return 0
