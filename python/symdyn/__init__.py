"""symdyn: exact generated dynamics of serial robot arms, from Python.

``robots()`` lists the compiled-in arms; ``Robot(name)`` opens one (generated code, batched where
it was generated so); ``load(path)`` opens any robot file (DH table or URDF pointer) through the
same symbolic expansion compiled at run time (the JIT); ``Robot.numeric()`` is the numeric
reference (RNEA, CRBA); ``simulate(**flags)`` runs the delay controller as ``symdyn simulate``
does; ``Controller(robot, delay=D)`` is that controller, stepped by your own loop against your
own plant.

Every function takes one state (arrays of shape ``(n,)``) or a batch (``(k, n)``) and returns
numpy float64 arrays (``(k, ...)`` for a batch). Errors are subclasses of ``SymdynError`` (itself
a ``ValueError``).
"""

from ._symdyn import (
    Controller,
    DTypeError,
    NonFiniteError,
    NotAvailableError,
    Robot,
    RobotFileError,
    ShapeError,
    SimulationError,
    SymdynError,
    TimingError,
    UnknownRobotError,
    instruction_set,
    load,
    robots,
    simulate,
)

__all__ = [
    "Controller",
    "DTypeError",
    "NonFiniteError",
    "NotAvailableError",
    "Robot",
    "RobotFileError",
    "ShapeError",
    "SimulationError",
    "SymdynError",
    "TimingError",
    "UnknownRobotError",
    "instruction_set",
    "load",
    "robots",
    "simulate",
]
