"""``ftac trim``: trim a plant at a flight condition (placeholder until the model lands)."""

from __future__ import annotations

import argparse

from aircraft.errors import FtacError

HELP = "trim a plant for straight, steady flight"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rest", nargs="*")


def run(args: argparse.Namespace) -> int:
    raise FtacError("'trim' is not implemented yet")
