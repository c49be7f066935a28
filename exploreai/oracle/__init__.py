"""Ground truth, for evaluation, manifest drafting and detector-dataset generation only.

The exploration, perception and decision packages may not import this package; an
import-linter contract in ``pyproject.toml`` (checked by ``tests/test_black_box.py``)
enforces it.
"""

from .protocol import GroundTruthObject, Oracle
from .thor import ThorOracle
from .world import WorldOracle, oracle_for

__all__ = ["GroundTruthObject", "Oracle", "ThorOracle", "WorldOracle", "oracle_for"]
