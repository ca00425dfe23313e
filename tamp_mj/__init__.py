"""tamp-mj: task and motion planning for mobile manipulators with FF, OMPL and MuJoCo."""

from tamp_mj.errors import (
    ConfigError,
    ModelError,
    PddlError,
    PositionedError,
    RenderError,
    TampError,
    UnknownNameError,
)

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "ModelError",
    "PddlError",
    "PositionedError",
    "RenderError",
    "TampError",
    "UnknownNameError",
    "__version__",
]
