"""The embedded 3D world: procedural assets, YAML scene specs, a CPU renderer, a walker.

Exploration code must not import this package (it holds the scene graph); it reaches the
world through ``exploreai.app.make("world:<scene>")`` only.
"""

from .loader import builtin_scenes, builtin_versions, load_spec, parse_spec
from .spec import SceneSpec

__all__ = ["SceneSpec", "builtin_scenes", "builtin_versions", "load_spec", "parse_spec"]
