"""The rangebrep Python module (issue 7): reconstruct, segment and fuse on
numpy arrays, the same B-rep as the command line, and the command line's
errors as Python exceptions.

Run by CTest (python/CMakeLists.txt), which sets PYTHONPATH to the built
module and RANGEBREP_CLI to the command line.
"""

import json
import math
import os
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import rangebrep

CLI = os.environ.get("RANGEBREP_CLI", "rangebrep")
SIZE = 96


def ortho_camera(width=SIZE, height=SIZE):
    return {"model": "orthographic", "width": width, "height": height,
            "cx": (width - 1) / 2, "cy": (height - 1) / 2,
            "pixel_size": 1.0, "depth_scale": 0.05}


def roof(size=SIZE):
    """Two planes meeting along a ridge down the middle, nearest the camera
    there, raw 16-bit values (depth 0.05 a unit)."""
    u = np.arange(size)
    row = 10000 + 12 * np.maximum(u, size - 1 - u)
    return np.tile(row, (size, 1)).astype(np.uint16)


def write_pgm16(path, depth):
    height, width = depth.shape
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n65535\n" % (width, height))
        f.write(depth.astype(">u2").tobytes())


def run_cli(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True,
                          text=True)


def test_roof_is_two_faces_with_exact_vertices():
    brep = rangebrep.reconstruct(roof(), ortho_camera())
    assert len(brep.faces) == 2
    assert brep.vertices.shape == (len(brep.vertices_exact), 3)
    assert brep.vertices.dtype == np.float64
    assert brep.edges.shape[1] == 2 and brep.edges.dtype == np.int64
    assert brep.edge_faces.shape == brep.edges.shape
    assert len(brep.edge_kinds) == len(brep.edges)
    assert "convex" in brep.edge_kinds  # the ridge
    # Each coordinate is its exact rational rounded once to the nearest
    # double: Fraction -> float rounds correctly.
    for point, exact in zip(brep.vertices, brep.vertices_exact):
        assert [float(Fraction(x)) for x in exact] == list(point)
    for face in brep.faces:
        assert len(face.outer) >= 3
        assert face.holes == []
        assert math.isclose(np.linalg.norm(face.normal), 1.0)
        assert face.pixel_count > 0
        # Its vertices lie on its plane.
        for v in face.outer:
            assert abs(np.dot(face.normal, brep.vertices[v]) + face.d) < 1e-9


def test_same_brep_as_the_command_line(tmp_path):
    depth = roof()
    write_pgm16(tmp_path / "roof.depth.pgm", depth)
    (tmp_path / "roof.camera.json").write_text(json.dumps(ortho_camera()))
    run = run_cli("reconstruct", tmp_path / "roof.depth.pgm",
                  "-o", tmp_path / "cli.off", "--json", tmp_path / "cli.json")
    assert run.returncode == 0, run.stderr
    brep = rangebrep.reconstruct(depth, ortho_camera())
    assert brep.to_json() == (tmp_path / "cli.json").read_text()
    brep.to_off(str(tmp_path / "py.off"))
    assert (tmp_path / "py.off").read_bytes() == \
        (tmp_path / "cli.off").read_bytes()
    # Float arrays of the same values give the same B-rep.
    again = rangebrep.reconstruct(depth.astype(np.float64), ortho_camera())
    assert len(again.faces) == 2


def test_outputs(tmp_path):
    brep = rangebrep.reconstruct(roof(), ortho_camera(), triangulate=True)
    assert all(len(p) == 3 for p in brep.polygons)
    brep.to_ply(str(tmp_path / "b.ply"))
    assert (tmp_path / "b.ply").read_bytes().startswith(b"ply\n")
    document = json.loads(brep.to_json())
    assert len(document["faces"]) == 2
    if rangebrep.step_available():
        brep.to_step(str(tmp_path / "b.step"))
        text = (tmp_path / "b.step").read_text()
        assert text.startswith("ISO-10303-21;")
        assert "FILE_NAME('b'" in text
    else:
        with pytest.raises(rangebrep.Failure, match="STEP is not available"):
            brep.to_step(str(tmp_path / "b.step"))


