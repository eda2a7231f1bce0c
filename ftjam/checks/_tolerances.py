"""The package's tolerances: ``TOL`` (zero and equal) and the realignment's ``REALIGN_TOL``."""

from __future__ import annotations

__all__ = [
    "TOL",
    "REALIGN_TOL",
]

#: The decision tolerance of "is this zero, are these equal": relative to the scale of the
#: quantity compared (the realignment's fragility is decided by :data:`REALIGN_TOL`).
TOL = 1e-9

#: The realignment's decision tolerance (relative): a sense choice of eqs. (17)-(18) whose
#: margin, the gap between the two largest singular values of ``S_w`` or ``|u1 . s_k|``, is
#: below it is *fragile*. Such a margin is not decided by rounding noise (``TOL``) but can be
#: decided by a change of the inputs far smaller than their accuracy: near-orthogonal cases
#: have ratios of a few ``1e-5`` whose logarithms, and so the weights, move ten thousand times
#: more, relatively, than the poses. :func:`ftjam.combination.combine` resolves fragile
#: choices by the robust realignment documented there.
REALIGN_TOL = 1e-6
