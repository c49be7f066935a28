"""Appearance signatures: telling a swapped asset of the same category apart.

A signature is 56 floats: a 48-bin HSV colour histogram (8 hue × 3 saturation × 2 value
bins) and an 8-bin histogram of gradient orientations weighted by magnitude, each
normalised to sum to 1. :func:`signature_distance` is the mean of the two parts' total
variation distances, so it lies in [0, 1]: ~0 for the same asset from the same side, large
for a different asset or colour.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SIGNATURE_SIZE", "signature", "signature_distance", "crop"]

SIGNATURE_SIZE = 56


def crop(rgb: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    h, w = rgb.shape[:2]
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    x0, y0 = max(0, min(x0, w - 1)), max(0, min(y0, h - 1))
    x1, y1 = max(x0 + 1, min(x1, w)), max(y0 + 1, min(y1, h))
    return rgb[y0:y1, x0:x1]


def signature(patch: np.ndarray) -> np.ndarray:
    """The signature of an RGB crop (H×W×3 uint8)."""
    import cv2

    hsv = cv2.cvtColor(np.ascontiguousarray(patch), cv2.COLOR_RGB2HSV)
    colour = cv2.calcHist([hsv], [0, 1, 2], None, [8, 3, 2], [0, 180, 0, 256, 0, 256]).ravel()
    grey = cv2.cvtColor(np.ascontiguousarray(patch), cv2.COLOR_RGB2GRAY).astype(np.float32)
    gx = cv2.Sobel(grey, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(grey, cv2.CV_32F, 0, 1, ksize=3)
    mag, ang = cv2.cartToPolar(gx, gy)
    bins = (np.mod(ang, np.pi) / np.pi * 8).astype(int).clip(0, 7)  # orientation, sign ignored
    edges = np.bincount(bins.ravel(), weights=mag.ravel(), minlength=8)
    out = np.concatenate([colour / max(colour.sum(), 1e-9), edges / max(edges.sum(), 1e-9)])
    return out.astype(np.float32)


def signature_distance(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, np.float32), np.asarray(b, np.float32)
    if a.shape != (SIGNATURE_SIZE,) or b.shape != (SIGNATURE_SIZE,):
        raise ValueError(f"signatures have {SIGNATURE_SIZE} values (got {a.shape} and {b.shape})")
    colour = 0.5 * np.abs(a[:48] - b[:48]).sum()
    edges = 0.5 * np.abs(a[48:] - b[48:]).sum()
    return float((colour + edges) / 2)