def test_segment_labels_the_two_planes():
    labels = rangebrep.segment(roof(), ortho_camera())
    assert labels.shape == (SIZE, SIZE) and labels.dtype == np.int32
    assert set(np.unique(labels)) - {0} == {1, 2}
    # The left half is one region, the right half the other.
    assert labels[SIZE // 2, 10] != labels[SIZE // 2, SIZE - 10]


def test_mask_and_invalid_pixels():
    depth = roof().astype(np.float64)
    depth[:, : SIZE // 2] = np.nan  # no measurement: one plane left
    brep = rangebrep.reconstruct(depth, ortho_camera())
    assert len(brep.faces) == 1
    mask = np.zeros((SIZE, SIZE), dtype=np.uint8)
    mask[:, SIZE // 2:] = 1
    assert len(rangebrep.reconstruct(roof(), ortho_camera(),
                                     mask=mask).faces) == 1


def test_errors_carry_the_command_lines_messages():
    with pytest.raises(rangebrep.InputError, match="2-D array"):
        rangebrep.reconstruct(np.zeros((4, 4, 2)), ortho_camera())
    with pytest.raises(rangebrep.InputError, match="is empty"):
        rangebrep.reconstruct(np.zeros((0, 4)), ortho_camera())
    with pytest.raises(rangebrep.InputError, match="96x96 but its camera is "
                       "64x96"):
        rangebrep.reconstruct(roof(), ortho_camera(width=64))
    camera = ortho_camera()
    del camera["width"]
    with pytest.raises(rangebrep.InputError, match="camera.*width"):
        rangebrep.reconstruct(roof(), camera)
    negative = roof().astype(np.float64)
    negative[3, 5] = -1
    with pytest.raises(rangebrep.InputError,
                       match=r"negative depth at pixel \(5, 3\)"):
        rangebrep.reconstruct(negative, ortho_camera())
    with pytest.raises(rangebrep.Failure, match="no usable pixel"):
        rangebrep.reconstruct(np.zeros((SIZE, SIZE)), ortho_camera())
    with pytest.raises(rangebrep.InputError, match="mask"):
        rangebrep.reconstruct(roof(), ortho_camera(), mask=np.ones((3, 3)))
    with pytest.raises(TypeError):
        rangebrep.reconstruct(roof(), ortho_camera(), colour="blue")
    # Both are the standard exceptions' kinds too.
    assert issubclass(rangebrep.InputError, ValueError)
    assert issubclass(rangebrep.Failure, RuntimeError)


def look_at(eye, target=(0, 0, 0), up=(0, 0, 1)):
    """Camera-to-world R, t as scenes/FORMAT.md defines look_at."""
    eye = np.asarray(eye, dtype=float)
    z = np.asarray(target, dtype=float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z]), eye


def test_fuse_four_views_of_a_box(tmp_path):
    """A 60 x 40 x 30 box on a floor seen from four sides; the fused solid,
    the same as `rangebrep fuse` makes."""
    box = {"name": "box", "type": "box", "size": [60, 40, 30],
           "pose": {"translate": [0, 0, 15]}}
    floor = {"name": "floor", "type": "box", "size": [600, 600, 10],
             "pose": {"translate": [0, 0, -5]}}
    views = []
    for k in range(4):
        angle = math.radians(45 + 90 * k)
        R, t = look_at([400 * math.cos(angle), 400 * math.sin(angle), 400])
        camera = {"model": "orthographic", "width": 200, "height": 200,
                  "pixel_size": 0.8, "depth_scale": 0.05,
                  "pose": {"R": R.tolist(), "t": t.tolist()}}
        scene = {"camera": camera, "objects": [floor, box],
                 "noise": {"sigma": 0.1}, "seed": k}
        (tmp_path / f"v{k}.scene.json").write_text(json.dumps(scene))
        run = run_cli("synth", tmp_path / f"v{k}.scene.json",
                      "-o", tmp_path / f"v{k}")
        assert run.returncode == 0, run.stderr
        views.append({"depth": f"v{k}.depth.png", "R": R.tolist(),
                      "t": t.tolist()})
    poses = tmp_path / "box.poses.json"
    poses.write_text(json.dumps({"views": views}))
    solid = rangebrep.fuse(str(poses))
    assert solid.vertices.shape[1] == 3
    assert len(solid.faces) >= 6
    assert abs(solid.volume - 60 * 40 * 30) < 0.05 * 60 * 40 * 30
    run = run_cli("fuse", poses, "--json", tmp_path / "cli.json")
    assert run.returncode == 0, run.stderr
    ours, theirs = json.loads(solid.to_json()), json.loads(
        (tmp_path / "cli.json").read_text())
    for document in (ours, theirs):  # the timings differ
        document.pop("milliseconds", None)
        for view in document.get("views", []):
            view.pop("milliseconds", None)
    assert ours == theirs
    with pytest.raises(rangebrep.InputError):
        rangebrep.fuse(str(tmp_path / "missing.poses.json"))


def test_version():
    assert rangebrep.__version__.count(".") == 2
