"""scaledskin: buckling, folding and jamming of soft membranes covered with rigid scales.

The public API::

    design = scaledskin.load_design("design.toml")      # or scaledskin.design_from_dict({...})
    result = scaledskin.compress(design, to=6.0, steps=120)
    result.save("out/")
"""

from ._version import __version__ as __version__

from .design import (  # noqa: E402
    Bond as Bond,
)
from .design import (  # noqa: E402
    Contact as Contact,
)
from .design import (  # noqa: E402
    Design as Design,
)
from .design import (  # noqa: E402
    DesignError as DesignError,
)
from .design import (  # noqa: E402
    Imperfection as Imperfection,
)
from .design import (  # noqa: E402
    Membrane as Membrane,
)
from .design import (  # noqa: E402
    Mesh as Mesh,
)
from .design import (  # noqa: E402
    ScaleGroup as ScaleGroup,
)
from .design import (  # noqa: E402
    design_from_dict as design_from_dict,
)
from .design import (  # noqa: E402
    load_design as load_design,
)
from .solve.newton import SolverSettings as SolverSettings  # noqa: E402
from .studies.compression import CompressionResult as CompressionResult  # noqa: E402
from .studies.compression import compress as compress  # noqa: E402
from .studies.landscape import LandscapeResult as LandscapeResult  # noqa: E402
from .studies.landscape import landscape as landscape  # noqa: E402
