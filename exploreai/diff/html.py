"""The HTML report of a diff: a summary, a top-down map of both runs, and one card per
regression with the baseline's and the candidate's views side by side.

The images are copied into the report folder (``img/``), so the report opens from disk, is
attached to a CI job as one folder, and survives the runs being deleted.
"""

from __future__ import annotations

import json
import shutil
from html import escape
from pathlib import Path

from ..errors import RunFolderError
from .report import DIFF_FORMAT, DiffReport

__all__ = ["write_html", "map_svg"]

_ORDER = ("front", "right", "back", "left")  # the way round an object, as a tester walks it
_COLOURS = {"missing": "#c0392b", "added": "#27ae60", "wrong_object": "#8e44ad", "moved": "#d35400",
            "unreachable": "#7f8c8d", "lost_view": "#2980b9"}


def map_svg(report: DiffReport, size_px: int = 560) -> str:
    """Both runs from above: baseline traces (blue dots), candidate traces (orange dots), the
    candidate's camera path (grey) and each regression marked and numbered."""
    pts = [t.xz for t in report.base.traces + report.cand.traces]
    pts += [(float(x), float(z)) for x, z, _ in report.cand.cameras] + [(float(x), float(z)) for x, z, _ in
                                                                          report.base.cameras]
    if not pts:
        return "<p>no positions recorded</p>"
    xs, zs = [p[0] for p in pts], [p[1] for p in pts]
    x0, x1, z0, z1 = min(xs) - 0.5, max(xs) + 0.5, min(zs) - 0.5, max(zs) + 0.5
    scale = size_px / max(x1 - x0, z1 - z0)
    w, h = (x1 - x0) * scale, (z1 - z0) * scale

    def at(x: float, z: float) -> tuple[float, float]:  # north up
        return (x - x0) * scale, (z1 - z) * scale

    out = [f'<svg id="map" xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h:.0f}" '
           f'viewBox="0 0 {w:.0f} {h:.0f}">']
    cams = [at(float(x), float(z)) for x, z, _ in report.cand.cameras]
    if cams:
        out.append('<polyline fill="none" stroke="#ccc" stroke-width="1" points="'
                   + " ".join(f"{x:.1f},{y:.1f}" for x, y in cams) + '"/>')
    for run, colour, dx in ((report.base, "#2c7fb8", -2), (report.cand, "#f39c12", 2)):
        for t in run.traces:
            if t.documented:
                x, y = at(*t.xz)
                out.append(f'<circle cx="{x + dx:.1f}" cy="{y:.1f}" r="3.5" fill="{colour}" opacity="0.8">'
                           f'<title>{escape(run.run_id)} {escape(t.trace_id)} {escape(t.category)}</title></circle>')
    for i, f in enumerate(report.regressions, start=1):
        pos = f.base_position or f.cand_position
        x, y = at(pos[0], pos[2])
        c = _COLOURS.get(f.category, "#c33")
        out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="11" fill="none" stroke="{c}" stroke-width="2.5"/>'
                   f'<text x="{x + 12:.1f}" y="{y - 8:.1f}" font-size="12" fill="{c}">{i} {escape(f.category)}</text>')
        if f.category == "moved" and f.cand_position:
            x2, y2 = at(f.cand_position[0], f.cand_position[2])
            out.append(f'<line x1="{x:.1f}" y1="{y:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="{c}" '
                       f'stroke-width="2" stroke-dasharray="4 3"/>')
    out.append('<text x="6" y="14" font-size="11" fill="#2c7fb8">● baseline</text>'
               '<text x="80" y="14" font-size="11" fill="#f39c12">● candidate</text>'
               '<text x="160" y="14" font-size="11" fill="#999">— candidate camera</text></svg>')
    return "\n".join(out)


def write_html(report: DiffReport, folder: str | Path, notes: bool = False) -> Path:
    """Write ``index.html`` (and ``report.json``, ``img/``) into ``folder``; returns the index path.
    A folder holding anything but an earlier report is refused."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise RunFolderError(str(folder), "exists and is not a folder; --html takes a folder for the report")
    if folder.is_dir() and any(folder.iterdir()) and not _is_report(folder):
        raise RunFolderError(str(folder), "exists, is not empty and holds no earlier diff report; choose a new --html")
    try:
        if (folder / "img").exists():
            shutil.rmtree(folder / "img")
        (folder / "img").mkdir(parents=True, exist_ok=True)
        return _write(report, folder, notes)
    except OSError as exc:
        raise RunFolderError(str(folder), f"the report could not be written: {exc.strerror or exc}") from None


def _is_report(folder: Path) -> bool:
    """A folder an earlier ``write_html`` filled (its report.json says so)."""
    try:
        return json.loads((folder / "report.json").read_text()).get("format") == DIFF_FORMAT
    except (OSError, ValueError, AttributeError):
        return False


def _write(report: DiffReport, folder: Path, notes: bool) -> Path:
    from jinja2 import Environment, PackageLoader, select_autoescape

    cards = []
    for i, f in enumerate(report.findings if notes else report.regressions):
        images = {}
        for side, paths in report.frames(f).items():
            images[side] = {}
            for who, src in paths.items():
                if src and Path(src).exists():
                    name = f"{i:03d}-{side}-{who}{Path(src).suffix}"
                    shutil.copy2(src, folder / "img" / name)
                    images[side][who] = f"img/{name}"
                else:
                    images[side][who] = ""
        cards.append({**f.__dict__, "images": images})
    env = Environment(loader=PackageLoader("exploreai.diff", "templates"), autoescape=select_autoescape(["j2"]))
    html = env.get_template("report.html.j2").render(
        scene=report.base.scene, base=report.base, cand=report.cand, regressions=report.regressions,
        counts=sorted(report.counts().items()), policy=json.dumps(report.policy.record()), cards=cards,
        sides=_ORDER, map_svg=map_svg(report))
    index = folder / "index.html"
    index.write_text(html)
    (folder / "report.json").write_text(report.to_json())
    return index
