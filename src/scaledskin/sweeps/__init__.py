"""Design maps: sweeps over many designs into a store that loses nothing, and a search for
the best design.

::

    spec = scaledskin.sweeps.load_sweep("fig10.toml")
    scaledskin.sweeps.sweep(spec, "fig10.sqlite")           # local worker processes
    table = scaledskin.sweeps.open_store("fig10.sqlite").to_pandas()

:mod:`.spec` reads sweep files, :mod:`.record` computes one design (a pure function),
:mod:`.workers` runs many (here, local processes, Dask), :mod:`.store` keeps them,
:mod:`.run` ties them together and :mod:`.search` looks for the largest mode II margin.
"""

from .record import Record as Record
from .record import Task as Task
from .record import compute as compute
from .run import SweepSummary as SweepSummary
from .run import sweep as sweep
from .spec import SweepError as SweepError
from .spec import SweepSpec as SweepSpec
from .spec import load_sweep as load_sweep
from .spec import sweep_from_dict as sweep_from_dict
from .store import Store as Store
from .store import StoreBusy as StoreBusy
from .store import StoreError as StoreError
from .store import open_store as open_store
