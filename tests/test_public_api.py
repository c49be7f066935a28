import importlib

import pytest


@pytest.mark.parametrize("module", ["exploreai", "exploreai.app", "exploreai.world", "exploreai.oracle",
                                    "exploreai.exploration", "exploreai.errors"])
def test_all_names_exist(module):
    mod = importlib.import_module(module)
    assert mod.__all__
    for name in mod.__all__:
        assert hasattr(mod, name), f"{module}.{name}"


def test_every_error_derives_from_the_root():
    from exploreai import errors

    for name in errors.__all__:
        assert issubclass(getattr(errors, name), errors.ExploreAIError)
