"""The asset library and the six built-in scenes mirroring the paper's evaluation."""

import numpy as np
import pytest

from exploreai.app import Action
from exploreai.oracle import oracle_for
from exploreai.world.app import WorldApp, load_world
from exploreai.world.assets import ASSETS
from exploreai.world.loader import builtin_scenes, builtin_versions

PAPER_TARGETS = {"bar": 63, "cabin": 31, "living-room": 10, "road": 7, "city": 9, "parking": 5}
REQUIRED = ["chair", "stool", "table", "sofa", "shelf", "bottle", "glass", "bar_counter", "cabinet", "bed", "lamp",
            "plant", "tv", "picture_frame", "car", "truck", "bus", "traffic_cone", "traffic_light", "bench", "tree",
            "hydrant", "street_sign", "building"]


def test_library_has_two_distinct_variants_per_category():
    from exploreai.world.layout import local_bounds

    for category in REQUIRED:
        variants = ASSETS[category]
        assert len(variants) >= 2, category
        sizes = {tuple(np.round(np.concatenate(local_bounds(category, v)), 2)) for v in variants}
        assert len(sizes) == len(variants), f"{category} variants share a silhouette box"


def test_six_builtin_scenes_with_paper_target_counts():
    assert sorted(builtin_scenes()) == sorted(PAPER_TARGETS)
    for name, count in PAPER_TARGETS.items():
        assert len(load_world(name).spec.objects) == count, name


@pytest.mark.parametrize("name", sorted(PAPER_TARGETS))
def test_every_version_loads(name):
    for version in builtin_versions(name):
        ref = name if version == "base" else f"{name}@{version}"
        world = load_world(ref)
        assert world.spec.ref == ref


@pytest.mark.parametrize("name", sorted(PAPER_TARGETS))
def test_a_sweep_from_spawn_sees_several_objects(name):
    with WorldApp(name, width=160, height=90) as app:
        oracle = oracle_for(app)
        seen = set()
        obs = app.reset()
        for _ in range(8):
            seen |= set(np.unique(oracle.instance_ids(obs.pose))) - {0}
            obs = app.act(Action.turn(45))
    assert len(seen) >= min(4, PAPER_TARGETS[name])
