"""``ftac batch``: not available yet."""

from __future__ import annotations

import argparse

from aircraft.errors import FtacError

HELP = "batch (not available yet)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rest", nargs="*")


def run(args: argparse.Namespace) -> int:
    raise FtacError("'batch' is not implemented yet")
