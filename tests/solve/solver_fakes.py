"""What a hand-made problem's ``evaluate`` returns to the solvers in these tests."""

from dataclasses import dataclass

import numpy as np

from scaledskin.model.tangent import BandedTangent


@dataclass
class Ev:
    """Energy, gradient, banded tangent (or None) and contact count of one state."""

    energy: float
    gradient: np.ndarray
    tangent: BandedTangent | None
    n_contacts: int = 0
