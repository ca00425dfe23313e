"""What a motion query returns."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np


class MotionStatus(Enum):
    EXACT = "exact"
    APPROXIMATE = "approximate"
    TIMEOUT = "timeout"
    INVALID_START = "invalid_start"
    INVALID_GOAL = "invalid_goal"
    NO_SOLUTION = "no_solution"


@dataclass(slots=True)
class MotionResult:
    status: MotionStatus
    path: np.ndarray | None          # (N, 15) full configurations; None unless EXACT
    plan_time: float                 # s, everything but simplify_time (checks, planner runs)
    simplify_time: float             # s, shortcutting + interpolation + re-validation
    checks: int                      # world.is_valid calls made for this query
    message: str = ""
    planner: str = ""                # planner that produced the path, or "direct"
    waypoints: int = 0               # path rows before interpolation
    #: Euclidean path length in planning coordinates, metres and radians together (what
    #: OMPL's path-length objective measures); split by unit in the next two.
    length: float = 0.0
    length_m: float = 0.0            # over the slide joints (base x, y, torso, fingers)
    length_rad: float = 0.0          # over the hinge joints (base yaw, arm, head)
    joint_names: tuple[str, ...] = ()  # of the columns of ``path``
    #: Of ``checks``, those made in the stages ``plan_time`` covers (end checks, direct
    #: edge, end legs, OMPL runs, repairs): the planning cost per query, in checks.
    plan_checks: int = 0

    @property
    def ok(self) -> bool:
        return self.status is MotionStatus.EXACT
