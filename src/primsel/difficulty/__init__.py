"""The difficulty study (not in the paper): the motion study at levels of difficulty.

A level is a planar arm of n links among its own obstacle distribution (config
``difficulty.levels``); the motion study's pipeline runs on it unchanged, and this package
adds what a level needs beyond that (docs/difficulty.md).

Modules
-------
levels  a level's ``motion`` section, the planners from scratch per level, the rows of the
        combined tables

A level's online comparison is the one every motion setting runs
(:mod:`primsel.online.comparison`).

The Markdown is in :mod:`primsel.report.difficulty`.
"""
