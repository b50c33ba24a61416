"""phong.batch: datasets — the job files and runs of `phong batch` (docs/batch.md), and the cameras they
record.

    import phong.batch
    phong.batch.check("jobs.jsonl")                         # [("bunny", 36), ...]; raises phong.Error for a bad line
    summary = phong.batch.run("jobs.jsonl", "out", shard=(3, 16), resume=True)
    cams = phong.batch.load_cameras("out/bunny/cameras.json")   # phong.Camera per view

run is the same code as the command line: the same files, byte for byte, for the same shard.
"""
import json as _json
from typing import Callable, List, Optional, Tuple

import numpy as np

from . import _core
from ._scene import Camera

__all__ = ["check", "run", "load_cameras"]


def check(jobs: str) -> List[Tuple[str, int]]:
    """Reads and checks a job file as `phong batch --check` does; returns (id, number of views) per job.
    Raises phong.Error naming the file, line and key of the first bad line."""
    return [tuple(j) for j in _core._batch_check(str(jobs))]


def run(jobs: str, out: str, shard: Tuple[int, int] = (0, 1), resume: bool = False,
        aov_format: str = "standard", threads: int = 0,
        progress: Optional[Callable[[dict], None]] = None) -> dict:
    """Renders shard `shard` = (index, count) of the job file `jobs` into the folder `out`, as
    `phong batch JOBS -o OUT --shard index/count` does. `resume` skips views whose files match the
    manifests' hashes; `aov_format` is "standard" (PFM, 16-bit PNG ids) or "npy"; `progress`, if given, is
    called with a dict (done, total, rendered, skipped, failed, seconds, job) after each view. Releases the
    GIL while rendering. Returns the summary: views, rendered, skipped, failed, seconds, failures (one line
    per failed job). A failing job does not raise; a bad job file or an unusable folder does."""
    index, count = shard
    return _core._batch_run(str(jobs), str(out), int(index), int(count), bool(resume), aov_format, int(threads),
                            progress)


def load_cameras(path: str) -> List[Camera]:
    """The cameras of a job's views from its OUT/<id>/cameras.json, as phong.Camera objects that render the
    same views (K and the OpenCV pose; an orthographic view keeps its visible height)."""
    with open(path) as f:
        record = _json.load(f)
    cameras = []
    for v in record["views"]:
        T = np.asarray(v["worldFromCamera"], dtype=np.float64)
        if v["K"] is None:
            # OpenCV axes → OpenGL's (the pose of an orthographic camera as the scene format takes it).
            gl = T @ np.diag([1.0, -1.0, -1.0, 1.0])
            cameras.append(Camera(projection="orthographic", height=v["orthographic"]["height"],
                                  world_from_camera=gl, convention="opengl", near=v["near"], far=v["far"]))
        else:
            cameras.append(Camera.from_intrinsics(np.asarray(v["K"]), v["width"], v["height"], world_from_camera=T,
                                                  convention="opencv", near=v["near"], far=v["far"]))
    return cameras
