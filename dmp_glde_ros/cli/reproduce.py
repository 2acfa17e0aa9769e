"""``dmp-glde reproduce EXPERIMENT``: the paper's experiments on ../shared/datasets.

Each experiment is a module of ``dmp_glde_ros.experiments`` exposing
``register(subparsers)``, which adds its sub-parser and sets ``run``.
"""
from __future__ import annotations

import argparse
import importlib

_EXPERIMENTS = ('fig3', 'table2')


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser('reproduce', help='reproduce an experiment of the paper')
    experiments = parser.add_subparsers(dest='experiment', metavar='EXPERIMENT')
    experiments.required = True
    for name in _EXPERIMENTS:
        importlib.import_module(f'dmp_glde_ros.experiments.{name}').register(experiments)
