"""Small sweep files for the sweep tests: the paper's both-faces family (fig. 10) on a
coarse mesh and a short probe, so that a design costs tens of milliseconds."""

from pathlib import Path

BASE = """
[base]
membrane = { length = 50.0, thickness = 1.4, width = 10.0, modulus = 4.5 }
scales = [{ face = "both", count = 3, thickness = 2.0, gap = 2.5, contact_modulus = 3000.0 }]
mesh = { elements_per_segment = 2 }
"""

STUDY = """
[study]
kind = "landscape"
end_shortening_star = 0.1
steps = 16
"""


def write_sweep(folder: Path, vary: str, name: str = "family", study: str = STUDY) -> Path:
    """A sweep file ``name.toml`` in ``folder`` with the given [vary] body."""
    path = folder / f"{name}.toml"
    path.write_text(BASE + "\n[vary]\n" + vary + "\n" + study, encoding="utf-8")
    return path


#: 12 designs (2 x 3 x 2), one of them invalid (20 scales leave no room at d* = 0.05)
GRID = """
t_star = [0.02, 0.04]
d_star = { from = 0.03, to = 0.05, num = 3 }
count = [3, 20]
"""


def compute_or_die(task):
    """:func:`scaledskin.sweeps.record.compute`, except that the worker process dies (as on
    running out of memory) on a design with ``count = 5``."""
    import os

    from scaledskin.sweeps.record import compute

    if task.params.get("count") == 5:
        os._exit(9)
    return compute(task)


def stored_count(store_path: Path) -> int:
    """Rows committed so far (0 before the store exists), read while a sweep writes."""
    from scaledskin.sweeps import open_store

    if not store_path.exists():
        return 0
    try:
        with open_store(store_path) as store:
            return len(store)
    except Exception:  # noqa: BLE001 - the writer may be creating the schema right now
        return 0
