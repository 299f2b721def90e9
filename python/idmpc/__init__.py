"""idmpc: rigid-body dynamics, the inverse-dynamics formulation of optimal control, and NMPC.

The C++ library's API in Python (docs/python.md): models and the dynamics with their
derivatives (Pinocchio's shape, ``rnea(model, data, q, v, a)``), the stage model (costs,
contacts, constraints), the OCP problems, the C/GMRES and Newton solvers, the NMPC
controller and the simulators. Arrays are float64 numpy arrays; bad input raises
``idmpc.Error`` (a ``ValueError``) or ``TypeError`` naming the argument.
"""

from ._idmpc import *  # noqa: F401,F403
from ._idmpc import Error, __version__, _rnea_loop  # noqa: F401 (_rnea_loop: bench/python)


def _keyword_settings(cls):
    """Lets a settings class take its fields as keywords: NmpcSettings(delay=0.002)."""
    init = cls.__init__

    def __init__(self, **fields):
        init(self)
        for name, value in fields.items():
            if name.startswith("_") or not hasattr(self, name):
                raise TypeError(f"{cls.__name__}: no setting '{name}'")
            setattr(self, name, value)

    __init__.__doc__ = f"{cls.__name__}(**fields): the defaults, with the fields given by keyword."
    cls.__init__ = __init__


def _holding_terms(cls):
    """Makes a problem hold its constraint terms: the C++ problem keeps only their C++ parts, and a
    term written in Python (a subclass of EqualityConstraint or InequalityConstraint) must
    outlive it with its Python methods, even when the caller's list is emptied."""
    init = cls.__init__

    def __init__(self, *args, **kwargs):
        init(self, *args, **kwargs)
        terms = list(args[4:6]) + [kwargs.get("inequalities"), kwargs.get("constraints")]
        self._terms = tuple(tuple(t) for t in terms if t is not None)

    __init__.__doc__ = init.__doc__
    cls.__init__ = __init__


for _cls in (InverseDynamicsOcp, ForwardDynamicsOcp):  # noqa: F405
    _holding_terms(_cls)

for _cls in (HorizonLaw, MpcSolverSettings, InverseDynamicsOcpSettings, ForwardDynamicsOcpSettings, CGmresSettings,  # noqa: F405
             NewtonSettings, NewtonMpcSettings, NmpcSettings):  # noqa: F405
    _keyword_settings(_cls)
del _cls
