"""Straight legs at the ends of a query that start or end next to contact.

At a grasp the fingers are millimetres from the object. OMPL checks its edges every few
centimetres of finger travel, so the edge it joins to such an end grazes the object just
before reaching it, and settling has to repair it: on the kitchen's top and lateral grasp
queries these repairs (local OMPL runs of 200-900 checks) were a third to a half of the
planning checks. A query whose end is that close to its surroundings therefore plans to
a point where the tool is backed off along its approach axis (or, failing that, lifted)
with its orientation kept, and joins that point to the end by a straight edge checked at
the final criterion before OMPL runs (:meth:`tamp_mj.motion.query._Query.ends`).
"""

from __future__ import annotations

import weakref
from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from tamp_mj.motion.chart import JointChart
    from tamp_mj.world import World

# Damped least squares on the tool site's Jacobian: a few steps reach a leg this short to
# well under a millimetre; a point not reached within the tolerances is not used.
_STEPS = 4
_DAMPING = 1e-6
_POSITION_TOLERANCE = 1e-3   # m
_ROTATION_TOLERANCE = 1e-2   # rad
_STALLED = 0.5  # a step that leaves more of the squared error than this has stalled


class _Kinematics:
    """Scratch ``MjData`` of one world's planning model for the tool site's pose and
    Jacobian (the world's own data holds the current state)."""

    def __init__(self, world: World) -> None:
        import mujoco

        model = world.model
        self.mujoco, self.model, self.data = mujoco, model, mujoco.MjData(model)
        self.adr = np.asarray(world.robot.qpos_adr, dtype=int)
        self.dof = np.asarray(model.jnt_dofadr[world.robot.joint_ids], dtype=int)
        self.site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE,
                                      world.robot.spec.tool_site)
        self.jac = np.zeros((6, model.nv))
        self._jacp, self._jacr = self.jac[:3], self.jac[3:]
        site = max(self.site, 0)  # views into the data, taken once
        self.position = self.data.site_xpos[site]
        self.rotation = self.data.site_xmat[site].reshape(3, 3)

    def frame(self, q: np.ndarray) -> None:
        """Kinematics at ``q``: the tool site's pose in :attr:`position`, :attr:`rotation`
        (views, overwritten by the next call) and its Jacobian in :attr:`jac`."""
        mj, data = self.mujoco, self.data
        data.qpos[self.adr] = q
        mj.mj_kinematics(self.model, data)
        mj.mj_comPos(self.model, data)
        mj.mj_jacSite(self.model, data, self._jacp, self._jacr, self.site)


_KINEMATICS: weakref.WeakKeyDictionary[World, _Kinematics] = weakref.WeakKeyDictionary()


def retreats(world: World, chart: JointChart, x: np.ndarray, length: float
             ) -> Iterator[np.ndarray]:
    """Planning points near ``x`` with the tool moved ``length`` (m) back along its
    approach axis, else straight up, else half as far back, else half as far up, its
    orientation kept, within the chart's bounds: those that damped least squares reaches,
    each computed when asked for (none where the chart cannot move the tool in all six
    directions, e.g. the base alone). Not checked for collisions."""
    if getattr(world, "model", None) is None or len(chart.lead) < 6:
        return
    kin = _KINEMATICS.get(world)
    if kin is None:
        kin = _KINEMATICS[world] = _Kinematics(world)
    if kin.site < 0:
        return
    lower = np.where(chart.wrapped, -np.inf, chart.lower)
    upper = np.where(chart.wrapped, np.inf, chart.upper)
    to_dofs = np.zeros((kin.model.nv, len(x)))  # planning dimension -> joint velocity
    to_dofs[kin.dof] = chart.mix
    kin.frame(chart.to_q(x))
    position, rotation = kin.position.copy(), kin.rotation.copy()
    for share in (1.0, 0.5):
        for way in (-rotation[:, 2], np.array([0.0, 0.0, 1.0])):
            point = _reach(kin, chart, to_dofs, x, position + share * length * way, rotation,
                           (lower, upper))
            if point is not None:
                yield point


def _reach(kin: _Kinematics, chart: JointChart, to_dofs: np.ndarray, x: np.ndarray,
           position: np.ndarray, rotation: np.ndarray, bounds: tuple[np.ndarray, np.ndarray]
           ) -> np.ndarray | None:
    """The planning point near ``x`` with the tool at ``position`` and ``rotation``, or
    None when the steps do not get there (joint limits, a singular arm)."""
    error = np.empty(6)
    left = np.inf
    for step in range(_STEPS + 1):
        kin.frame(chart.to_q(x))
        turn = rotation @ kin.rotation.T  # what is left to turn: its axis times its sine
        error[:3] = position - kin.position
        error[3:] = (0.5 * (turn[2, 1] - turn[1, 2]), 0.5 * (turn[0, 2] - turn[2, 0]),
                     0.5 * (turn[1, 0] - turn[0, 1]))
        was, left = left, float(error @ error)
        if (error[:3] @ error[:3] < _POSITION_TOLERANCE ** 2
                and error[3:] @ error[3:] < _ROTATION_TOLERANCE ** 2):
            return x
        if step == _STEPS or left > _STALLED * was:  # converging steps shrink it far more
            break
        jac = kin.jac @ to_dofs
        moved = x + _step(jac, error)
        blocked = (moved < bounds[0]) | (moved > bounds[1])
        if blocked.any():  # joints that would leave their range do not take part
            jac[:, blocked] = 0.0
            moved = x + _step(jac, error)
        x = np.clip(moved, *bounds)
    return None


_DAMPED = _DAMPING * np.eye(6)


def _step(jac: np.ndarray, error: np.ndarray) -> np.ndarray:
    return jac.T @ np.linalg.solve(jac @ jac.T + _DAMPED, error)
