"""idmpc: rigid-body dynamics, the inverse-dynamics formulation of optimal control, and NMPC.

The C++ library's API in Python (docs/python.md): models and the dynamics with their
derivatives (Pinocchio's shape, ``rnea(model, data, q, v, a)``), the stage model (costs,
contacts, constraints), the OCP problems, the C/GMRES and Newton solvers, the NMPC
controller and the simulators. Arrays are float64 numpy arrays; bad input raises
``idmpc.Error`` (a ``ValueError``) or ``TypeError`` naming the argument.
"""

from ._idmpc import *  # noqa: F401,F403
from ._idmpc import Error, __version__  # noqa: F401
