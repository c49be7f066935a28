import json
import subprocess
import sys

import pytest

from exploreai.ekb import RunWriter
from tests.fixtures.ekb import living_room_fixture


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("q") / "run"
    RunWriter(folder).checkpoint(living_room_fixture())
    return folder


def cli(*args):
    return subprocess.run([sys.executable, "-m", "exploreai", "query", *map(str, args)], capture_output=True, text=True)


def test_preset_table_json_and_csv(run_dir):
    out = cli(run_dir, "--preset", "lost-views", "--category", "chair")
    assert out.returncode == 0, out.stderr
    assert "armchair_west" in out.stdout and "2 rows" in out.stdout
    rows = json.loads(cli(run_dir, "--preset", "lost-views", "--json").stdout)
    assert {r["trace_id"] for r in rows} == {"armchair_east", "armchair_west", "unconfirmed_probe"}
    csv = cli(run_dir, "--preset", "skips", "--csv").stdout.splitlines()
    assert csv[0] == "candidate,category,reason,cycle" and len(csv) == 3


def test_raw_sparql(run_dir):
    out = cli(run_dir, "PREFIX ekb: <urn:exploreai:ekb:> SELECT ?id WHERE { ?t ekb:traceId ?id } ORDER BY ?id", "--json")
    assert [r["id"] for r in json.loads(out.stdout)][:2] == ["armchair_east", "armchair_west"]


def test_update_is_refused_in_one_line(run_dir):
    out = cli(run_dir, "INSERT DATA { <urn:a> <urn:b> <urn:c> }")
    assert out.returncode == 2
    assert out.stderr.startswith("error: EKB queries are read-only") and len(out.stderr.strip().splitlines()) == 1


def test_missing_run_folder_is_one_line(tmp_path):
    out = cli(tmp_path / "nothing", "--preset", "skips")
    assert out.returncode == 2 and "no such directory" in out.stderr
