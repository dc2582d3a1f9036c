"""``python -m scaledskin``: the ``scaledskin`` command."""

from .face.cli import main

if __name__ == "__main__":  # pragma: no cover - run as a module
    main(prog_name="scaledskin")
