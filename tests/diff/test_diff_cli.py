"""`exploreai diff` and `exploreai approve` from a terminal: exit codes, one-line errors, the HTML report."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from .builder import write
from .test_diff import BASE, _moved


def cli(*args):
    return subprocess.run([sys.executable, "-m", "exploreai", *map(str, args)], capture_output=True, text=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("diff")
    return {"v1": write(root / "v1", BASE, "v1"),
            "again": write(root / "again", _moved(BASE), "again", seed=3),
            "v2": write(root / "v2", _moved(BASE, sofa=None), "v2", version="v2", faced=((0.0, 0.0),)),
            "other": write(root / "other", BASE, "other", scene="other"),
            "root": root}


def test_exit_0_when_nothing_regressed(runs):
    out = cli("diff", runs["v1"], runs["again"])
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("no regression")


def test_exit_1_and_json_when_something_regressed(runs):
    out = cli("diff", runs["v1"], runs["v2"], "--json")
    assert out.returncode == 1, out.stderr
    data = json.loads(out.stdout)
    assert data["counts"] == {"missing": 1}
    assert data["regressions"][0]["baseline"] == "sofa"


@pytest.mark.parametrize("case, message", [
    ("other", "is a run of 'other', the baseline"),
    ("norun", "missing: not an exploreai run folder"),
    ("corrupt", "graph"),
])
def test_exit_2_with_one_line_on_bad_input(runs, case, message):
    root = runs["root"]
    if case == "norun":
        target = root / "norun"
        target.mkdir(exist_ok=True)
    elif case == "corrupt":
        target = root / "corrupt"
        if not target.exists():
            shutil.copytree(runs["v1"], target)
            for chunk in (target / "graph").glob("*.ttl"):
                chunk.write_text("@prefix ekb: <urn:exploreai:ekb:> .\nthis is not turtle ;;;\n")
    else:
        target = runs[case]
    out = cli("diff", runs["v1"], target)
    assert out.returncode == 2
    assert out.stderr.startswith("error: ") and message in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr


def test_approve_promotes_a_run_and_refuses_other_folders(runs, tmp_path):
    baseline = tmp_path / "baseline"
    out = cli("approve", runs["v2"], "--baseline", baseline)
    assert out.returncode == 0, out.stderr
    assert json.loads((baseline / "approved.json").read_text())["run"] == "v2"
    assert cli("diff", baseline, runs["v2"]).returncode == 0  # the approved run is the new baseline
    assert cli("approve", runs["v1"], "--baseline", baseline).returncode == 0  # an earlier baseline is replaced
    assert json.loads((baseline / "approved.json").read_text())["run"] == "v1"
    keep = tmp_path / "documents"
    keep.mkdir()
    (keep / "thesis.txt").write_text("mine")
    out = cli("approve", runs["v1"], "--baseline", keep)
    assert out.returncode == 2 and "not an exploreai run folder" in out.stderr
    assert (keep / "thesis.txt").read_text() == "mine"


def test_approve_refuses_a_baseline_that_holds_the_candidate(runs, tmp_path):
    outer = tmp_path / "baselines"
    shutil.copytree(runs["v1"], outer)
    shutil.copytree(runs["v2"], outer / "nightly")
    out = cli("approve", outer / "nightly", "--baseline", outer)
    assert out.returncode == 2 and "holds or is inside the candidate" in out.stderr
    assert (outer / "nightly" / "run.json").exists() and (outer / "run.json").exists()


def test_html_refuses_a_folder_that_is_not_a_report(runs, tmp_path):
    site = tmp_path / "site"
    (site / "img").mkdir(parents=True)
    (site / "index.html").write_text("<p>mine</p>")
    (site / "img" / "logo.png").write_bytes(b"png")
    out = cli("diff", runs["v1"], runs["v2"], "--html", site)
    assert out.returncode == 2 and "holds no earlier diff report" in out.stderr
    assert (site / "img" / "logo.png").read_bytes() == b"png" and (site / "index.html").read_text() == "<p>mine</p>"
    report = tmp_path / "report"
    assert cli("diff", runs["v1"], runs["v2"], "--html", report).returncode == 1
    assert cli("diff", runs["v1"], runs["v2"], "--html", report).returncode == 1  # an earlier report is replaced


def test_a_value_that_is_not_a_number_is_a_one_line_error(runs, tmp_path):
    broken = tmp_path / "broken"
    shutil.copytree(runs["v1"], broken)
    for chunk in (broken / "graph").glob("*.ttl"):
        text = chunk.read_text()
        chunk.write_text(text.replace('ekb:traceId "sofa" ;', 'ekb:traceId "sofa" ; ekb:y "half a metre" ;', 1))
    out = cli("diff", runs["v1"], broken)
    assert out.returncode == 2, out.stderr
    assert "trace sofa: ekb:y: not a number (got 'half a metre')" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_recheck_with_an_app_that_cannot_be_made_is_a_one_line_error(runs, tmp_path):
    # the fixture's runs record the app world:toy, a scene no one wrote: nothing to re-check in
    out = cli("diff", runs["v1"], runs["v2"], "--recheck", "--recheck-out", tmp_path / "rc")
    assert out.returncode == 2, out.stderr
    assert out.stderr.startswith("error: ") and "toy" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr
