"""Doom maps (ViZDoom, Freedoom's WADs) behind the :class:`~exploreai.app.App` protocol:
``doom:freedoom2/MAP01``. Ground truth (the label buffer, the map's things) is read only by
:mod:`exploreai.oracle.doom`; exploration code may not import this package."""

from .app import DoomApp, parse_ref

__all__ = ["DoomApp", "parse_ref"]
