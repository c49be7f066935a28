"""Exploration of black-box apps. Sees only :class:`~exploreai.app.Observation` records."""

from .tour import TourConfig, TourResult, run_tour, scripted_tour

__all__ = ["TourConfig", "TourResult", "run_tour", "scripted_tour"]
