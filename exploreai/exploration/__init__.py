"""Exploration of black-box apps. Sees only :class:`~exploreai.app.Observation` records."""

from .tour import TourConfig, scripted_tour

__all__ = ["TourConfig", "scripted_tour"]
