"""The geometric world: robot configuration, object poses and fast collision checking.

A :class:`World` holds two compiled copies of one scene. ``physics_model`` is exactly what
the file says (the simulator and renderer use it). ``model`` is a private planning copy
whose collision bits are rewritten so that one ``mj_kinematics`` + ``mj_collision`` answers
"is the robot in collision?": scene-vs-scene pairs (objects resting on counters, the
kitchen against itself) are filtered out, and every grasping link carries one disabled
"ghost" copy of each movable object's geoms, switched on while that object is attached.

The scene convention (see assets/tiago_kitchen/tiago.xml) is: the robot is the subtree of
``base_link``; robot geoms with contype bit 1 are the arm (they also collide with the robot
body and the floor), other robot geoms are the body; movable objects are bodies with a free
joint; everything else that collides is static, and static planes are the floor.

Clearances. ``clearance`` is how far the robot keeps from everything that is not itself (the
static scene, the floor, resting objects); ``carried_clearance`` is how far a carried object
keeps from the static scene, the floor and the resting objects. With a carried clearance of 0
an attached object may rest on (sink up to ``RESTING_TOLERANCE`` into) the static scene, so
pick and place configurations, where it stands on its support, are valid; away from its
support a caller that wants the object kept clear says so with a positive carried clearance
(``set_clearance`` / ``keeping``). Only the caller knows where the supports are: the world
cannot tell the counter an object is put down on from one it is carried past. Self-collision
and the carried object against the robot always use contact distance.

Focus. A motion query moves a few joints from a valid start: ``focused`` leaves out, for
its duration, the pairs that motion cannot change (robot parts it does not move against
their surroundings; static geometry and resting objects beyond the ``reach`` of the parts
it moves, a bound from the distances between consecutive joint anchors), so each check
answers as the full one at fewer narrow-phase tests. ``reach`` also lets IK refuse a target
out of the arm's reach before any descent.

Both are contact margins on the robot's surroundings (MuJoCo uses the larger margin of a
pair), so one ``mj_collision`` finds every pair closer than the larger of the two; a pair
whose own limit is smaller is then filtered by its distance. MuJoCo prunes the geom pairs of
two bodies with ``body_margin``, the largest margin of a body's geoms cached at compile time,
so whenever margins change that cache is recomputed (it is the only compiled quantity that
depends on margins: a spec compiled with the same margins gives the same model).

Building the planning copy (groups, ghosts, joint bookkeeping) is :mod:`tamp_mj.world_build`;
the reach bound is :mod:`tamp_mj.world_reach`.
"""

from __future__ import annotations

import functools
import operator
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Protocol

import mujoco
import numpy as np

from tamp_mj.errors import ModelError, UnknownNameError
from tamp_mj.geometry import Pose
from tamp_mj.robot import TIAGO, RobotSpec
from tamp_mj.world_build import (
    AFFINITY,
    ARM,
    BODY,
    FIXED,
    FLOOR,
    GHOST,
    OBJECT,
    ROBOT,
    STATIC,
    SURROUNDINGS,
    Robot,
    add_ghosts,
    assign_collision_groups,
    body_bits,
    element_name,
    find_grasp_links,
    free_objects,
    geom_label,
    in_subtree,
    index_ghosts,
    make_robot,
    physics_object_geoms,
    refresh_body_bits,
)
from tamp_mj.world_reach import Reach, moving_reach

__all__ = ["RESTING_TOLERANCE", "SETTLE_DISTANCE", "Attachment", "Indexable", "Reach",
           "Robot", "World"]

# How deep an attached object may sink into the static scene and still count as resting on
# it: at pick and place time the carried object stands on the counter.
RESTING_TOLERANCE = 0.002
#: Largest height (m) over its support from which an object given there is put down on it.
SETTLE_DISTANCE = 0.05
# The groups are single bits: a geom is in one of several groups iff its group has a bit
# of their OR.
_ROBOT_BITS = functools.reduce(operator.or_, ROBOT)
_SURROUNDING_BITS = functools.reduce(operator.or_, SURROUNDINGS)


class Indexable(Protocol):
    """Values by position: a sequence, an array, an OMPL real-vector state."""

    def __getitem__(self, k: int, /) -> float: ...


@dataclass(frozen=True, slots=True)
class Attachment:
    """An object carried rigidly by a link: its pose in the link frame, taken at grasp time."""

    link: str
    relative: Pose


