"""The paper's tables from scored runs: pure functions from rows to tables, and tables to Markdown / CSV.

A row is one scored run (a dict: ``scene``, ``part``, ``task`` ``complete`` or ``target``,
``condition`` ``full`` or ``without HOOK``, ``version``, ``context`` and the scores ``object``,
``view``, ``path``, ``log``); :mod:`.paper` makes them. A :class:`Table` is a title, columns,
rows of cells and notes; the paper's tables are RQ1 (complete and target exploration per scene),
RQ2 (the ablation on one scene in components, and the aggregate over the scenes), RQ3 (reproduction
with and without the EKB, unchanged and changed versions) and the DiffEKBs detection table.
"""

from __future__ import annotations

import csv
import io
import statistics
from dataclasses import dataclass

__all__ = ["COMPONENTS", "Table", "aggregate", "diff_table", "markdown", "csv_text", "rq1_table",
           "rq2_aggregate_table", "rq2_detail_table", "rq3_table"]

COMPONENTS = ("object", "view", "path", "log")


@dataclass(frozen=True)
class Table:
    name: str  # the file stem: rq1, rq2_detail, ...
    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple, ...]
    notes: tuple[str, ...] = ()


def aggregate(row: dict) -> float:
    """The paper's aggregate EKB completeness: the mean of object, view, path and log."""
    return statistics.mean(float(row[k]) for k in COMPONENTS)


def _mean(rows: list[dict], key: str) -> float | None:
    return statistics.mean(float(r[key]) for r in rows) if rows else None


def _cell(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.3f}"
    return str(value)


def _pick(rows: list[dict], **match) -> list[dict]:
    return [r for r in rows if all(r.get(k) == v for k, v in match.items())]


def rq1_table(rows: list[dict], scenes: list[str]) -> Table:
    """Per scene: complete exploration's object / view / path / log, and target exploration's
    (the mean over the scene's queries, with how many queries had every relevant target completed)."""
    out = []
    complete_all, target_all = [], []
    for scene in scenes:
        c = _pick(rows, part="rq1", scene=scene, task="complete")
        t = _pick(rows, part="rq1", scene=scene, task="target")
        complete_all += c
        target_all += t
        done = sum(1 for r in t if r["targets"] and r["completed"] == r["targets"])
        out.append((scene, *(_mean(c, k) for k in COMPONENTS), *(_mean(t, k) for k in COMPONENTS),
                    f"{done}/{len(t)}" if t else None))
    done = sum(1 for r in target_all if r["targets"] and r["completed"] == r["targets"])
    out.append(("**macro**", *(_mean_of_means(complete_all, scenes, k) for k in COMPONENTS),
                *(_mean_of_means(target_all, scenes, k) for k in COMPONENTS),
                f"{done}/{len(target_all)}" if target_all else None))
    cols = ("scene", *(f"complete {k}" for k in COMPONENTS), *(f"target {k}" for k in COMPONENTS),
            "queries all completed")
    return Table("rq1", "RQ1: EKB completeness, complete and target exploration", cols, tuple(out),
                 ("Complete: against the scene's frozen manifest; target: against the subset of it in the "
                  "categories the brain read from the query (the mean over the scene's queries; a query counts "
                  "as all completed when it had targets and every one was completed). Object and view by the "
                  "audited scorer; the macro is the mean over the scenes.",))


def _mean_of_means(rows: list[dict], scenes: list[str], key: str) -> float | None:
    per = [_mean(_pick(rows, scene=s), key) for s in scenes]
    per = [p for p in per if p is not None]
    return statistics.mean(per) if per else None


def _conditions(rows: list[dict]) -> list[str]:
    names = []
    for r in rows:
        if r["condition"] not in names:
            names.append(r["condition"])
    return sorted(names, key=lambda n: n != "full")


def rq2_detail_table(rows: list[dict], scene: str) -> Table:
    """One scene's complete exploration with each hook switched off, in components."""
    mine = _pick(rows, part="rq2", scene=scene, task="complete")
    out = tuple((c, *(_mean(_pick(mine, condition=c), k) for k in COMPONENTS)) for c in _conditions(mine))
    return Table("rq2_detail", f"RQ2: ablation on {scene}, complete exploration", ("condition", *COMPONENTS), out,
                 ("One run per condition, end to end (the paper replays logged traces instead); a hook switched "
                  "off falls back to the paper's fixed policy.",))


