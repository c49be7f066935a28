"""The spawn jitter every spread figure uses: each seed's start moved up to 0.5 m along x and z and
turned up to 30° (``benchmarks/explore.py --jitter``, ``benchmarks/generalise.py --jitter``,
``exploreai evaluate-diff``'s re-runs). Pass ``**SPAWN_JITTER`` to ``make("world:…")``."""

JITTER_M, JITTER_DEG = 0.5, 30.0
SPAWN_JITTER = {"spawn_jitter_m": JITTER_M, "spawn_turn_deg": JITTER_DEG}

__all__ = ["JITTER_M", "JITTER_DEG", "SPAWN_JITTER"]
