"""The ``ftac`` command line.

Each subcommand lives in ``cosim/commands/<name>.py`` and provides ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``. User errors (:class:`FtacError`, bad
arguments, missing files) print one line on stderr and exit with status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from aircraft.errors import FtacError

__all__ = ["main"]

COMMANDS: tuple[str, ...] = ("trim", "run", "validate", "plot", "batch", "compare")
EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(EXIT_USAGE)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="ftac",
        description="Fault-tolerant 747 control: trim, run, batch, compare plants.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        module = importlib.import_module(f"cosim.commands.{name}")
        cmd = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(cmd)
        cmd.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    os.environ.setdefault("JSBSIM_DEBUG", "0")  # must precede the first FGFDMExec
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except FtacError as exc:
        sys.stderr.write(f"ftac {args.command}: error: {exc}\n")
        return EXIT_USAGE
    except FileNotFoundError as exc:
        sys.stderr.write(f"ftac {args.command}: error: {exc.filename or exc}: file not found\n")
        return EXIT_USAGE
    except KeyboardInterrupt:
        sys.stderr.write(f"ftac {args.command}: interrupted\n")
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
