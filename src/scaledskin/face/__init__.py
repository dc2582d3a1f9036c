"""The face of scaledskin: the command line, the files, the figures and the report.

It sits on top of every other layer and only imports downwards, inside itself too::

    cli.py        the ``scaledskin`` command
    reproduce.py  the paper's studies side by side, their files, figures and report.md
    report.py     report.md from the findings
    io.py         CSV tables and JSON summaries of study results
    plot.py       matplotlib figures of study results

Nothing outside this package imports it (``scaledskin.save`` loads :mod:`.io` lazily), so
``import scaledskin`` does not import matplotlib. This ``__init__`` imports nothing.
"""
