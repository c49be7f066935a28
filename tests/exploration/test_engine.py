"""The first end-to-end loop: sweep, select, approach, orbit, return, rescan, recover, EKB on disk."""

from exploreai import load
from exploreai.app import make
from exploreai.brain import RulesBrain
from exploreai.evaluation import load_manifest, manifest_path, score
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.exploration.engine import ExploreConfig, Explorer
from exploreai.oracle import oracle_for


def test_a_short_run_writes_a_scorable_ekb(tmp_path):
    app = make("world:living-room", width=192, height=108)
    explorer = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(),
                        ExploreConfig(run_id="short", max_scan_cycles=3), out=tmp_path / "run")
    kinds = [e.kind for e in explorer.steps()]
    assert kinds[0] == "sweep" and kinds[-1] == "done"
    assert kinds.count("select") == 3 and "trace" in kinds
    ekb = load(tmp_path / "run")
    traces = ekb.traces()
    assert len(traces) == 3
    assert ekb.run["scene"] == "living-room" and ekb.run["brain"] == "rules"
    s = score(ekb, load_manifest(manifest_path("living-room")))
    assert s.targets == 10 and s.traces == 3
    assert len(ekb.metrics("coverage")) == 3
    assert list((tmp_path / "run" / "scans").glob("*.png"))
