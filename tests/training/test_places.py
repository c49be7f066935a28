"""The wider generator of places: every kind valid, 10 to 60 targets, the same place for a seed."""

from collections import Counter

import pytest

from exploreai.errors import ExploreAIError
from exploreai.training.places import KINDS, random_place, targets_of
from exploreai.world.app import load_world


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_makes_valid_places_with_10_to_60_targets(kind):
    for seed in (1, 2):
        spec = random_place(seed, kind)
        load_world(spec)  # validates the layout: no overlaps, in bounds, a spawn the body fits
        assert 10 <= targets_of(spec) <= 60, (kind, seed, targets_of(spec))
        assert spec.name == f"{kind}-{seed}"


def test_each_kind_has_what_it_is_for():
    cats = {kind: Counter(o.category for s in (1, 2, 3) for o in random_place(s, kind).objects) for kind in KINDS}
    assert cats["cafe"]["stool"] >= 4 and cats["cafe"]["bar_counter"] >= 1  # stools in a row at a counter
    assert cats["garage"]["car"] + cats["garage"]["truck"] >= 6  # vehicles parked close together, indoors
    assert cats["plaza"]["lamp"] >= 3 and cats["plaza"]["plant"] >= 3  # lamps and plants outdoors
    assert cats["street"]["building"] >= 2 and cats["street"]["car"] >= 3
    office = random_place(1, "office")
    assert any(w.doors for w in office.walls) and len(office.walls) == 2  # two rooms joined by a door
    assert {random_place(s).name.split("-")[0] for s in range(40)} == set(KINDS)  # a seed alone draws a kind


def test_the_same_seed_gives_the_same_place_and_another_seed_another():
    assert random_place(7, "garage") == random_place(7, "garage")
    assert random_place(7, "garage").objects != random_place(8, "garage").objects
    with pytest.raises(ExploreAIError, match="unknown kind of place 'moon'"):
        random_place(1, "moon")


def test_the_spawn_lies_in_the_largest_region_the_body_can_walk():
    """Room 80098 once spawned in a pocket walled in by a bed and a table's chairs (5 % of the free
    floor): the tester could reach 9 of its 37 objects, and then from one side each."""
    import cv2
    import numpy as np

    from exploreai.world.layout import occupancy

    for seed in (80098, 80104, 80092, 80013, 80035):  # each of them spawned in a pocket before
        spec = random_place(seed, "room")
        grid = occupancy(spec)
        _, labels = cv2.connectedComponents((~grid.blocked).astype(np.uint8), connectivity=8)
        sizes = np.bincount(labels.ravel())
        sizes[0] = 0
        region = labels[grid.cell(*spec.spawn[:2])]
        assert region == sizes.argmax(), (seed, sizes[region] / sizes.sum())
    # a place whose spawn was in its largest region already is drawn as before
    assert random_place(80091, "room").spawn == (5.786, 7.575, 289.9)
