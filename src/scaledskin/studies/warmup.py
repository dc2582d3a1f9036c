"""The compiled kernels made ready before a long run starts its workers.

numba compiles each kernel the first time it runs and caches it on disk; later processes
load it from there. A run that starts its worker processes on a cold cache has each of
them compile the same kernels at once, silently, for minutes. :func:`warm_kernels` runs
the smallest studies that reach the kernels of both studies (a compression and a probe of
a two-faced design: beams, bonds, contact, the compiled Newton, the band solves, the
stability test) in this process first, so that the workers find them on disk.
"""

from __future__ import annotations

import time

from ..design import design_from_dict

__all__ = ["warm_kernels"]

#: a short, coarse strip with scales on both faces: every kind of element; with gaps of
#: 1 mm its compression to 3 mm closes gaps (contact), with 2 mm its probe runs free
_DESIGN = {
    "membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
    "scales": [{"face": "both", "count": 3, "thickness": 2.0, "gap": 1.0,
                "contact_modulus": 3000.0}],
    "mesh": {"elements_per_segment": 2},
    "name": "kernel warm-up",
}


def warm_kernels() -> float:
    """Run a 6-step compression into contact and a 16-step landscape of small two-faced
    designs (about a second with the kernels cached; the first run after an install
    compiles them, which takes minutes). Returns the seconds it took."""
    from .compression import compress
    from .landscape import landscape

    started = time.perf_counter()
    compress(design_from_dict(_DESIGN), to=3.0, steps=6)
    free = {**_DESIGN, "scales": [{**_DESIGN["scales"][0], "count": 2, "gap": 2.0}]}
    landscape(design_from_dict(free), end_shortening_star=0.05, steps=16)
    return time.perf_counter() - started