def _body_pose(data: mujoco.MjData, body: int) -> Pose:
    return Pose(data.xpos[body].copy(), data.xquat[body].copy())


class World:
    """Robot + scene for planning; see the module docstring for the two models."""

    def __init__(self, spec_path: Path, clearance: float, carried_clearance: float,
                 robot: RobotSpec = TIAGO) -> None:
        self.path = spec_path
        try:
            physics_spec = mujoco.MjSpec.from_file(str(spec_path))
            self.physics_model = physics_spec.compile()
            planning_spec = mujoco.MjSpec.from_file(str(spec_path))
        except (ValueError, RuntimeError) as exc:
            raise ModelError(f"cannot load scene {spec_path}: {exc}") from exc
        pm = self.physics_model
        self.robot = make_robot(pm, robot)
        self.objects: tuple[str, ...] = free_objects(pm)
        self._grasp_links = find_grasp_links(pm, self.robot, self.objects)
        ghost_bodies = add_ghosts(planning_spec, pm, self._grasp_links)
        try:
            self.model = planning_spec.compile()
        except (ValueError, RuntimeError) as exc:
            raise ModelError(f"cannot build the planning copy of {spec_path}: {exc}") from exc
        # A check needs one contact per touching pair, its deepest: multi-CCD's extra
        # points on the flat faces of convex pairs (cylinders here) only cost time (the
        # base moving about the kitchen 1.06x, same answers: tests/test_world.py).
        self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)
        self._data = mujoco.MjData(self.model)
        self._reaches: dict[tuple[tuple[int, ...], bytes, bytes], Reach | None] = {}
        self._focus: dict[tuple[object, ...],
                          tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None] = {}
        m = self.model

        self._object_body = {o: m.body(o).id for o in self.objects}
        self._object_qadr = {
            o: int(m.jnt_qposadr[m.body_jntadr[b]]) for o, b in self._object_body.items()
        }
        # Object bodies carry no ghosts, so their geoms keep their order in both models.
        physics_geoms = {o: physics_object_geoms(pm, o) for o in self.objects}
        self._object_geoms = {
            o: [
                int(m.body_geomadr[self._object_body[o]] + g - pm.body_geomadr[pm.body(o).id])
                for g in physics_geoms[o]
            ]
            for o in self.objects
        }
        self._ghosts, ghost_label = index_ghosts(m, pm, ghost_bodies, physics_geoms)
        self._geom_label = [geom_label(m, ghost_label, g) for g in range(m.ngeom)]
        self._group = assign_collision_groups(m, m.body(self.robot.spec.root).id,
                                              set(self._object_body.values()), ghost_label)
        # MuJoCo uses the larger margin of a pair: putting the clearances on the robot's
        # surroundings keeps them off the robot's (tight) self-pairs and the carried object
        # against the fingers. Ghosts are never surroundings, whatever they carry.
        self._surroundings = np.isin(self._group, SURROUNDINGS)

        adr = self.robot.qpos_adr
        contiguous = bool(np.all(np.diff(adr) == 1))
        self._qsel: slice | np.ndarray = slice(int(adr[0]), int(adr[-1]) + 1) if contiguous else adr
        # qpos as typed memory: writing a robot row through it costs a fifth of numpy's
        # slice assignment (0.1 against 0.5 us, 5 % of a check); None: no contiguous block
        self._qpos_cells = memoryview(self._data.qpos).cast("B").cast("d")
        self._qspan = self._qsel if isinstance(self._qsel, slice) else None
        self._attached: dict[str, Attachment] = {}
        self.attached: Mapping[str, Attachment] = MappingProxyType(self._attached)
        self._margins: dict[tuple[float, float],
                            tuple[np.ndarray, np.ndarray, np.ndarray, bool, bool]] = {}
        self.set_clearance(clearance, carried_clearance)

        key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")
        if key >= 0:
            mujoco.mj_resetDataKeyframe(m, self._data, key)
        else:
            mujoco.mj_resetData(m, self._data)
        self._q = self._data.qpos[self._qsel].copy()
        mujoco.mj_kinematics(m, self._data)

    @classmethod
    def load(cls, scene: str | Path, *, clearance: float = 0.0,
             carried_clearance: float = 0.0, robot: RobotSpec = TIAGO) -> World:
        """Load an MJCF scene; the state starts at keyframe ``home`` if the scene has one.

        ``clearance`` / ``carried_clearance`` (m): see :meth:`set_clearance`.
        """
        path = Path(scene)
        if not path.is_file():
            raise ModelError(f"scene file not found: {path}")
        return cls(path, float(clearance), float(carried_clearance), robot)

    # ----------------------------------------------------------------------- clearance

    @property
    def clearance(self) -> float:
        """Distance (m) the robot keeps from its surroundings (scene, floor, resting objects)."""
        return self._clearance

    @property
    def carried_clearance(self) -> float:
        """Distance (m) a carried object keeps from the robot's surroundings; 0: it may rest
        on the static scene."""
        return self._carried_clearance

    def set_clearance(self, clearance: float, carried_clearance: float = 0.0) -> None:
        """From now on the robot counts as colliding when closer than ``clearance`` to its
        surroundings, and an attached object when closer than ``carried_clearance`` (0: it
        may touch, or sink up to RESTING_TOLERANCE into, the static scene and the floor, as
        at pick and place time; resting objects it may only touch). Self-collision and the
        carried object against the robot use contact distance."""
        if not (clearance >= 0.0 and carried_clearance >= 0.0):
            raise ModelError(f"clearances must be >= 0, got {clearance}, {carried_clearance}")
        key = (float(clearance), float(carried_clearance))
        margins = self._margins.get(key)
        if margins is None:
            if len(self._margins) >= 16:
                self._margins.clear()
            margins = self._margins[key] = self._clearance_margins(*key)
        m = self.model
        geom_margin, body_margin, self._limit, self._filter_free, self._filter_carrying = margins
        m.geom_margin[:] = geom_margin
        m.body_margin[:] = body_margin  # the compile-time cache the midphase prunes with
        self._clearance, self._carried_clearance = key

    def _clearance_margins(self, clearance: float, carried_clearance: float
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool, bool]:
        """:meth:`set_clearance`'s (geom margins, body margins, contact distance limit per
        OR of a pair's groups, whether contacts need filtering without and with an attached
        object), kept per pair of clearances: motion queries switch between a few of them
        (``keeping``) many times per solve."""
        m = self.model
        margin = max(clearance, carried_clearance)
        geom_margin = np.where(self._surroundings, margin, 0.0)
        body_margin = np.zeros(m.nbody)
        np.maximum.at(body_margin, m.geom_bodyid, geom_margin)

        def limit(own: float) -> float:
            # contacts are found up to the margin; a pair with a smaller limit is filtered
            return own if own < margin else np.inf

        limits = np.full(2 * FLOOR, np.inf)  # by OR of the pair's groups
        for robot in ROBOT:
            for other in SURROUNDINGS:
                limits[robot | other] = limit(clearance)
        resting = -RESTING_TOLERANCE if carried_clearance == 0.0 else limit(carried_clearance)
        limits[GHOST | STATIC] = limits[GHOST | FLOOR] = resting
        limits[GHOST | OBJECT] = limit(carried_clearance)
        return (geom_margin, body_margin, limits, clearance < margin,
                bool(np.isfinite(limits).any()))

    @contextmanager
    def keeping(self, clearance: float, carried_clearance: float = 0.0) -> Iterator[World]:
        """``set_clearance`` for the duration of a ``with`` block; the previous clearances
        are restored after it."""
        before = self._clearance, self._carried_clearance
        self.set_clearance(clearance, carried_clearance)
        try:
            yield self
        finally:
            self.set_clearance(*before)

    # ----------------------------------------------------------------------- state

    def config(self) -> np.ndarray:
        """Current robot configuration (a copy)."""
        return self._q.copy()

    def qpos(self) -> np.ndarray:
        """The whole MuJoCo state vector (robot and free objects, ``physics_model``'s
        layout) at the world's current state, attached objects where their link holds
        them (a copy)."""
        return self.physics_data().qpos.copy()

    def physics_data(self) -> mujoco.MjData:
        """A fresh ``MjData`` of ``physics_model`` at the world's current state, kinematics
        and cameras computed (``mj_forward``): what a simulator or renderer starts from."""
        data = mujoco.MjData(self.physics_model)
        data.qpos[:] = self._data.qpos  # ghosts have no joints: one layout for both models
        data.qpos[self._qsel] = self._q
        for name in self._attached:
            adr, pose = self._object_qadr[name], self.object_pose(name)
            data.qpos[adr:adr + 3], data.qpos[adr + 3:adr + 7] = pose.pos, pose.quat
        mujoco.mj_forward(self.physics_model, data)  # cameras and lights too
        return data

    @property
    def data(self) -> mujoco.MjData:
        """The planning model's ``MjData`` at the current configuration (kinematics
        computed). For reading: change the state with :meth:`set_config`,
        :meth:`set_object_pose`, :meth:`attach` and :meth:`detach`."""
        return self._forward(None)

    def set_config(self, q: Sequence[float] | np.ndarray) -> None:
        self._q = self._checked_q(q).copy()

    def _checked_q(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        arr = np.asarray(q, dtype=float)
        if arr.shape != (self.robot.dof,):
            raise ModelError(
                f"robot configuration must have {self.robot.dof} values, got {arr.shape}"
            )
        return arr

    def _object_qadr_of(self, name: str) -> int:
        try:
            return self._object_qadr[name]
        except KeyError:
            raise UnknownNameError("object", name, self.objects) from None

    def object_pose(self, name: str) -> Pose:
        """World pose of an object; an attached one is where its link carries it now."""
        adr = self._object_qadr_of(name)
        att = self._attached.get(name)
        if att is not None:
            return self.link_pose(att.link) * att.relative
        qpos = self._data.qpos
        return Pose(qpos[adr : adr + 3].copy(), qpos[adr + 3 : adr + 7].copy())

    def object_poses(self) -> dict[str, Pose]:
        return {o: self.object_pose(o) for o in self.objects}

    def set_object_pose(self, name: str, pose: Pose) -> None:
        adr = self._object_qadr_of(name)
        if name in self._attached:
            raise ModelError(
                f"object {name!r} is attached to {self._attached[name].link}; detach it first"
            )
        self._data.qpos[adr : adr + 3] = pose.pos
        self._data.qpos[adr + 3 : adr + 7] = pose.quat

    def _body_id(self, link: str) -> int:
        b = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, link)
        if b < 0:
            valid = (
                element_name(self.model, mujoco.mjtObj.mjOBJ_BODY, i)
                for i in range(1, self.model.nbody)
            )
            raise UnknownNameError("link", link, valid)
        return b

    def _forward(self, q: Sequence[float] | np.ndarray | None) -> mujoco.MjData:
        d = self._data
        d.qpos[self._qsel] = self._q if q is None else self._checked_q(q)
        mujoco.mj_kinematics(self.model, d)
        return d

    def link_pose(self, link: str, q: Sequence[float] | np.ndarray | None = None) -> Pose:
        """World pose of a body frame at ``q`` (default: the current configuration)."""
        b = self._body_id(link)
        return _body_pose(self._forward(q), b)

    def tool_pose(self, q: Sequence[float] | np.ndarray | None = None) -> Pose:
        """World pose of the robot's tool site (z approach, y closing)."""
        d = self._forward(q)
        s = self.model.site(self.robot.spec.tool_site).id
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, d.site_xmat[s])
        return Pose(d.site_xpos[s].copy(), quat)

    # ----------------------------------------------------------------------- collisions

    def is_valid(self, q: np.ndarray) -> bool:
        """True iff the robot at ``q`` (carrying the attached objects) touches nothing.

        Hot path: no argument checking beyond what numpy does on assignment.
        """
        d = self._data
        try:  # a float64 row of the robot's length
            self._qpos_cells[self._qspan] = q  # type: ignore[call-overload]
        except (TypeError, ValueError):  # anything else: numpy's checks and conversions
            d.qpos[self._qsel] = q
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_collision(self.model, d)
        return d.ncon == 0 or self._contacts_allowed()

    def _contacts_allowed(self) -> bool:
        """Whether every contact just found is farther than its pair's limit."""
        if not (self._filter_carrying if self._attached else self._filter_free):
            return False  # every contact found is closer than its pair's limit
        return not self._blocking_contacts(self._data).size

    def partial_checker(
        self, q_ref: np.ndarray, lead: Sequence[int],
        follow: Sequence[tuple[int, float, Sequence[tuple[int, float]]]] = (),
    ) -> Callable[[Indexable], bool]:
        """:meth:`is_valid` of ``q_ref`` with some joints changed, as a function of their
        values: ``x[k]`` sets joint ``lead[k]`` (indices into q), and each follower
        ``(joint, offset, ((k, ratio), ...))`` is set to ``offset + sum(ratio * x[k])``.
        ``x`` need only be indexable (an OMPL state will do): a planner's inner loop then
        writes MuJoCo's qpos directly and builds no array, which saves about a fifth of a
        check's time. The reference row and then the joints one by one are written through
        a memoryview of qpos (a float store, no numpy indexing), a follower's terms by a
        plain loop: about 1 us of a check's 10 in the kitchen."""
        model, data = self.model, self._data
        qpos, kinematics, collision = data.qpos, mujoco.mj_kinematics, mujoco.mj_collision
        cells = self._qpos_cells
        adr = self.robot.qpos_adr
        lead_adr = tuple(enumerate(int(adr[i]) for i in lead))
        follow_adr = tuple((int(adr[j]), float(offset), tuple((int(k), float(r)) for k, r in terms))
                           for j, offset, terms in follow)
        q_ref = np.asarray(q_ref, dtype=float).copy()
        rows, contacts_allowed = self._qsel, self._contacts_allowed
        # the reference row through typed memory too, where the robot's block is contiguous
        store: Any = qpos if self._qspan is None else cells
        row: Any = q_ref if self._qspan is None else q_ref.data

        def is_valid(x: Indexable) -> bool:
            store[rows] = row
            for k, a in lead_adr:
                cells[a] = x[k]
            for a, value, terms in follow_adr:
                for k, ratio in terms:
                    value += ratio * x[k]
                cells[a] = value
            kinematics(model, data)
            collision(model, data)
            return data.ncon == 0 or contacts_allowed()

        return is_valid

    # ----------------------------------------------------------------------- focus

    def reach(self, joints: Sequence[int], q: Sequence[float] | np.ndarray) -> Reach | None:
        """Where the robot can get when only ``joints`` (indices into q) move from ``q``:
        the parts they move stay within a distance of a segment (:class:`Reach`). None when
        the moved parts hang from no single joint (e.g. the planar base's three), where no
        useful bound exists. Kept per joint set, fixed joint values and attachments."""
        key = (tuple(int(i) for i in joints),
               np.delete(np.asarray(q, dtype=float), list(joints)).tobytes(),
               self.model.body_pos.tobytes())  # ghosts move with what is attached
        if key not in self._reaches:
            if len(self._reaches) >= 64:
                self._reaches.clear()
            moved = {int(self.robot.joint_ids[i]) for i in joints}
            self._reaches[key] = moving_reach(self._forward(q), moved,
                                              self.robot.spec.tool_site)
        return self._reaches[key]

    @contextmanager
    def focused(self, joints: Sequence[int], q: Sequence[float] | np.ndarray
                ) -> Iterator[bool]:
        """For a block in which only ``joints`` move from ``q``, and ``q`` is valid: the
        collision pairs that cannot change are left out of every check (yields whether
        any were). Robot parts that do not move keep their pairs with those that do, and
        lose those with their surroundings (unchanged since ``q``); static geometry and
        resting objects beyond the moving parts' :meth:`reach`, clearances included, are
        switched off. Checks in the block answer as without it; the bits are restored
        after it."""
        m = self.model
        bits = self._focus_bits(joints, q)
        if bits is None:
            yield False
            return
        saved = (m.geom_contype.copy(), m.geom_conaffinity.copy(),
                 m.body_contype.copy(), m.body_conaffinity.copy())
        try:
            m.geom_contype[:], m.geom_conaffinity[:] = bits[0], bits[1]
            m.body_contype[:], m.body_conaffinity[:] = bits[2], bits[3]
            yield True
        finally:
            m.geom_contype[:], m.geom_conaffinity[:] = saved[0], saved[1]
            m.body_contype[:], m.body_conaffinity[:] = saved[2], saved[3]

    def _focus_bits(self, joints: Sequence[int], q: Sequence[float] | np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        """:meth:`focused`'s (geom contype, geom conaffinity, body contype, body
        conaffinity), None when there is no reach bound. Kept per joint set and everything
        they depend on (the state, ghost poses, margins, bits): queries from one state
        (candidate goals tried in turn, reruns, a benchmark's seeds) compute it once; it
        costs about 0.1 ms, a twentieth of a short query."""
        m = self.model
        d = self._forward(q)
        key = (tuple(int(i) for i in joints), d.qpos.tobytes(), m.body_pos.tobytes(),
               m.geom_margin.tobytes(), m.geom_contype.tobytes(),
               m.geom_conaffinity.tobytes(), self._group.tobytes())
        if key in self._focus:
            return self._focus[key]
        bounds = self.reach(joints, q)
        bits = None
        if bounds is not None:
            contype, conaffinity = m.geom_contype.copy(), m.geom_conaffinity.copy()
            margin = float(np.max(m.geom_margin))
            group = self._group  # one bit per geom: masks by a bitwise and, not np.isin
            fixed = ((group & _ROBOT_BITS) != 0) & ~bounds.moving[m.geom_bodyid]
            contype[fixed] = FIXED
            conaffinity[fixed] &= ARM | BODY | GHOST
            around = ((group & _SURROUNDING_BITS) != 0) & (m.geom_rbound > 0)
            gap = bounds.distance(d.geom_xpos[around]) - m.geom_rbound[around]
            far = np.flatnonzero(around)[gap > bounds.radius + 2.0 * margin + 1e-3]
            contype[far] = conaffinity[far] = 0
            bits = (contype, conaffinity, body_bits(m, contype), body_bits(m, conaffinity))
        if len(self._focus) >= 64:
            self._focus.clear()
        self._focus[key] = bits
        return bits

    def _blocking_contacts(self, d: mujoco.MjData) -> np.ndarray:
        """Indices of contacts closer than their pair's limit (see :meth:`set_clearance`)."""
        n = d.ncon
        geoms = d.contact.geom[:n]
        pair = self._group[geoms[:, 0]] | self._group[geoms[:, 1]]
        return np.flatnonzero(d.contact.dist[:n] < self._limit[pair])

    def collisions(self, q: Sequence[float] | np.ndarray) -> list[tuple[str, str]]:
        """Named pairs (geom name, or body name for unnamed geoms) in contact at ``q``."""
        d = self._data
        d.qpos[self._qsel] = self._checked_q(q)
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_collision(self.model, d)
        labels = self._geom_label
        pairs = []
        for i in self._blocking_contacts(d):
            c = d.contact[i]
            pair = (labels[c.geom1], labels[c.geom2])
            if pair not in pairs:
                pairs.append(pair)
        return pairs

    def near_resting_object(self, q: Sequence[float] | np.ndarray, distance: float) -> bool:
        """Whether the robot or what it carries at ``q`` is closer than ``distance`` (m)
        beyond the clearances to a resting object (one to grasp, or just let go), the
        static scene and the floor aside; ``q`` is valid. One collision pass with the
        clearances raised, as :meth:`collisions` makes."""
        with self.keeping(self._clearance + distance, self._carried_clearance + distance):
            d = self._data
            d.qpos[self._qsel] = self._checked_q(q)
            mujoco.mj_kinematics(self.model, d)
            mujoco.mj_collision(self.model, d)
            pairs = d.contact.geom[self._blocking_contacts(d)]
            return bool(np.any(self._group[pairs] == OBJECT))

    def gripper_gap(self, obj: str, q: Sequence[float] | np.ndarray,
                    link: str | None = None, limit: float = 1.0) -> float:
        """Distance (m) between the gripper (what is below ``link``, default the grasping
        link) at ``q`` and the resting object ``obj``; ``limit`` when farther than that.
        A grasp configuration must bring the fingers to the object."""
        link_id = self._body_id(self.robot.spec.grasp_link if link is None else link)
        m = self.model
        gripper = [g for g in range(m.ngeom) if self._group[g] in ROBOT
                   and in_subtree(m, int(m.geom_bodyid[g]), link_id)]
        return self._gap(q, gripper, self._object_geoms[obj], limit)

    def support_gap(self, obj: str, q: Sequence[float] | np.ndarray,
                    limit: float = 1.0) -> float:
        """Distance (m) between the attached object ``obj`` at ``q`` and what it could rest
        on (the static scene, the floor, resting objects); ``limit`` when farther. A place
        configuration must put the object down on something."""
        att = self._attached.get(obj)
        if att is None:
            raise ModelError(f"object {obj!r} is not attached")
        supports = np.flatnonzero(np.isin(self._group, SURROUNDINGS)).tolist()
        return self._gap(q, list(self._ghosts[att.link, obj].geom_ids), supports, limit)

    def object_gap(self, obj: str, pose: Pose, limit: float = 1.0) -> float:
        """Signed distance (m) between ``obj`` put at ``pose`` and its surroundings (the
        static scene, the floor, the other resting objects; negative: it would sink into
        them), ``limit`` when farther: whether a place pose is free and supported, before
        any robot configuration is sought for it. The object may be attached."""
        adr = self._object_qadr_of(obj)
        own = self._object_geoms[obj]
        others = [int(g) for g in np.flatnonzero(np.isin(self._group, SURROUNDINGS))
                  if g not in own]
        d = self._data
        saved = d.qpos[adr:adr + 7].copy()
        d.qpos[adr:adr + 3], d.qpos[adr + 3:adr + 7] = pose.pos, pose.quat
        try:
            return self._gap(None, own, others, limit)
        finally:
            d.qpos[adr:adr + 7] = saved
            mujoco.mj_kinematics(self.model, d)

    def resting(self, obj: str, pose: Pose, *, above: float = 0.0,
                within: float = SETTLE_DISTANCE) -> Pose:
        """``pose`` lowered onto what is below it, to ``above`` (m) over it, when it floats
        up to ``within`` higher; else ``pose`` itself. A pose given a little too high
        (Kautham's warehouse problem floats its can 1.9 cm over the table, which Kautham,
        without physics, never notices) would drop the object under dynamics."""
        gap = self.object_gap(obj, pose, limit=within + above)
        if not above + 1e-3 < gap <= within + above:
            return pose
        lowered = Pose(pose.pos - np.array([0.0, 0.0, gap - above]), pose.quat)
        after = self.object_gap(obj, lowered, limit=within + above)
        return lowered if abs(after - above) < 1e-3 else pose  # what was near was not below

    def _gap(self, q: Sequence[float] | np.ndarray | None, geoms_a: Sequence[int],
             geoms_b: Sequence[int], limit: float) -> float:
        d = self._forward(q)
        return min((mujoco.mj_geomDistance(self.model, d, a, b, limit, None)
                    for a in geoms_a for b in geoms_b), default=limit)

    # ----------------------------------------------------------------------- attach

    def attach(self, obj: str, link: str | None = None) -> Pose:
        """Carry ``obj`` rigidly with ``link`` (default: the robot's grasping link) from now
        on; returns its pose in the link frame."""
        self._object_qadr_of(obj)
        link = self.robot.spec.grasp_link if link is None else link
        if link not in self._grasp_links:
            raise UnknownNameError("grasping link", link, self._grasp_links)
        if obj in self._attached:
            raise ModelError(f"object {obj!r} is already attached to {self._attached[obj].link}")
        ghost = self._ghosts.get((link, obj))
        if ghost is None:
            raise UnknownNameError(f"object for link {link}", obj, self._grasp_links[link])
        relative = self.link_pose(link).inverse() * self.object_pose(obj)
        m = self.model
        m.body_pos[ghost.body_id] = relative.pos
        m.body_quat[ghost.body_id] = relative.quat
        for g in ghost.geom_ids:
            m.geom_contype[g] = GHOST
            m.geom_conaffinity[g] = AFFINITY[GHOST]
            self._group[g] = GHOST
        for g in self._object_geoms[obj]:
            m.geom_contype[g] = 0
            m.geom_conaffinity[g] = 0
        refresh_body_bits(m, ghost.body_id)
        refresh_body_bits(m, self._object_body[obj])
        self._attached[obj] = Attachment(link, relative)
        return relative

    def detach(self, obj: str) -> None:
        """Release ``obj`` where its link holds it at the current configuration."""
        self._object_qadr_of(obj)
        att = self._attached.get(obj)
        if att is None:
            raise ModelError(f"object {obj!r} is not attached")
        pose = self.object_pose(obj)
        m = self.model
        for g in self._ghosts[att.link, obj].geom_ids:
            m.geom_contype[g] = 0
            m.geom_conaffinity[g] = 0
            self._group[g] = 0
        for g in self._object_geoms[obj]:
            m.geom_contype[g] = OBJECT
            m.geom_conaffinity[g] = AFFINITY[OBJECT]
        refresh_body_bits(m, self._ghosts[att.link, obj].body_id)
        refresh_body_bits(m, self._object_body[obj])
        del self._attached[obj]
        self.set_object_pose(obj, pose)

    @property
    def grasp_links(self) -> Mapping[str, tuple[str, ...]]:
        """Links that can carry objects -> the objects each can carry."""
        return MappingProxyType(self._grasp_links)
