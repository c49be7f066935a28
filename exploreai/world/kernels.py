"""The renderer's numba kernels compiled on first use: one helper for the rasteriser and the shader."""

from __future__ import annotations

__all__ = ["compiled"]

_KERNELS: dict = {}


def compiled(fn, **options):
    """``fn`` compiled with numba (parallel, cached on disk) on first use, once per process.

    The kernel's module names ``prange = range`` so it runs as plain Python before compiling;
    compiling rebinds that name to ``numba.prange`` for the module's parallel loops."""
    if fn not in _KERNELS:
        import numba

        fn.__globals__["prange"] = numba.prange
        _KERNELS[fn] = numba.njit(parallel=True, cache=True, nogil=True, **options)(fn)
    return _KERNELS[fn]
