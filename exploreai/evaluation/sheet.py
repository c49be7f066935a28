"""Contact sheets: a target's views side by side, so a person can check the audit by eye.

One row per view: the crop of the recorded box, the full frame with that box drawn (green when
the audit credited the view, red when it refused it), and a caption with the side the camera
stood on, what the agent called the view, the IoU and the visible share.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import RunFolderError

__all__ = ["contact_sheet", "ROW_H"]

ROW_H = 200  # pixels per row
_CAPTION_W = 360
_GREEN, _RED, _INK, _PAPER = (60, 170, 60), (40, 40, 210), (30, 30, 30), (245, 245, 245)


def _fit(img: np.ndarray, h: int) -> np.ndarray:
    import cv2

    scale = h / img.shape[0]
    return cv2.resize(img, (max(1, round(img.shape[1] * scale)), h), interpolation=cv2.INTER_AREA)


def _row(frame: np.ndarray, check) -> np.ndarray:
    import cv2

    colour = _GREEN if check.credited else _RED
    x0, y0, x1, y1 = (int(round(v)) for v in check.box)
    h, w = frame.shape[:2]
    x0, x1 = max(0, min(x0, w - 1)), max(1, min(x1, w))
    y0, y1 = max(0, min(y0, h - 1)), max(1, min(y1, h))
    crop = frame[y0:max(y1, y0 + 1), x0:max(x1, x0 + 1)]
    boxed = frame.copy()
    cv2.rectangle(boxed, (x0, y0), (x1 - 1, y1 - 1), colour, 3)
    left = _fit(crop, ROW_H)
    left = left[:, : ROW_H * 2] if left.shape[1] > ROW_H * 2 else left
    pad = np.full((ROW_H, ROW_H * 2 - left.shape[1] if left.shape[1] < ROW_H * 2 else 0, 3), 255, np.uint8)
    caption = np.full((ROW_H, _CAPTION_W, 3), _PAPER, np.uint8)
    lines = [("credited" if check.credited else "refused"), f"shows {check.side or '?'} (agent: {check.angle})",
             f"IoU {check.iou:.2f}  visible {check.visible:.0%}", Path(check.frame_path).name]
    if not check.credited:
        lines += [check.reason[i:i + 44] for i in range(0, min(len(check.reason), 132), 44)]
    for i, text in enumerate(lines):
        cv2.putText(caption, text, (10, 28 + 26 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.55,
                    colour if i == 0 else _INK, 2 if i == 0 else 1, cv2.LINE_AA)
    return np.hstack([left, pad, _fit(boxed, ROW_H), caption])


def contact_sheet(folder: str | Path, checks, out: str | Path, title: str = "") -> int:
    """Write the contact sheet of ``checks`` (views of one target, from the audit) to ``out``
    (PNG); returns how many views it shows. Views whose frame was not kept are skipped."""
    import cv2

    folder = Path(folder)
    rows = []
    for c in checks:
        if not c.frame_path or c.box is None:
            continue
        path = folder / c.frame_path
        frame = cv2.imread(str(path))
        if frame is None:
            raise RunFolderError(str(path), "the view's frame (its framePath) is missing or unreadable")
        rows.append(_row(frame, c))
    width = max((r.shape[1] for r in rows), default=800)
    head = np.full((40, width, 3), 255, np.uint8)
    cv2.putText(head, title or "views", (10, 28), cv2.FONT_HERSHEY_SIMPLEX, 0.7, _INK, 2, cv2.LINE_AA)
    body = [np.pad(r, ((0, 4), (0, width - r.shape[1]), (0, 0)), constant_values=255) for r in rows]
    if not body:
        note = np.full((60, width, 3), 255, np.uint8)
        cv2.putText(note, "no views to show", (10, 36), cv2.FONT_HERSHEY_SIMPLEX, 0.6, _INK, 1, cv2.LINE_AA)
        body = [note]
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), np.vstack([head, *body])):
        raise RunFolderError(str(out), "could not write the contact sheet")
    return len(rows)
