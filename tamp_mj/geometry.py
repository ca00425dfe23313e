"""Rigid poses and quaternions (w, x, y, z), in plain numpy.

MuJoCo's convention is used inside the library; Kautham files write ``x y z qx qy qz qw``
and axis-angle, so the converters for those live here too and are used at file boundaries.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

_IDENTITY_QUAT = np.array([1.0, 0.0, 0.0, 0.0])


def quat_normalize(q: Sequence[float] | np.ndarray) -> np.ndarray:
    """Unit quaternion with w >= 0 (one representative of q and -q)."""
    q = np.asarray(q, dtype=float)
    n = float(np.linalg.norm(q))
    if n < 1e-12:
        raise ValueError("zero quaternion")
    q = q / n
    return -q if q[0] < 0 else q


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a * b (apply b first, then a)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quat_conj(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = quat_normalize(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def mat_to_quat(m: np.ndarray) -> np.ndarray:
    """Rotation matrix -> unit quaternion (Shepperd's method, numerically stable)."""
    m = np.asarray(m, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    return quat_normalize(q)


def axis_angle_to_quat(axis: Sequence[float], angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=float)
    n = float(np.linalg.norm(axis))
    if n < 1e-12:
        return _IDENTITY_QUAT.copy()
    half = 0.5 * angle
    return quat_normalize(np.concatenate([[np.cos(half)], np.sin(half) * axis / n]))


def yaw_to_quat(yaw: float) -> np.ndarray:
    return np.array([np.cos(0.5 * yaw), 0.0, 0.0, np.sin(0.5 * yaw)])


def quat_to_yaw(q: np.ndarray) -> float:
    w, x, y, z = q
    return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def quat_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Rotation angle (rad, in [0, pi]) between two orientations."""
    d = abs(float(np.dot(quat_normalize(a), quat_normalize(b))))
    return 2.0 * float(np.arccos(min(1.0, d)))


@dataclass(frozen=True, slots=True)
class Pose:
    """A rigid transform: position (3,) and unit quaternion (4,) w x y z."""

    pos: np.ndarray
    quat: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "pos", np.asarray(self.pos, dtype=float).reshape(3))
        object.__setattr__(self, "quat", quat_normalize(np.asarray(self.quat).reshape(4)))

    @classmethod
    def identity(cls) -> Pose:
        return cls(np.zeros(3), _IDENTITY_QUAT)

    @classmethod
    def from_xyz_xyzw(cls, values: Sequence[float]) -> Pose:
        """Kautham/paper order: x y z qx qy qz qw."""
        x, y, z, qx, qy, qz, qw = (float(v) for v in values)
        return cls(np.array([x, y, z]), np.array([qw, qx, qy, qz]))

    @classmethod
    def from_xyz_axis_angle(cls, values: Sequence[float]) -> Pose:
        """Kautham demo order: x y z ax ay az angle."""
        x, y, z, ax, ay, az, angle = (float(v) for v in values)
        return cls(np.array([x, y, z]), axis_angle_to_quat([ax, ay, az], angle))

    @classmethod
    def from_matrix(cls, pos: np.ndarray, mat: np.ndarray) -> Pose:
        return cls(np.asarray(pos, dtype=float), mat_to_quat(np.asarray(mat).reshape(3, 3)))

    def to_xyz_xyzw(self) -> list[float]:
        w, x, y, z = self.quat
        return [*map(float, self.pos), float(x), float(y), float(z), float(w)]

    def matrix(self) -> np.ndarray:
        return quat_to_mat(self.quat)

    def inverse(self) -> Pose:
        qi = quat_conj(self.quat)
        return Pose(-quat_to_mat(qi) @ self.pos, qi)

    def __mul__(self, other: Pose) -> Pose:
        """Composition: (self * other) maps other's frame through self."""
        return Pose(self.pos + self.matrix() @ other.pos, quat_mul(self.quat, other.quat))

    def transform_point(self, p: Sequence[float]) -> np.ndarray:
        return self.pos + self.matrix() @ np.asarray(p, dtype=float)

    def distance(self, other: Pose) -> tuple[float, float]:
        """(position error in m, orientation error in rad)."""
        return float(np.linalg.norm(self.pos - other.pos)), quat_angle(self.quat, other.quat)
