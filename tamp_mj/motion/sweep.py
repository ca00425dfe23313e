"""Where the robot's points are: validation between path rows at a Cartesian resolution.

A row step of ``max_step`` rad at the shoulder moves the fingertips by several centimetres,
enough to cut through a counter edge between two valid rows. The dense re-validation of
:func:`tamp_mj.motion.plan_motion` therefore also checks configurations between rows, as
many as it takes for no tracked point (link origins, the tool site, carried objects) to move
more than the sweep step between two checked configurations.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from tamp_mj.world import World

#: Largest move (m) of a tracked robot point between two validated configurations.
SWEEP_STEP = 0.005
#: Tracked points at a full configuration: (P, 3) world positions.
Points = Callable[[np.ndarray], np.ndarray]


def robot_points(world: World) -> Points | None:
    """The tracked points of ``world``'s robot as a function of q; None for a world without
    a MuJoCo model (stand-ins: their paths are checked at the rows only)."""
    import mujoco

    model = getattr(world, "model", None)
    if model is None:
        return None
    data = mujoco.MjData(model)
    adr = np.asarray(world.robot.qpos_adr, dtype=int)
    bodies = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link)
                       for link in world.robot.links], dtype=int)
    bodies = bodies[bodies >= 0]
    from tamp_mj.world import TOOL_SITE

    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, TOOL_SITE)
    carried = [(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, att.link),
                np.asarray(att.relative.pos, dtype=float))
               for att in world.attached.values()]

    def points(q: np.ndarray) -> np.ndarray:
        data.qpos[adr] = q
        mujoco.mj_kinematics(model, data)
        rows = [data.xpos[bodies]]
        if site >= 0:
            rows.append(data.site_xpos[site][None])
        for body, rel in carried:
            rows.append((data.xpos[body] + data.xmat[body].reshape(3, 3) @ rel)[None])
        return np.concatenate(rows)

    return points


def between(a: np.ndarray, b: np.ndarray, pa: np.ndarray, pb: np.ndarray,
            step: float) -> np.ndarray:
    """Configurations strictly between rows ``a`` and ``b`` (tracked points ``pa``, ``pb``)
    so that no point moves more than about ``step`` from one to the next."""
    moved = float(np.max(np.linalg.norm(pb - pa, axis=1), initial=0.0))
    n = int(np.ceil(moved / step - 1e-9))
    if n <= 1:
        return np.empty((0, len(a)))
    t = np.arange(1, n)[:, None] / n
    return a + t * (b - a)
