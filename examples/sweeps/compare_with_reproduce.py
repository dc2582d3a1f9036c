"""Compare a sweep store with `scaledskin reproduce` at the designs they share.

    python examples/sweeps/compare_with_reproduce.py fig10.sqlite results

For every landscape that `reproduce` wrote (RESULTS/fig*/*/modes.json), the design id is
computed from the design it records and the study it ran (delta_L* = 0.1, 120 probe steps:
`paper.figures.STEPS`); where the store holds that id, both mode II verdicts and barriers
are printed side by side, and the script exits 1 if any verdict differs.
"""

import json
import sys
from pathlib import Path

from scaledskin import design_from_dict
from scaledskin.paper.figures import STEPS
from scaledskin.sweeps import open_store
from scaledskin.sweeps.spec import StudySpec, design_id


def verdict(modes: dict) -> tuple[str, float | None]:
    """Mode II verdict of a saved landscape (modes.json), as LandscapeResult.mode_ii_verdict."""
    if modes["jammed"]:
        return "jammed", None
    two = [m for m in modes["modes"] if m["kind"] == "II"]
    if not two:
        return "no II", None
    mode = min(two, key=lambda m: abs(m["delta_T_star"]))
    barrier = min(mode["barriers"].values()) if mode["stable"] and mode["barriers"] else -1.0
    return ("stable", barrier) if barrier > 0 else ("unstable", None)


def _show(verdict_: str, barrier: float | None) -> str:
    return f"{verdict_} ({barrier:.3f} U0)" if barrier else verdict_


def main(store_path: str, results: str) -> int:
    store = open_store(store_path)
    shared = differ = 0
    print("| figure design | id | reproduce | sweep |")
    print("|---|---|---|---|")
    for path in sorted(Path(results).glob("fig*/*/modes.json")):
        saved = json.loads(path.read_text(encoding="utf-8"))
        study = StudySpec(kind="landscape", end_shortening_star=saved["study"][
            "end_shortening_star"], steps=STEPS).resolved()
        key = design_id(design_from_dict(saved["design"]), study)
        if key not in store:
            continue
        row = store.entry(key).row
        ours, barrier = verdict(saved)
        theirs = row.get("ii_verdict")
        shared += 1
        differ += ours != theirs
        print(f"| {path.parent.relative_to(results)} | {key} | {_show(ours, barrier)} | "
              f"{_show(theirs, row.get('ii_barrier'))} |")
    print(f"\n{shared} designs shared, {differ} verdicts differ")
    return 1 if differ or not shared else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
