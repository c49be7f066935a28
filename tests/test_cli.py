"""The CLI as a user runs it: a real subprocess, real files."""

import subprocess
import sys

import cv2
import pytest


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "exploreai", *args], capture_output=True, text=True, cwd=cwd)


def test_scenes_lists_the_six_scenes():
    out = run("scenes")
    assert out.returncode == 0, out.stderr
    for name in ("bar", "cabin", "living-room", "road", "city", "parking"):
        assert name in out.stdout
    assert "missing-stool" in out.stdout


def test_render_writes_a_frame(tmp_path):
    target = tmp_path / "f.png"
    out = run("render", "bar", "--pose", "4.75,0.6,0", "--pitch", "-10", "--width", "320", "--height", "180",
              "--out", str(target))
    assert out.returncode == 0, out.stderr
    img = cv2.imread(str(target))
    assert img.shape == (180, 320, 3) and img.std() > 10


def test_render_accepts_a_spec_path(tmp_path):
    spec = tmp_path / "room.yaml"
    spec.write_text("name: r\nbounds: [0, 0, 4, 4]\nspawn: {position: [2, 2]}\nobjects:\n"
                    "  - {id: c, category: chair, position: [2, 3.2]}\n")
    out = run("render", str(spec), "--pose", "2,1,0", "--width", "64", "--height", "36", "--out", str(tmp_path / "r.png"))
    assert out.returncode == 0, out.stderr


@pytest.mark.parametrize("args, words", [
    (("render", "bar", "--pose", "1,2"), "--pose must be X,Z,YAW"),
    (("render", "atlantis", "--pose", "1,2,3"), "no built-in scene 'atlantis'"),
    (("explore", "bar", "--orbit-stride", "fast"), "--orbit-stride must be auto or a number of degrees (got 'fast')"),
    (("explore", "bar", "--orbit-stride", "0"), "orbit_stride_deg must be a positive number of degrees, not 0.0"),
])
def test_errors_are_one_line(args, words, tmp_path):
    out = run(*args, "--out", str(tmp_path / "x.png"))
    assert out.returncode == 2
    assert words in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_bad_spec_file_is_one_line(tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text("name: r\nbounds: [0, 0, 4, 4]\nspawn: {position: [2, 2]}\nobjects:\n"
                    "  - {id: c, category: unicorn, position: [2, 3]}\n")
    out = run("render", str(spec), "--pose", "2,1,0", "--out", str(tmp_path / "x.png"))
    assert out.returncode == 2
    assert out.stderr.strip() == (f"error: {spec}: objects[0].category: unknown category; known: "
                                  + out.stderr.split("known: ")[1].split(" (got")[0] + " (got 'unicorn')")


def test_tour_encodes_a_video(tmp_path):
    video = tmp_path / "tour.mp4"
    out = run("tour", "parking", "--steps", "6", "--out", str(video), "--frames-dir", str(tmp_path / "frames"))
    assert out.returncode == 0, out.stderr
    cap = cv2.VideoCapture(str(video))
    n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    cap.release()
    assert n == 19  # reset + 12 sweep turns + 6 steps
    # every 6th frame as a PNG
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == [f"frame_{k:04d}.png" for k in (0, 6, 12, 18)]


def test_demo_explores_and_prints_its_completeness(tmp_path):
    # the real demo runs 30 cycles with the shipped detector; one cycle with the oracle keeps this quick
    out = run("demo", "--out", str(tmp_path / "demo"), "--detector", "oracle", "--cycles", "1",
              "--width", "192", "--height", "108")
    assert out.returncode == 0, out.stderr
    assert f"video: {tmp_path / 'demo' / 'run.mp4'}" in out.stdout
    # one cycle documents the bookcase (1 of 10 targets, 2 of the 26 views the manifest requires)
    assert ("completeness vs the frozen manifest (10 targets, complete, audited): object 0.100  view 0.077  "
            "path 1.000  log 1.000") in out.stdout
    assert (tmp_path / "demo" / "run.mp4").stat().st_size > 10_000


def test_demo_replaces_only_a_run_folder(tmp_path):
    """`--out ~/Documents` erases nothing: a folder that is not a run folder is refused, as is a file."""
    precious = tmp_path / "Documents"
    precious.mkdir()
    (precious / "thesis.tex").write_text("years of work")
    out = run("demo", "--out", str(precious), "--cycles", "1", "--width", "96", "--height", "54",
              "--detector", "oracle")
    assert out.returncode == 2 and "not an exploreai run folder" in out.stderr and "not replaced" in out.stderr
    assert (precious / "thesis.tex").read_text() == "years of work"
    (tmp_path / "file").write_text("x")
    out = run("demo", "--out", str(tmp_path / "file"), "--cycles", "1", "--detector", "oracle")
    assert out.returncode == 2 and "is not a folder" in out.stderr and (tmp_path / "file").read_text() == "x"


def test_demo_replaces_an_earlier_run_and_explore_refuses_to(tmp_path):
    import json

    args = ["--cycles", "1", "--width", "96", "--height", "54", "--detector", "oracle"]
    assert run("demo", "--out", str(tmp_path / "d"), *args).returncode == 0
    first = json.loads((tmp_path / "d" / "run.json").read_text())["started_at"]
    (tmp_path / "d" / "stale.txt").write_text("from the first run")
    assert run("demo", "--out", str(tmp_path / "d"), *args).returncode == 0  # an earlier run folder: replaced
    assert not (tmp_path / "d" / "stale.txt").exists() and (tmp_path / "d" / "run.json").exists()
    second = json.loads((tmp_path / "d" / "run.json").read_text())["started_at"]
    assert second > first  # the new run wrote its own run.json (ISO times: a later one sorts after)
    out = run("explore", "living-room", "--out", str(tmp_path / "d"), "--no-video", *args)
    assert out.returncode == 2 and "exists and is not empty" in out.stderr  # explore never replaces


def test_version_and_help_text_for_every_option():
    out = run("--version")
    assert out.returncode == 0 and out.stdout.strip().startswith("exploreai ")
    for command in (("explore",), ("demo",), ("render",), ("tour",), ("score",), ("query",),
                    ("manifest", "draft"), ("manifest", "freeze"), ("detector", "dataset"), ("detector", "train")):
        text = run(*command, "--help").stdout
        options = [line for line in text.splitlines() if line.strip().startswith("--")]
        assert options, command
        for line in options:  # an option line carries its help text on it (or wraps to the next line)
            assert len(line.split("  ")) > 1 or line.strip().endswith(">"), (command, line)
    assert "--ablate <planning|multiview|recording|verification>" in run("explore", "--help").stdout
    # the manifest group's help promises only the commands it has
    text = run("manifest", "--help").stdout
    listed = {line.split()[0] for line in text.split("Commands:")[-1].splitlines() if line.startswith("  ")}
    assert listed == {"draft", "freeze"} and "Draft and freeze" in text
