"""The ``dmp-glde`` command: fit, roll out, evaluate and reproduce without a ROS graph.

Each subcommand lives in its own module of this package, which exposes
``register(subparsers)``; the parser calls ``args.run(args)``, which returns the exit code.
Errors that come from the user's input are ``ValueError``s: they print as one sentence on
stderr with exit code 2.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional

# Subcommand modules, in the order they appear in --help.
_SUBCOMMANDS = ('fit_evaluate', 'segments', 'reproduce', 'parametric')


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='dmp-glde',
        description='Dynamical Movement Primitives with a generalized-logistic delayed goal '
                    '(SCT), IJS and KUL, without a ROS graph.')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND')
    sub.required = True
    for name in _SUBCOMMANDS:
        importlib.import_module(f'{__name__}.{name}').register(sub)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except ValueError as exc:
        print(f'dmp-glde {args.command}: error: {exc}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == '__main__':
    sys.exit(main())
