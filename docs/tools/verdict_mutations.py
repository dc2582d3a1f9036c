"""Delete each check of ``paper/verdicts.py`` in turn and run its tests: every deletion
must make ``tests/paper/test_verdicts.py`` fail (issue 18: no branch of a verdict may be
deletable with the suite green).

A check is a ``failures.append(...)`` call (deleted: it appends nothing) or an early
``return Verdict(False, ...)`` (deleted: it returns an agreed verdict). Each mutant is
written over the module in a temporary copy of the package's source tree, so the working
tree is never touched::

    .venv/bin/python docs/tools/verdict_mutations.py

Prints one line per mutant and exits 1 if any survives.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODULE = Path("src/scaledskin/paper/verdicts.py")
TESTS = "tests/paper/test_verdicts.py"
CHECK = re.compile(r"failures\.append\(|return Verdict\(False, ")


def mutants(text: str):
    """``(line number, mutated text)`` for each check."""
    for match in CHECK.finditer(text):
        line = text.count("\n", 0, match.start()) + 1
        old = match.group(0)
        new = "(lambda *a: None)(" if old.startswith("failures") else "return Verdict(True, "
        yield line, text[:match.start()] + new + text[match.end():]


def main() -> int:
    source = (ROOT / MODULE).read_text()
    survivors = []
    with tempfile.TemporaryDirectory(prefix="verdict-mutants-") as tmp:
        tree = Path(tmp)
        shutil.copytree(ROOT / "src", tree / "src")
        shutil.copytree(ROOT / "tests", tree / "tests")
        shutil.copy(ROOT / "pyproject.toml", tree / "pyproject.toml")
        def fails(text: str) -> bool:
            (tree / MODULE).write_text(text)
            run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p",
                                  "no:cacheprovider", TESTS], cwd=tree, capture_output=True,
                                 text=True, env={"PYTHONPATH": str(tree / "src"),
                                                 "PATH": "/usr/bin:/bin"})
            return run.returncode != 0

        if fails(source):  # the copy itself must pass, or every mutant looks caught
            print("the unmutated tests fail in the copy: nothing to judge")
            return 2
        for line, text in mutants(source):
            killed = fails(text)
            print(f"verdicts.py:{line}: {'caught' if killed else 'SURVIVES'}")
            if not killed:
                survivors.append(line)
    print(f"{len(survivors)} of the checks can be deleted with the tests green"
          + (f": lines {survivors}" if survivors else ""))
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
