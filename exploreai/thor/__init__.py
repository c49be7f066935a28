"""AI2-THOR as an app under test (``thor:FloorPlan203``). Not run on these machines: see
:mod:`exploreai.thor.app`."""

from .app import ThorApp, hfov_from_vfov

__all__ = ["ThorApp", "hfov_from_vfov"]
