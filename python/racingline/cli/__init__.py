"""The ``racingline`` command line: ``racingline tspn solve|bench``, ``racingline demo``, ``plan``, ``batch``,
``smooth``, ``robot`` and ``sequence``.

Bad input gives one line on stderr, ``racingline: error: <file>:<line>: <field> = <value>: <reason>``, and exit
code 2; Ctrl-C during a solve prints the best tour so far and exits with 130. Never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
from typing import Any, List, Optional, Sequence

from ._common import EXIT_BAD_INPUT, EXIT_INTERRUPTED, CliError

__all__ = ["main", "build_parser"]

log = logging.getLogger("racingline")

#: Sub-command modules, each with ``add_parser(subparsers)``. Every one is part of every installation: a
#: module that fails to import is an error of the installation, reported, never a command silently missing.
COMMANDS = ("tspn", "demo", "plan", "verify", "batch", "smooth", "robot", "sequence")


def _version() -> str:
    try:
        from .. import __version__

        return __version__
    except ImportError:  # pragma: no cover - broken installation
        return "unknown"


def _command_modules() -> List[Any]:
    return [importlib.import_module(f"{__name__}.{name}") for name in COMMANDS]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available sub-command."""
    parser = argparse.ArgumentParser(
        prog="racingline",
        description="Robot trajectory optimisation for relaxed effective tasks (TSP with neighbourhoods).",
    )
    parser.add_argument("--version", action="version", version=f"racingline {_version()}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="log progress (-vv: debug)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _command_modules():
        mod.add_parser(sub)
    return parser


def _one_line(e: BaseException) -> str:
    msg = " ".join(str(e).split())
    return msg or type(e).__name__


def _os_error(e: OSError) -> str:
    if e.filename is not None and e.strerror:
        return f"{e.filename}: {e.strerror}"
    return _one_line(e)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs the CLI with ``argv`` (default ``sys.argv[1:]``) and returns the exit code."""
    from .._core import RacinglineError

    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # argparse: --help, --version (0) or a usage error (2)
        return e.code if isinstance(e.code, int) else EXIT_BAD_INPUT
    if not getattr(args, "func", None):
        parser.print_usage(sys.stderr)
        print("racingline: error: a command is required (see racingline --help)", file=sys.stderr)
        return EXIT_BAD_INPUT

    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("racingline: %(message)s"))
    level = logging.WARNING if args.verbose == 0 else logging.INFO if args.verbose == 1 else logging.DEBUG
    old_level = log.level
    log.addHandler(handler)
    log.setLevel(level)
    try:
        return int(args.func(args) or 0)
    except CliError as e:
        print(f"racingline: error: {_one_line(e)}", file=sys.stderr)
        return e.code
    except RacinglineError as e:
        print(f"racingline: error: {_one_line(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader of our output went away (`racingline ... | head`): not an error
        try:
            sys.stdout = open(os.devnull, "w")  # Python flushes stdout again at exit
        except OSError:
            pass
        return 0
    except OSError as e:
        print(f"racingline: error: {_os_error(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ImportError as e:  # an optional component (matplotlib, plotly, ezdxf, ...) is not installed
        print(f"racingline: error: {_one_line(e)} (see the extras in README: pip install 'racingline[plot]')",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("racingline: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        log.removeHandler(handler)
        log.setLevel(old_level)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
