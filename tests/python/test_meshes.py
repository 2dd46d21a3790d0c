# Zone meshes as numpy arrays, and the same mesh files `ezlift mesh` writes.
import subprocess

import numpy as np
import pytest

import ezlift


def test_zone_meshes_are_closed_solids():
    s = ezlift.default_scenario()
    meshes = ezlift.mesh_zones(s, max_error=1e-2)
    assert [m.name for m in meshes] == [f"ez_{i}" for i in range(16)]
    for m, z in zip(meshes, s.zones):
        assert m.vertices.dtype == np.float64 and m.vertices.shape[1] == 3
        assert m.faces.dtype == np.int32 and m.faces.shape[1] == 3
        assert m.faces.min() >= 0 and m.faces.max() < len(m.vertices)
        # Watertight and consistently oriented: every directed edge once, its reverse once.
        edges = np.concatenate([m.faces[:, [0, 1]], m.faces[:, [1, 2]], m.faces[:, [2, 0]]])
        directed = {tuple(e) for e in edges.tolist()}
        assert len(directed) == len(edges)
        assert all((b, a) in directed for a, b in directed)
        # The mesh covers the zone's disc (plus max_error) around its centre.
        r = np.hypot(m.vertices[:, 0] - z.center[0], m.vertices[:, 1] - z.center[1])
        assert r.max() <= z.max_range + 2e-2 and r.max() >= z.max_range
    checker = ezlift.MeshChecker(s, max_error=1e-2)
    name, v, f = checker.mesh(3)
    assert name == "ez_3"
    np.testing.assert_array_equal(v, meshes[3].vertices)
    np.testing.assert_array_equal(f, meshes[3].faces)
    with pytest.raises(IndexError):
        checker.mesh(16)


def test_export_is_the_cli_file(tmp_path, ezlift_binary, data_dir):
    for ext in ("obj", "stl", "glb"):
        ezlift.export_mesh(tmp_path / f"py.{ext}", max_error=1e-2)
        subprocess.run([ezlift_binary, "mesh", "--max-error", "0.01", "--output", str(tmp_path / f"cli.{ext}"), "--quiet"],
                       check=True)
        assert (tmp_path / f"py.{ext}").read_bytes() == (tmp_path / f"cli.{ext}").read_bytes()
    back = ezlift.import_meshes(tmp_path / "py.obj")
    assert len(back) == 16 and back[0].name == "ez_0"
    # With a path, as plan --mesh-output draws it.
    p = ezlift.dubins_shortest((0, 0, 0), (1, 1, 0), 0.1).to_control_path()
    ezlift.export_mesh(tmp_path / "with_path.obj", max_error=1e-2, path=p)
    assert "g path" in (tmp_path / "with_path.obj").read_text() or "o path" in (tmp_path / "with_path.obj").read_text()


def test_mesh_errors(tmp_path):
    with pytest.raises(ezlift.InputError, match="unsupported extension"):
        ezlift.export_mesh(tmp_path / "x.txt")
    with pytest.raises(ezlift.InputError, match="max_error"):
        ezlift.mesh_zones(max_error=-1)
    with pytest.raises(ezlift.InputError):
        ezlift.import_meshes(tmp_path / "missing.obj")
    (tmp_path / "open.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(ezlift.MeshError) as e:
        ezlift.import_meshes(tmp_path / "open.obj")
    assert isinstance(e.value, ValueError)
