import pytest

import exploreai  # noqa: F401  (sets the offline environment first)


@pytest.fixture(scope="session")
def bar_world():
    from exploreai.world.app import load_world

    return load_world("bar")


@pytest.fixture
def living_room():
    from exploreai.world.app import WorldApp

    with WorldApp("living-room", width=160, height=90) as app:
        yield app
