"""Where the robot's points are: validation between path rows at a Cartesian resolution.

A row step of ``max_step`` rad at the shoulder moves the fingertips by several centimetres,
enough to cut through a counter edge between two valid rows. The dense re-validation of
:func:`tamp_mj.motion.plan_motion` therefore also checks configurations between rows, as
many as it takes for no tracked point (link origins, the tool site, carried objects) to move
more than the sweep step between two checked configurations.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from tamp_mj.world import World

#: Largest move (m) of a tracked robot point between two validated configurations.
SWEEP_STEP = 0.005
#: Tracked points at a full configuration: (P, 3) world positions; at (N, dof) of them,
#: (N, P, 3) (one call for a segment's rows).
Points = Callable[[np.ndarray], np.ndarray]


def robot_points(world: World) -> Points | None:
    """The tracked points of ``world``'s robot as a function of q (attached objects as they
    are now); None for a world without a MuJoCo model (stand-ins: their paths are checked
    at the rows only)."""
    if getattr(world, "model", None) is None:
        return None
    tracker = _TRACKERS.get(world)
    if tracker is None:
        tracker = _TRACKERS[world] = _Tracker(world)
    return tracker.points_function(world)


class _Tracker:
    """Kinematics scratch space for one world (an MjData of its planning model: allocating
    one costs about half a millisecond, more than a short query's planning)."""

    def __init__(self, world: World) -> None:
        import mujoco

        model = world.model
        self.model, self.data, self.mujoco = model, mujoco.MjData(model), mujoco
        self.adr = np.asarray(world.robot.qpos_adr, dtype=int)
        body = mujoco.mjtObj.mjOBJ_BODY
        bodies = np.array([mujoco.mj_name2id(model, body, link) for link in world.robot.links])
        self.bodies = bodies[bodies >= 0]
        self.site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, world.robot.spec.tool_site)
        self.body_id = {link: mujoco.mj_name2id(model, body, link) for link in world.robot.links}

    def points_function(self, world: World) -> Points:
        # Views into the MjData buffers, taken once: attribute access makes a new array.
        model, kinematics, data = self.model, self.mujoco.mj_kinematics, self.data
        qpos, xpos = data.qpos, data.xpos
        adr = self.adr
        rows: slice | np.ndarray = (slice(int(adr[0]), int(adr[-1]) + 1)
                                    if np.all(np.diff(adr) == 1) else adr)
        bodies, k = self.bodies, len(self.bodies)
        site = data.site_xpos[self.site] if self.site >= 0 else None
        carried = [(xpos[self.body_id[att.link]],
                    data.xmat[self.body_id[att.link]].reshape(3, 3),
                    np.asarray(att.relative.pos, dtype=float))
                   for att in world.attached.values()]
        n = k + (site is not None) + len(carried)

        def points(q: np.ndarray) -> np.ndarray:
            qs = np.asarray(q, dtype=float)
            out = np.empty((*qs.shape[:-1], n, 3))
            for q_row, row in zip(qs.reshape(-1, qs.shape[-1]), out.reshape(-1, n, 3),
                                  strict=True):
                qpos[rows] = q_row
                kinematics(model, data)
                row[:k] = xpos[bodies]
                if site is not None:
                    row[k] = site
                for i, (pos, rot, rel) in enumerate(carried, start=n - len(carried)):
                    row[i] = pos + rot @ rel
            return out

        return points


_TRACKERS: weakref.WeakKeyDictionary[World, _Tracker] = weakref.WeakKeyDictionary()


def between(a: np.ndarray, b: np.ndarray, pa: np.ndarray, pb: np.ndarray,
            step: float) -> np.ndarray:
    """Configurations strictly between rows ``a`` and ``b`` (tracked points ``pa``, ``pb``)
    so that no point moves more than about ``step`` from one to the next."""
    return along(np.array([a, b]), np.array([pa, pb]), step)


def along(rows: np.ndarray, tracked: np.ndarray, step: float) -> np.ndarray:
    """:func:`between` each two consecutive ``rows`` (``tracked``: their (R, P, 3) points),
    in order, in one array: one numpy pass for a whole segment instead of one per pair."""
    if len(rows) < 2:
        return rows[:0]
    moved = np.max(np.linalg.norm(tracked[1:] - tracked[:-1], axis=2), axis=1, initial=0.0)
    n = np.maximum(np.ceil(moved / step - 1e-9).astype(int), 1)
    pair = np.repeat(np.arange(len(n)), n - 1)
    if not len(pair):
        return rows[:0]
    first = np.cumsum(n - 1) - (n - 1)          # index in the output of each pair's first
    k = np.arange(len(pair)) - first[pair] + 1  # 1 .. n-1 within its pair
    t = (k / n[pair])[:, None]
    return rows[pair] + t * (rows[pair + 1] - rows[pair])
