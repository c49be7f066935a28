"""The house's structure, checked: no import circles, small exploration modules, a registry the
import contract can see, and an explorer from which nothing leads to the world or the oracle."""

import dataclasses
import types
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def import_graph():
    import grimp
    import networkx as nx

    g = grimp.build_graph("exploreai", cache_dir=None)
    d = nx.DiGraph()
    for m in g.modules:
        d.add_node(m)
        for i in g.find_modules_directly_imported_by(m):
            d.add_edge(m, i)
    return g, d


def test_no_import_circles():
    import networkx as nx

    _, d = import_graph()
    circles = [sorted(c) for c in nx.strongly_connected_components(d) if len(c) > 1]
    assert not circles, circles
    assert len(d) > 50  # the graph is the real package's (function-level imports included)


def test_a_circle_is_found():
    """The check bites: two modules importing each other are one strongly connected component."""
    import networkx as nx

    d = nx.DiGraph([("a.detector", "a.export"), ("a.export", "a.detector"), ("a.export", "a.types")])
    assert [sorted(c) for c in nx.strongly_connected_components(d) if len(c) > 1] == [["a.detector", "a.export"]]


def test_no_exploration_module_over_400_lines():
    sizes = {p.name: len(p.read_text().splitlines()) for p in (ROOT / "exploreai" / "exploration").glob("*.py")}
    assert sizes and max(sizes.values()) <= 400, sizes


def test_the_registry_names_its_factories_so_the_contract_sees_them():
    from exploreai.app import registry

    g, _ = import_graph()
    assert g.direct_import_exists(importer="exploreai.apps", imported="exploreai.world.app")
    imported = g.find_upstream_modules("exploreai.app", as_package=True)  # what it imports
    assert not any(m.startswith(("exploreai.world", "exploreai.oracle")) for m in imported), imported
    for namespace in registry.namespaces():
        assert callable(registry.factory(namespace)), namespace
    with pytest.raises(ValueError, match="register the callable"):
        registry.register("sneaky", "exploreai.world.app:WorldApp")


def _reachable(root, max_objects: int = 200_000):
    """Every object reachable from ``root`` by attribute: instance ``__dict__`` and ``__slots__``,
    container items, a bound method's ``__self__``. Functions' closures and globals are not
    followed (a module's globals lead to everything); that is what the facades rely on."""
    seen, stack, out = set(), [root], []
    while stack and len(seen) < max_objects:
        obj = stack.pop()
        if id(obj) in seen or isinstance(obj, (type, types.ModuleType, str, bytes, int, float, bool, np.ndarray,
                                                types.FunctionType, types.BuiltinFunctionType)) or obj is None:
            continue
        seen.add(id(obj))
        out.append(obj)
        if isinstance(obj, dict):
            stack += list(obj.keys()) + list(obj.values())
        elif isinstance(obj, (list, tuple, set, frozenset)):
            stack += list(obj)
        elif isinstance(obj, types.MethodType):
            stack.append(obj.__self__)
        else:
            stack += list(getattr(obj, "__dict__", {}).values())
            for cls in type(obj).__mro__:
                for name in getattr(cls, "__slots__", ()):
                    if hasattr(obj, name):
                        stack.append(getattr(obj, name))
    return out


def _leaks(root) -> list[str]:
    bad = ("exploreai.world", "exploreai.oracle", "exploreai.evaluation.oracle_detector")
    return sorted({type(o).__module__ + "." + type(o).__name__ for o in _reachable(root)
                   if type(o).__module__.startswith(bad)})


def test_nothing_the_explorer_holds_leads_to_the_world_or_the_oracle():
    from exploreai.app import StepLimit, make
    from exploreai.brain import RulesBrain
    from exploreai.evaluation.oracle_detector import OracleDetector
    from exploreai.exploration.engine import ExploreConfig, Explorer
    from exploreai.oracle import oracle_for

    app = make("world:living-room", width=96, height=54, depth=True)
    detector = OracleDetector(oracle_for(app))
    # the check bites: a wrapper and the oracle detector lead straight to the world
    assert _leaks(StepLimit(app, 10)) and _leaks(detector)
    explorer = Explorer(StepLimit(app, 10_000), detector, RulesBrain(), ExploreConfig(max_scan_cycles=1))
    events = explorer.steps()
    for event in events:  # mid-run: the driver, the tracker, the state, the EKB so far
        if event.kind == "trace":
            break
    assert explorer.kb.traces, "the run documented something"
    assert _leaks(explorer) == []
    # the facades offer the protocol's calls and nothing that leads on
    public = {n for n in dir(explorer.app) if not n.startswith("_")}
    assert public == {"info", "reset", "act", "close"}
    assert {n for n in dir(explorer.detector) if not n.startswith("_")} == {"name", "classes", "detect"}


def test_frozen_records_cross_between_skills():
    from exploreai.exploration.document import Documented
    from exploreai.exploration.views import CaptureResult, Shot

    for record in (Shot, CaptureResult, Documented):
        assert dataclasses.fields(record) and record.__dataclass_params__.frozen, record
