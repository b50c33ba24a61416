"""The scene as Python data: one dataclass per part of a scene file (docs/scene-format.md), snake_case.

These are plain values the C++ side reads field by field when a frame is drawn (python/src/scene_convert.cpp);
edit them freely between frames. Ranges are checked by the library when a Renderer prepares the scene, with
the scene file's messages. Colours are linear RGB in [0, 1]; angles in degrees; matrices 4×4, row-major
as printed (numpy), mapping column vectors.
"""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

Vec3 = Tuple[float, float, float]
# A material's map: none, an image (phong.Texture), or an image file's path, read relative to the folder of
# the scene's source_path (as a scene file's maps are), else to the current directory.
Map = Union[None, _core.Texture, str, os.PathLike]


@dataclass
class Image:
    """The image: size in pixels and the background colour."""
    width: int = 640
    height: int = 480
    background: Vec3 = (0.0, 0.0, 0.0)


@dataclass
class Camera:
    """A camera: look-at (position, target, up) or a pose (world_from_camera); fovy/height or intrinsics.

    Build one with Camera.look_at or Camera.from_intrinsics. A Scene whose camera is None frames its
    bounding box from +Z, as `phong render` does for a scene file without a camera.
    """
    position: Vec3 = (0.0, 0.0, 5.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    projection: str = "perspective"   # or "orthographic"
    fovy: float = 45.0                # degrees, vertical (perspective)
    height: float = 2.0               # world units visible vertically (orthographic)
    near: float = 0.1
    far: float = 100.0
    intrinsics: Optional[Tuple[float, float, float, float]] = None  # (fx, fy, cx, cy) in pixels
    world_from_camera: Optional[np.ndarray] = None                  # 4×4 rigid pose; replaces position/target/up
    convention: str = "opengl"        # the axes of world_from_camera: "opengl" (y up, −z forward) or "opencv"
    image_size: Optional[Tuple[int, int]] = None  # (width, height) the intrinsics are for; checked at render

    @classmethod
    def look_at(cls, eye: Sequence[float], target: Sequence[float] = (0, 0, 0),
                up: Sequence[float] = (0, 1, 0), fovy: float = 45.0, near: float = 0.1,
                far: float = 100.0) -> "Camera":
        """A perspective camera at `eye` looking at `target`."""
        return cls(position=tuple(eye), target=tuple(target), up=tuple(up), fovy=fovy, near=near, far=far)

    @classmethod
    def from_intrinsics(cls, K, width: int, height: int, world_from_camera=None,
                        convention: str = "opencv", near: float = 0.1, far: float = 100.0) -> "Camera":
        """A pinhole camera from its 3×3 matrix K (pixels) for a width × height image.

        K's pixel coordinates are OpenCV's: (0, 0) is the centre of the top-left pixel, v grows downward,
        so a point projects to u = fx·x/z + cx, v = fy·y/z + cy in OpenCV camera axes. `world_from_camera`
        (4×4, default identity) is the camera's pose in `convention`'s axes: "opencv" (x right, y down,
        z forward) or "opengl" (x right, y up, −z forward). K must have no skew.
        """
        T = np.eye(4) if world_from_camera is None else np.asarray(world_from_camera, dtype=np.float64)
        return cls(intrinsics=_core._intrinsics_of_K(K),
                   world_from_camera=T, convention=convention, near=near, far=far,
                   image_size=(int(width), int(height)))


@dataclass
class Light:
    """A light, OpenGL's glLight parameters (docs/scene-format.md, lights). See PointLight,
    DirectionalLight, SpotLight."""
    type: str = "point"
    position: Vec3 = (0.0, 0.0, 0.0)
    direction: Vec3 = (0.0, 0.0, -1.0)       # directional: the way the light travels
    spot_direction: Vec3 = (0.0, 0.0, -1.0)
    spot_cutoff: float = 180.0
    spot_exponent: float = 0.0
    ambient: Vec3 = (0.0, 0.0, 0.0)
    diffuse: Vec3 = (1.0, 1.0, 1.0)
    specular: Vec3 = (1.0, 1.0, 1.0)
    constant_attenuation: float = 1.0
    linear_attenuation: float = 0.0
    quadratic_attenuation: float = 0.0


@dataclass
class PointLight(Light):
    """A point light at `position`."""
    type: str = "point"


@dataclass
class DirectionalLight(Light):
    """A light at infinity travelling along `direction`."""
    type: str = "directional"


@dataclass
class SpotLight(Light):
    """A point light with a cone: spot_direction, spot_cutoff (half-angle, degrees), spot_exponent."""
    type: str = "spot"


@dataclass
class Material:
    """glMaterial's parameters (OpenGL's defaults), and the maps that modulate them per point.

    Each map (None, a phong.Texture or an image file's path) multiplies its term by the texel at the
    point's (u, v): diffuse_map kd, ambient_map ka (kd when only diffuse_map is given), specular_map ks,
    emission_map ke (docs/scene-format.md, materials). A mesh drawn with maps needs uvs. A path is read
    when the scene is drawn, relative to the folder of Scene.source_path if set, else to the current
    directory; the same unchanged file is read once while its texture is in use.

    `parameters` holds the lighting models' own parameters by their scene-file names (e.g.
    {"roughness": 0.2, "f0": 0.5} for cook-torrance); a model reads its own and takes its default for those
    not given. phong.lighting_models() lists every model with its parameters' ranges and defaults; a name
    no model reads or a value out of range raises phong.Error naming the key when the scene is used.
    """
    ambient: Vec3 = (0.2, 0.2, 0.2)
    diffuse: Vec3 = (0.8, 0.8, 0.8)
    specular: Vec3 = (0.0, 0.0, 0.0)
    emission: Vec3 = (0.0, 0.0, 0.0)
    shininess: float = 0.0
    diffuse_map: Map = None
    ambient_map: Map = None
    specular_map: Map = None
    emission_map: Map = None
    texture_wrap: str = "repeat"       # outside [0, 1]: repeat, clamp (the edge texel), mirror
    texture_filter: str = "trilinear"  # trilinear (mipmapped), bilinear, nearest
    parameters: Dict[str, float] = field(default_factory=dict)  # the lighting models' (roughness, sigma, ...)


@dataclass
class Object:
    """An object: a mesh drawn with a material (a name in Scene.materials; None = the default) and a
    4×4 world-from-object transform (None = identity). shading, lighting, normals override the scene's.

    Objects loaded from a file of several meshes have `parts`, a list of (Mesh, material name or None),
    instead of `mesh`. source, file and where record where a loaded object came from (for to_json).
    """
    mesh: Optional[_core.Mesh] = None
    material: Optional[str] = None
    transform: Optional[np.ndarray] = None
    shading: Optional[str] = None
    lighting: Optional[str] = None
    normals: Optional[str] = None
    back_material: Optional[str] = None
    name: str = ""
    parts: Optional[List[Tuple[_core.Mesh, Optional[str]]]] = None
    source: str = ""
    file: str = ""
    where: str = ""


@dataclass
class Scene:
    """A scene: what a scene file holds (docs/scene-format.md), its render keys as snake_case fields."""
    image: Image = field(default_factory=Image)
    camera: Optional[Camera] = None
    lights: List[Light] = field(default_factory=list)        # empty: a white headlight at the eye
    materials: Dict[str, Material] = field(default_factory=dict)
    objects: List[Object] = field(default_factory=list)
    shading: str = "phong"            # flat, gouraud, phong
    lighting: str = "phong"           # a name of phong.lighting_models(): phong, blinn-phong, cook-torrance, ...
    interpolation: str = "perspective"
    viewer: str = "local"
    cull: str = "back"
    normals: str = "auto"
    two_sided: bool = False
    normalize: bool = True
    color_space: str = "linear"       # linear; srgb: texels decoded from sRGB, the image encoded to it
    samples: int = 1                  # multisample anti-aliasing: 1, 2, 4, 8 or 16 samples per pixel
    global_ambient: Vec3 = (0.2, 0.2, 0.2)
    warnings: List[str] = field(default_factory=list)   # what loading dropped or repaired
    source_path: str = ""             # the file it was loaded from; the base of relative mesh and map paths

    @staticmethod
    def from_json(text: str, path: str = "<string>") -> "Scene":
        """Parses scene-file text; `path` names it in errors and is the base of relative mesh paths."""
        return _core._parse(text, path)

    def to_json(self, path: str = "") -> str:
        """The scene as scene-file text (mesh and image paths relative to the folder of `path`). Objects
        built from arrays and textures made from arrays have no file to name: phong.Error."""
        return _core._to_json(self, path)

    def save(self, path: str) -> None:
        """Writes to_json(path) to `path`, atomically."""
        _core._save(self, path)

    def check(self) -> None:
        """Raises phong.Error for what a Renderer would refuse (the scene file's rules)."""
        _core._check(self)

    def copy(self) -> "Scene":
        """A copy whose lists, dicts and cameras may be edited apart (meshes and textures are shared:
        immutable)."""
        return dataclasses.replace(
            self, image=dataclasses.replace(self.image),
            camera=None if self.camera is None else dataclasses.replace(self.camera),
            lights=[dataclasses.replace(l) for l in self.lights],
            materials={k: dataclasses.replace(v, parameters=dict(v.parameters)) for k, v in self.materials.items()},
            objects=[dataclasses.replace(o) for o in self.objects], warnings=list(self.warnings))