def rq2_aggregate_table(rows: list[dict], scenes: list[str]) -> Table:
    """Per condition and scene the aggregate completeness (mean of the four components), complete and target."""
    mine = _pick(rows, part="rq2")
    out = []
    for c in _conditions(mine):
        cells = []
        for scene in scenes:
            for task in ("complete", "target"):
                picked = _pick(mine, condition=c, scene=scene, task=task)
                cells.append(statistics.mean(aggregate(r) for r in picked) if picked else None)
        out.append((c, *cells))
    cols = ("condition", *(f"{s} {t}" for s in scenes for t in ("complete", "target")))
    return Table("rq2_aggregate", "RQ2: ablation over the scenes, aggregate completeness", cols, tuple(out),
                 ("Aggregate: the mean of object, view, path and log completeness. Target: the scene's "
                  "first query.",))


def rq3_table(rows: list[dict], fraction: float = 1 / 3) -> Table:
    """Reproduction: per version kind (unchanged / changed) and context (without / with the EKB),
    object / view completeness, steps and wall seconds at the same step budget: each scene's mean
    over its versions, then the mean over the scenes (a scene with two changed versions weighs as
    one with one)."""
    mine = _pick(rows, part="rq3")
    out = []
    for kind, changed in (("no element change", False), ("element change", True)):
        for context, mode in (("without EKB", "cold"), ("with EKB", "reproduce")):
            picked = [r for r in mine if r["mode"] == mode and (r["version"] != "base") == changed]
            if not picked:
                continue
            scenes = list(dict.fromkeys(r["scene"] for r in picked))
            cells = [_mean_of_means(picked, scenes, k) for k in ("object", "view", "steps", "wall_s")]
            out.append(("automated (rules brain)", kind, context, len(picked), cells[0], cells[1], round(cells[2]),
                        round(cells[3])))
    return Table("rq3", "RQ3: reproduction with and without the EKB, complete exploration",
                 ("actor", "version", "context", "runs", "object", "view", "steps", "wall s"), tuple(out),
                 (f"Both contexts under the same step budget per scene: {fraction:.3g} of the steps of the scene's "
                  "complete run (rounded up); the cold start also keeps the 30-scan-cycle cap, the reproduction "
                  "works through its plan. Changed versions: each scene's built-in versions, or injected changes "
                  "where it has none, scored against manifests drafted from their ground truth. Each cell: the "
                  "mean over the scenes of each scene's mean. Time is the run's wall time (rendering and "
                  "detection included; the rules brain calls no model).",))


def diff_table(table_rows: list[dict], unchanged_flags: int, benign_flags: int) -> Table:
    """The DiffEKBs detection table from :meth:`DiffScore.table` rows (summed over the scenes);
    a precision with nothing flagged, or a recall with nothing observable, is left blank."""
    def ratio(num, den):
        return f"{num / den:.3f}" if den else "—"

    out = tuple((("↳ " if r["category"].startswith(" ") else "") + r["category"].strip(), r["injected"], r["tp"], r["fp"], r["fn"],
                 f"{ratio(r['tp'], r['tp'] + r['fp'])} / {ratio(r['tp'], r['injected'])}", r["unobservable"])
                for r in table_rows)
    return Table("diff", "RQ3: cross-version regression detection (DiffEKBs) over injected changes",
                 ("regression category", "injected", "TP", "FP", "FN", "P / R", "unobservable"), out,
                 ("Injected: the changes a baseline run documented the object of (added objects always); "
                  "unobservable: the others, not counted. "
                  f"Flags on an unchanged re-run: {unchanged_flags}; benign changes flagged: {benign_flags}.",))


def markdown(table: Table) -> str:
    lines = [f"### {table.title}", "", "| " + " | ".join(table.columns) + " |",
             "| " + " | ".join("---" for _ in table.columns) + " |"]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in table.rows]
    if table.notes:
        lines += [""] + list(table.notes)
    return "\n".join(lines) + "\n"


def csv_text(table: Table) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.columns)
    for row in table.rows:
        w.writerow(["" if v is None else (round(v, 4) if isinstance(v, float) else str(v).strip("*")) for v in row])
    return buf.getvalue()
