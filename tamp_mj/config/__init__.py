"""TAMP configuration files: the XML layer that links PDDL actions to geometry.

Two dialects are read, and may share most tags:

* **paper** (Fig. 1 of the paper): ``<Problemfiles>`` with ``<pddldomain name=>``,
  ``<pddlproblem name=>`` and ``<kautham name=>`` or ``<scene name=>`` (for tamp-mj both
  name the MuJoCo MJCF scene; ``scene`` wins when both are given); ``<States><Initial>``
  with ``<Object name=>x y z qx qy qz qw</Object>`` and
  ``<Robot name= controlfile=>controls</Robot>``; ``<Actions>`` with ``<Pick>``/``<Place>``
  (attributes ``robot object region``) and ``<Move>`` (``robot region_from region_to``)
  whose children are ``Obj``, ``Rob``, ``Link``, ``Cont``, ``Regioncontrols``, ordered
  ``<Graspconf grasp=>`` candidates, ``Pose``, ``Poseregion``
  (``xmin xmax ymin ymax z`` + 4 orientation numbers) and, for Move, two ``<Conf>``.
  The template's ``<pddl domain name=..>`` and ``<Move region= region=>`` are not
  well-formed XML; the reader's error says what to write instead.
* **kautham** (the Kautham/ktmpb demo files): ``<directory>`` (recorded, not used),
  ``<Object name= kthname=>`` (``name`` is the PDDL symbol, ``kthname`` the scene object),
  ``Graspcontrols``/``GraspControls``, ``Grasptransf``, ``HomeControls`` (=
  ``Regioncontrols``), ``InitControls``/``GoalControls`` (= the two ``Conf``), and
  ``Rob``/``Link``/``Obj`` as indices or names. A ``Link`` index counts the robot's bodies
  in MJCF order (0 = ``base_link``); a ``Rob`` index must be 0.

**Paths** are relative to the configuration file.

**Pose orientation convention**: ``<Object>``, ``<Pose>`` and ``<Poseregion>`` end in
four orientation numbers, read as ``qx qy qz qw`` in the paper dialect and as axis-angle
``vx vy vz theta`` (rad; a zero axis means identity, as in Kautham) in the Kautham dialect.
``<Config orientation="quaternion">`` or ``orientation="axis-angle"`` overrides the
default; a file mixing both dialects' tags must say which. ``<Grasptransf>`` (the tool
site's pose in the object frame) is always ``x y z qx qy qz qw``.

A ``Move`` element also grounds the move in the opposite direction (its two
configurations swapped), as the ktmpb client does.
"""

from tamp_mj.config.model import (
    ACTION_KINDS,
    ORIENTATIONS,
    ActionMatch,
    ActionSpec,
    Controls,
    FileRef,
    GraspConf,
    GraspTransform,
    ObjectState,
    PoseRegion,
    PoseSpec,
    Ref,
    RobotState,
    Source,
    TampConfig,
)
from tamp_mj.config.reader import parse_config
from tamp_mj.config.validate import (
    DEFAULT_LINK,
    check_config,
    is_stay,
    load_config,
    resolve_link,
    resolve_object,
    robot_links,
    robot_name,
    validate_config,
)

__all__ = [
    "ACTION_KINDS",
    "DEFAULT_LINK",
    "ORIENTATIONS",
    "ActionMatch",
    "ActionSpec",
    "Controls",
    "FileRef",
    "GraspConf",
    "GraspTransform",
    "ObjectState",
    "PoseRegion",
    "PoseSpec",
    "Ref",
    "RobotState",
    "Source",
    "TampConfig",
    "check_config",
    "is_stay",
    "load_config",
    "parse_config",
    "resolve_link",
    "resolve_object",
    "robot_links",
    "robot_name",
    "validate_config",
]
