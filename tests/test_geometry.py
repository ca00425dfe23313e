"""Pose algebra and the file-format conversions."""

from __future__ import annotations

import numpy as np

from tamp_mj.geometry import Pose, axis_angle_to_quat, mat_to_quat, quat_to_mat, quat_to_yaw


def test_compose_inverse_is_identity() -> None:
    rng = np.random.default_rng(0)
    for _ in range(50):
        p = Pose(rng.normal(size=3), rng.normal(size=4))
        e = p * p.inverse()
        assert np.allclose(e.pos, 0, atol=1e-12)
        assert np.allclose(e.quat, [1, 0, 0, 0], atol=1e-12)


def test_matrix_roundtrip() -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        q = Pose(np.zeros(3), rng.normal(size=4)).quat
        assert np.allclose(mat_to_quat(quat_to_mat(q)), q, atol=1e-10)


def test_kautham_orders() -> None:
    p = Pose.from_xyz_xyzw([1, 2, 3, 0, 0, 0.70710678, 0.70710678])
    assert np.isclose(quat_to_yaw(p.quat), np.pi / 2)
    assert np.allclose(p.to_xyz_xyzw()[3:], [0, 0, 0.70710678, 0.70710678])
    a = Pose.from_xyz_axis_angle([0, 0, 0, 0, 0, 1, np.pi / 2])
    assert np.allclose(a.quat, axis_angle_to_quat([0, 0, 1], np.pi / 2))
    assert np.allclose(a.transform_point([1, 0, 0]), [0, 1, 0])
