"""Data shipped with exploreai: the trained detector weights (installed as ``exploreai.data``)."""
