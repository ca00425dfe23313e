"""Motion planning for one control set with OMPL, validity from the MuJoCo world model.

Planning coordinates: one dimension per control of the control set that moves a joint.
A control that drives several joints (the gripper control moves both fingers) is planned as
one dimension, the first joint it moves; the others follow it with the ratio the control
set defines. Bounds are the joint limits of ``world.robot``; the unlimited base yaw is a
wrapped angle, so the base turns whichever way is shorter. Joints outside the control set
stay as in ``start`` (the goal's values for them are ignored).

Validity is ``world.is_valid`` on the full configuration, so objects attached in the world
(``world.attach``) are carried along and checked: a transfer motion is an ordinary query
made while the object is attached. Once the start is known valid, the query runs inside
``world.focused`` (when the world has it): the collision pairs its motion cannot change
(robot parts it does not move against their surroundings, geometry beyond the reach of
the parts it moves) are left out, with the same answers.

Pipeline of :func:`plan_motion`: start/goal checks (colliding geoms named) -> direct edge
(when valid, returned without a planner run; ``planner == "direct"``) -> end legs -> OMPL
(first exact solution; approximate ones are failures) -> settling at the rows -> random
shortcuts -> settling at the final criterion -> interpolation to ``max_step`` -> dense
re-validation.

End legs (:mod:`tamp_mj.motion.legs`): an end within ``NEAR_CONTACT`` of the robot's
surroundings (beyond the clearances: a grasp, a place) is where OMPL's coarse edge checks
go wrong, an edge grazing the object just before reaching it. OMPL therefore plans to a
point with the tool ``LEG_LENGTH`` back along its approach axis (else lifted, else half as
far), and the path joins it to the end by a straight edge that passed the final criterion
before OMPL ran; the legs are kept as they are (settling and shortcuts work between them).
An end where no such point is valid with its edge, or whose chart cannot move the tool
freely (the base alone), is planned to directly.

The final criterion for an edge between two waypoints: a configuration every ``max_step``
(in the joint that moves most), and configurations between those so that no robot point
(link origins, tool site, carried object) moves more than ``sweep_step`` between checks
(:mod:`tamp_mj.motion.sweep`; a joint step alone moves the fingertips by centimetres). OMPL
checks its edges much more coarsely (every ``EDGE_RESOLUTIONS[0] * max_step``), which is
what makes planning fast, so every edge of its path is settled before the path is used, in
two passes. The first checks rows only (no sweep: a tenth of the checks): a greedy pass
drops the waypoints whose neighbours see each other at their rows, remembering per edge the
waypoints merged away. Random shortcuts come next; the second pass then checks what is left
at the final criterion: a merged edge that fails gets its waypoints back, and any other edge
that fails is replaced by a local path between its ends: one waypoint near the edge's
middle when a few random tries find one whose halves pass, else a local OMPL run (at most
``_REPAIRS`` repairs over both passes, ``REPAIR_BUDGET`` checks each). The sweep is thus
paid only for the path returned, and a piece a shortcut leaves of an edge that passed is
known to pass (it is cut at that edge's rows). A path that cannot be settled reruns the
query with a derived seed and finer OMPL edge checks (``EDGE_RESOLUTIONS``), all within
``time_limit``. Random shortcuts are checked at the final criterion; shortcutting, greedy
tries included, is bounded by ``SIMPLIFY_CHECKS`` per query, and the random shortcuts by a
budget proportional to the path (``SHORTCUTS_PER_WAYPOINT`` tries per waypoint, at most
``SHORTCUT_SHARE`` times the checks its settling at the rows took); a straight path is not
shortcut. ``search=False`` stops after the direct edge (a move only worth having straight).
The dense re-validation at the end walks every row of the interpolated path: an edge that
already passed the identical test (same points, same sweep) has only its end row re-checked,
the others are checked in full. A path that fails is never returned.

Timing: ``plan_time`` is everything but post-processing, so it includes the OMPL runs that
repair edges; ``simplify_time`` is settling (without those runs), shortcutting,
interpolation and the re-validation.

Determinism: each OMPL run reseeds OMPL from the seed (see
:mod:`tamp_mj.motion.ompl_backend`) and shortcutting draws from
``numpy.random.default_rng(seed)`` with a budget in checks, not seconds, so one seed gives
one path, in one process or across processes. Exceptions: PRM/PRM* (threaded), runs that
end on the time limit, and shortcutting stopped by its 0.25 s safety clock on an overloaded
machine.
"""

from tamp_mj.motion.chart import JointChart, joint_chart, joint_limits
from tamp_mj.motion.planners import KAUTHAM_ALIASES, PLANNERS, resolve_planner
from tamp_mj.motion.query import plan_motion
from tamp_mj.motion.results import MotionResult, MotionStatus
from tamp_mj.motion.validity import path_collision

__all__ = [
    "KAUTHAM_ALIASES",
    "PLANNERS",
    "JointChart",
    "MotionResult",
    "MotionStatus",
    "joint_chart",
    "joint_limits",
    "path_collision",
    "plan_motion",
    "resolve_planner",
]
