"""phong.batch and phong.render_views (issue 20): the module's runs write the command line's files byte for
byte; cameras.json loads back into cameras that render the same images; render_views stacks what one
Renderer gives view by view, from cameras or from poses and one K."""
import dataclasses
import json
import pathlib
import subprocess

import numpy as np
import pytest

import phong
import phong.batch
from conftest import read_png_rgb

SCENE = {"image": {"width": 48, "height": 36},
         "objects": [{"mesh": {"primitive": "torus"}, "transform": {"translate": [-1, 0, 0]}},
                     {"mesh": {"primitive": "sphere"}, "transform": {"translate": [1, 0, 0]}}]}


@pytest.fixture
def dataset(tmp_path):
    (tmp_path / "pair.json").write_text(json.dumps(SCENE))
    jobs = tmp_path / "jobs.jsonl"
    jobs.write_text(
        '{"id": "orbit", "scene": "pair.json", "orbit": {"count": 5, "elevation": [10, 50]}, "aovs": ["color", "depth", "object_id"]}\n'
        '{"id": "views", "scene": "pair.json", "views": [{"position": [0, 3, 5]}, {"position": [4, 1, 2], "fovy": 35}]}\n')
    return tmp_path, jobs


def files(root):
    return {str(p.relative_to(root)): p.read_bytes() for p in pathlib.Path(root).rglob("*")
            if p.is_file() and "manifest" not in p.parts}


def test_run_writes_the_command_lines_files(dataset, cli):
    tmp, jobs = dataset
    assert phong.batch.check(jobs) == [("orbit", 5), ("views", 2)]
    seen = []
    summary = phong.batch.run(jobs, tmp / "py", shard=(1, 2), progress=seen.append)
    assert summary["failed"] == 0 and summary["views"] == summary["rendered"] > 0
    assert seen and seen[-1]["done"] == seen[-1]["total"] == summary["views"]
    subprocess.run([cli, "batch", str(jobs), "-o", str(tmp / "cli"), "--shard", "1/2", "--progress", "none"],
                   check=True, capture_output=True)
    assert files(tmp / "py") == files(tmp / "cli")
    assert (tmp / "py" / "manifest" / "1-of-2.jsonl").exists()


def test_bad_job_files_raise(dataset):
    tmp, _ = dataset
    bad = tmp / "bad.jsonl"
    bad.write_text('{"id": "a", "scene": "pair.json", "orbit": {"count": "many"}}\n')
    with pytest.raises(phong.Error, match=r"bad\.jsonl:1: orbit\.count"):
        phong.batch.check(bad)
    with pytest.raises(phong.Error, match="shard"):
        phong.batch.run(bad.with_name("jobs.jsonl"), tmp / "x", shard=(2, 2))


def test_loaded_cameras_render_the_datasets_images(dataset):
    tmp, jobs = dataset
    phong.batch.run(jobs, tmp / "out")
    scene = phong.load(str(tmp / "pair.json"))
    for job, count in (("orbit", 5), ("views", 2)):
        cams = phong.batch.load_cameras(tmp / "out" / job / "cameras.json")
        assert len(cams) == count
        images = phong.render_views(scene, cams)["color"]
        for v in range(count):
            np.testing.assert_array_equal(images[v], read_png_rgb(tmp / "out" / job / f"{v:04d}.png"), f"{job} {v}")


def test_render_views_stacks_the_renderers_views():
    import os
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "pair.json")
        with open(path, "w") as f:
            json.dump(SCENE, f)
        scene = phong.load(path)
    cams = [phong.Camera.look_at(eye=(3 * np.sin(a), 1.0, 3 * np.cos(a))) for a in np.linspace(0, 3, 4)]
    out = phong.render_views(scene, cams, aovs=("color", "depth", "object_id"))
    assert out["color"].shape == (4, 36, 48, 3) and out["depth"].shape == (4, 36, 48)
    r = phong.Renderer()
    for i, c in enumerate(cams):
        one = r.render(dataclasses.replace(scene, camera=c), aovs=("color", "depth", "object_id"))
        for name in one:
            np.testing.assert_array_equal(out[name][i], one[name], f"{name} of view {i}")
    # Poses with one K: the same as cameras from_intrinsics.
    K = np.array([[40.0, 0, 23.5], [0, 40.0, 17.5], [0, 0, 1]])
    # OpenCV poses at z = 6 and 7 on the +Z axis, looking down −Z (camera z forward, y down).
    poses = np.stack([np.array([[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, z], [0, 0, 0, 1.0]]) for z in (6.0, 7.0)])
    by_pose = phong.render_views(scene, poses, K=K)["color"]
    for i, T in enumerate(poses):
        c = phong.Camera.from_intrinsics(K, 48, 36, world_from_camera=T)
        np.testing.assert_array_equal(by_pose[i], r.render(dataclasses.replace(scene, camera=c))["color"])
    assert by_pose[0].any(), "the objects are in view"
    with pytest.raises(phong.Error, match="K"):
        phong.render_views(scene, poses)
