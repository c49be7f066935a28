import importlib

import pytest


def _modules() -> list[str]:
    import pkgutil

    import exploreai

    return ["exploreai"] + [m.name for m in pkgutil.walk_packages(exploreai.__path__, "exploreai.")
                            if not m.name.endswith("__main__")]


@pytest.mark.parametrize("module", _modules())
def test_all_names_exist(module):
    mod = importlib.import_module(module)
    assert mod.__all__
    for name in mod.__all__:
        assert hasattr(mod, name), f"{module}.{name}"


def test_every_module_declares_its_public_names():
    missing = [m for m in _modules() if not hasattr(importlib.import_module(m), "__all__")]
    assert not missing, missing


def test_every_error_derives_from_the_root():
    from exploreai import errors

    for name in errors.__all__:
        assert issubclass(getattr(errors, name), errors.ExploreAIError)
