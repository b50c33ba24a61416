"""phong.render_views: one scene from many cameras, as stacked arrays."""
import dataclasses
from typing import Dict, Iterable, Optional, Sequence, Union

import numpy as np

from ._core import Error, Renderer
from ._scene import Camera, Scene


def render_views(scene: Scene, cameras: Union[Sequence[Camera], np.ndarray], aovs: Iterable[str] = ("color",), *,
                 K=None, convention: str = "opencv", near: float = 0.1, far: float = 100.0,
                 renderer: Optional[Renderer] = None) -> Dict[str, np.ndarray]:
    """Renders `scene` from each camera and returns a dict name → array stacked over the views: color
    (N, H, W, 3) uint8, depth (N, H, W) float32, ... (the outputs of Renderer.render).

    `cameras` is a list of phong.Camera, or an (N, 4, 4) array of poses (world_from_camera in `convention`'s
    axes) seen through one pinhole K (3×3, pixels; required then) at the scene's image size. Only the camera
    changes between views: the scene is prepared once (a Renderer of its own unless `renderer` is given)."""
    aovs = tuple(aovs)
    if isinstance(cameras, np.ndarray) or (len(cameras) and not isinstance(cameras[0], Camera)):
        poses = np.asarray(cameras, dtype=np.float64)
        if poses.ndim != 3 or poses.shape[1:] != (4, 4):
            raise Error(f"cameras: expected a list of phong.Camera or an (N, 4, 4) array of poses, got shape {poses.shape}")
        if K is None:
            raise Error("K: poses need the pinhole matrix K (3×3, pixels)")
        w, h = scene.image.width, scene.image.height
        cameras = [Camera.from_intrinsics(K, w, h, world_from_camera=T, convention=convention, near=near, far=far)
                   for T in poses]
    elif K is not None:
        raise Error("K: give K with an array of poses, not with phong.Camera objects (they carry their own)")
    if len(cameras) == 0:
        raise Error("cameras: no views")
    r = renderer if renderer is not None else Renderer()
    stacked = {}
    for i, camera in enumerate(cameras):
        view = dataclasses.replace(scene, camera=camera)
        if aovs == ("color",):
            if i == 0:
                stacked["color"] = np.empty((len(cameras), scene.image.height, scene.image.width, 3), np.uint8)
            r.render_into(view, color=stacked["color"][i])
            continue
        out = r.render(view, aovs=aovs)
        for name, a in out.items():
            if i == 0:
                stacked[name] = np.empty((len(cameras),) + a.shape, a.dtype)
            stacked[name][i] = a
    return stacked
