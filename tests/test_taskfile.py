"""Task files: exact round trip, continuous yaw, and malformed files reported with their line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from tamp_mj.errors import ConfigError
from tamp_mj.geometry import Pose, yaw_to_quat
from tamp_mj.taskfile import Segment, TaskPlan, read_taskfile, write_taskfile

HOME = [0.07, 0.0550, -0.0004, -0.0118, 1.6690, -1.4661, 1.3006, 0.0, 0.045, 0.045, 0.0, -0.1309]


def _plan(tmp_path: Path) -> TaskPlan:
    rng = np.random.default_rng(7)
    transit = np.array([[1.2, -1.2, np.pi / 2, *HOME]] * 3) + rng.normal(0, 0.1, (3, 15))
    # a base turn through +pi: the reader must keep the yaw continuous
    transfer = np.array([[1.0, 0.3, a, *HOME] for a in np.linspace(2.8, 3.6, 5)])
    can = Pose(np.array([1.17, -0.4, 0.91]), yaw_to_quat(0.3))
    return TaskPlan(
        scene=tmp_path / "scene.xml",
        initial_objects={"cokecan_2": can, "glass_1": Pose.identity()},
        segments=[
            Segment("transit", transit, action="(pick tiago redcan countera)"),
            # the pick ends on row 1; two actions end together on the last row
            Segment("transfer", transfer, "cokecan_2", "arm_7_link",
                    "(pick tiago redcan countera) (move tiago a b) (stay tiago b)",
                    marks=((1, "(pick tiago redcan countera)"), (4, "(move tiago a b)"),
                           (4, "(stay tiago b)"))),
        ],
    )


def test_round_trip_is_exact(tmp_path: Path) -> None:
    plan = _plan(tmp_path)
    path = tmp_path / "task.xml"
    write_taskfile(plan, path)
    back = read_taskfile(path)
    assert back.scene == plan.scene
    assert list(back.initial_objects) == ["cokecan_2", "glass_1"]
    for name, pose in plan.initial_objects.items():
        assert np.array_equal(back.initial_objects[name].pos, pose.pos)
        assert np.allclose(back.initial_objects[name].quat, pose.quat, atol=1e-15)
    assert len(back.segments) == 2
    for a, b in zip(plan.segments, back.segments, strict=True):
        assert (a.kind, a.object, a.link, a.action, a.marks) == (
            b.kind, b.object, b.link, b.action, b.marks)
        assert np.array_equal(np.delete(a.path, 2, axis=1), np.delete(b.path, 2, axis=1))
        assert np.allclose(a.path[:, 2], b.path[:, 2], atol=1e-12, rtol=0)  # via quaternion
    # writing what was read gives the same numbers (the yaw quaternion to the last bit or so)
    write_taskfile(back, tmp_path / "again.xml")
    first, again = (
        np.array(p.read_text().replace("<", " <").replace(">", "> ").split(), dtype=object)
        for p in (path, tmp_path / "again.xml")
    )
    assert first.shape == again.shape
    numeric = np.array([_is_number(t) for t in first])
    assert list(first[~numeric]) == list(again[~numeric])
    assert np.allclose(first[numeric].astype(float), again[numeric].astype(float), atol=1e-15)


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def test_rows_are_kautham_layout(tmp_path: Path) -> None:
    path = tmp_path / "task.xml"
    write_taskfile(_plan(tmp_path), path)
    text = path.read_text()
    assert text.startswith("<?xml")
    assert '<Transfer object="cokecan_2" robot="tiago" link="arm_7_link"' in text
    row = text.split("<Conf>")[1].split("</Conf>")[0].split()
    assert len(row) == 19
    assert float(row[2]) == 0.0 and float(row[3]) == 0.0 and float(row[4]) == 0.0  # z, qx, qy
    # action ends are attributes of plain <Conf> rows: every block still holds only Confs
    assert '<Conf ends="(pick tiago redcan countera)">' in text
    assert '<Conf ends="(move tiago a b)&#10;(stay tiago b)">' in text
    root = etree.fromstring(path.read_bytes())
    for block in root.iter("Transit", "Transfer"):
        assert {child.tag for child in block} == {"Conf"}
        assert all(len((c.text or "").split()) == 19 for c in block)


def test_file_without_marks_reads_as_unmarked_segments(tmp_path: Path) -> None:
    path = tmp_path / "old.xml"
    path.write_text(f'<Task name="s.xml"><Transit action="(a)"><Conf>{GOOD_ROW}</Conf>'
                    f"<Conf>{GOOD_ROW}</Conf></Transit></Task>")
    (segment,) = read_taskfile(path).segments
    assert segment.marks == () and segment.action == "(a)"


GOOD_ROW = "1 2 0 0 0 0 1 " + " ".join(["0.1"] * 12)


@pytest.mark.parametrize(
    ("body", "line", "message"),
    [
        (f"<Transit>\n<Conf>{GOOD_ROW} 5</Conf></Transit>", 3, "expected 19 numbers"),
        ("<Transit>\n\n<Conf>" + GOOD_ROW.replace("0.1", "x", 1) + "</Conf></Transit>", 4,
         "not a number"),
        (f"<Transfer object='c' robot='tiago'>\n<Conf>{GOOD_ROW}</Conf></Transfer>", 2,
         "lacks attribute(s) link"),
        ("<Transit>\n</Transit>", 2, "no <Conf>"),
        (f"<Transit><Conf>{GOOD_ROW}</Conf></Transit>\n<Wrong/>", 3, "unexpected <Wrong>"),
        ("<Initialstate>\n<Object object='c'>1 2 3</Object></Initialstate>", 3,
         "expected 7 numbers"),
        (f"<Transit>\n<Conf>{GOOD_ROW.replace('0 0 0 1', '0.5 0 0 0.866', 1)}</Conf></Transit>",
         3, "rotation about z"),
        (f"<Transit><Conf>{GOOD_ROW}</Conf>\n</Transfer>", 3, "mismatch"),
        (f"<Transit>\n<Conf ends=' '>{GOOD_ROW}</Conf></Transit>", 3, "names no action"),
    ],
)
def test_malformed_files_name_file_and_line(
    tmp_path: Path, body: str, line: int, message: str
) -> None:
    path = tmp_path / "bad.xml"
    path.write_text(f'<Task name="s.xml">\n{body}\n</Task>\n')
    with pytest.raises(ConfigError) as exc:
        read_taskfile(path)
    assert exc.value.line == line, str(exc.value)
    assert message in str(exc.value)
    assert str(path) in str(exc.value)


def test_missing_file_and_empty_task(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        read_taskfile(tmp_path / "absent.xml")
    path = tmp_path / "empty.xml"
    path.write_text('<Task name="s.xml"/>')
    with pytest.raises(ConfigError, match="no <Transit> or <Transfer>"):
        read_taskfile(path)


def test_segment_validates_shape_and_transfer_fields() -> None:
    with pytest.raises(ConfigError, match="segment path"):
        Segment("transit", np.zeros((2, 14)))
    with pytest.raises(ConfigError, match="needs an object"):
        Segment("transfer", np.zeros((2, 15)), object="can")
    for marks in (((2, "(a)"),), ((1, "(a)"), (0, "(b)")), ((0, ""),), ((0, "(a)\n(b)"),)):
        with pytest.raises(ConfigError, match="mark"):
            Segment("transit", np.zeros((2, 15)), marks=marks)
