"""The run folder: a self-describing, append-only artifact that loads with no app running.

Layout::

    run.json          what this folder is: format, run id, app, scene, task, files
    README.md         how to read it without the tool
    graph/0001.ttl    the EKB graph, one Turtle file per checkpoint (written atomically)
    metrics.duckdb    per-target metrics and coverage over time
    scans/ views/     images referenced from the graph; run.mp4, the run's video, when it made one

A killed run loads up to its last complete checkpoint: each chunk is written to a temporary
name and renamed, so a chunk on disk is always whole.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

from rdflib import Graph

from ..errors import RunFolderError
from .graph import KnowledgeBase, new_graph
from .metrics import metric_frames, write_metric_frames
from .oxterms import OxTerms, serialize_turtle
from .vocab import PREFIXES

__all__ = ["FORMAT", "RunWriter", "read_graph", "read_run_json", "write_graph_chunk"]

FORMAT = "exploreai-ekb/1"

_README = """# exploreai run folder

This folder is an Exploration Knowledge Base (EKB): what one exploration run of a 3-D app saw.

- `run.json` — what the run was (app, scene version, task, files).
- `graph/*.ttl` — the knowledge graph in Turtle, one file per checkpoint; read them in order
  (any RDF tool works). The vocabulary is `urn:exploreai:ekb:` (see docs/ekb-schema.md).
- `metrics.duckdb` — tables `targets` (one row per object trace) and `coverage` (over time).
- `scans/`, `views/` — images the graph refers to by relative path; `run.mp4` — the run's video
  (H.264), when it made one.

With exploreai: `exploreai.load(folder)` or `exploreai query FOLDER --preset lost-views`.
"""


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_graph_chunk(folder: Path, triples: list) -> Path | None:
    """Append one Turtle chunk with ``triples`` (rdflib terms; none written when empty)."""
    terms = OxTerms()
    return _write_chunk(folder, [terms.triple(*t) for t in triples])


def _write_chunk(folder: Path, triples: list) -> Path | None:
    """Append one Turtle chunk with pyoxigraph ``triples``."""
    if not triples:
        return None
    gdir = folder / "graph"
    gdir.mkdir(parents=True, exist_ok=True)
    index = len(list(gdir.glob("*.ttl"))) + 1
    path = gdir / f"{index:04d}.ttl"
    _atomic_write(path, serialize_turtle(triples, PREFIXES).decode())
    return path


class RunWriter:
    """Writes a :class:`KnowledgeBase` into a run folder at checkpoints (append-only).

    With ``background=True`` (a run's writer) the DuckDB metrics of a checkpoint are written on
    a thread while the run goes on (opening and closing the file costs tens of milliseconds); the
    next checkpoint first waits for them, so the metrics lag the graph by at most one checkpoint,
    and :meth:`close` waits for the last. A failed write is raised by the next call.
    """

    def __init__(self, folder: str | Path, background: bool = False) -> None:
        self.folder = Path(folder)
        self.background = background
        self._thread = None
        self._error: BaseException | None = None

    def checkpoint(self, kb: KnowledgeBase) -> Path:
        self.folder.mkdir(parents=True, exist_ok=True)
        run_json = self.folder / "run.json"
        if not run_json.exists():
            r = kb.run
            _atomic_write(run_json, json.dumps({
                "format": FORMAT, "run_id": r.run_id, "app_id": r.app_id, "scene": r.scene, "version": r.version,
                "task_mode": r.task_mode, "query": r.query, "started_at": r.started_at,
                "graph": "graph/*.ttl", "metrics": "metrics.duckdb"}, indent=2) + "\n")
            _atomic_write(self.folder / "README.md", _README)
        _write_chunk(self.folder, kb.pending())
        kb.mark_flushed()
        self._wait()
        frames = metric_frames(kb)  # taken now: the run changes kb while the thread writes
        if not self.background:
            write_metric_frames(self.folder / "metrics.duckdb", *frames)
            return self.folder
        import threading

        self._thread = threading.Thread(target=self._write, args=frames, name="exploreai-metrics", daemon=True)
        self._thread.start()
        return self.folder

    def _write(self, targets, coverage, calls) -> None:
        try:
            write_metric_frames(self.folder / "metrics.duckdb", targets, coverage, calls)
        except BaseException as exc:  # raised by the next checkpoint or close
            self._error = exc

    def _wait(self) -> None:
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        if self._error is not None:
            exc, self._error = self._error, None
            raise RunFolderError(str(self.folder / "metrics.duckdb"),
                                 f"metrics write failed ({type(exc).__name__}: {exc})") from exc

    def close(self) -> Path:
        """Wait for a metrics write in flight (and raise its error)."""
        self._wait()
        return self.folder


def read_run_json(folder: Path) -> dict:
    path = folder / "run.json"
    if not folder.is_dir():
        raise RunFolderError(str(folder), "not a run folder (no such directory)")
    if not path.exists():
        raise RunFolderError(str(path), "missing: not an exploreai run folder")
    try:
        meta = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise RunFolderError(str(path), f"invalid JSON at line {exc.lineno}: {exc.msg}") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise RunFolderError(str(path), f"format must be {FORMAT!r} (got {meta.get('format') if isinstance(meta, dict) else meta!r})")
    return meta


def read_graph(folder: Path) -> Graph:
    """Parse every checkpoint chunk, in order, into one pyoxigraph-backed graph."""
    chunks = sorted((folder / "graph").glob("*.ttl"))
    if not chunks:
        raise RunFolderError(str(folder / "graph"), "no graph chunks (*.ttl)")
    g = new_graph()
    for chunk in chunks:
        try:
            g.parse(chunk, format="ox-turtle")
        except (SyntaxError, ValueError, OSError) as exc:
            first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise RunFolderError(str(chunk), f"bad Turtle: {first}") from None
    return g


def copy_media(src: Path, dest: Path) -> None:
    for name in ("scans", "views"):
        if (src / name).is_dir():
            shutil.copytree(src / name, dest / name, dirs_exist_ok=True)
    for name in ("run.mp4",):
        if (src / name).exists():
            shutil.copy2(src / name, dest / name)
