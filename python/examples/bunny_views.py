"""docs/python.md's walk-through as one script: the bunny from 36 directions into numpy, with depth and ids,
shown with matplotlib (saved as a PNG when there is no display).

    /usr/bin/python3 python/examples/bunny_views.py PATH/TO/stanford-bunny.obj [out.png]
"""
import sys
import time

import numpy as np

import phong

mesh_path = sys.argv[1]
out_png = sys.argv[2] if len(sys.argv) > 2 else "bunny-views.png"

scene = phong.load(mesh_path)            # framed and lit as `phong render bunny.obj` does
scene.image = phong.Image(width=256, height=256, background=(1, 1, 1))
scene.lights = []                        # no lights: a white headlight at the eye, which follows the views
mesh = scene.objects[0].mesh
lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
centre, radius = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2

renderer = phong.Renderer()              # one per thread; keeps the prepared mesh between views
views = 36
color = np.zeros((views, 256, 256, 3), np.uint8)
depth = np.zeros((views, 256, 256), np.float32)
object_id = np.zeros((views, 256, 256), np.int32)
t0 = time.perf_counter()
for i in range(views):
    angle = 2 * np.pi * i / views
    eye = centre + 2.6 * radius * np.array([np.sin(angle), 0.35, np.cos(angle)])
    scene.camera = phong.Camera.look_at(eye=eye, target=centre, fovy=45, near=radius, far=5 * radius)
    out = renderer.render(scene, aovs=("color", "depth", "object_id"))
    color[i], depth[i], object_id[i] = out["color"], out["depth"], out["object_id"]
seconds = time.perf_counter() - t0
print(f"{views} views with depth and ids in {seconds:.2f} s: {views / seconds:.1f} views/s")

t0 = time.perf_counter()
for i in range(views):
    angle = 2 * np.pi * i / views
    eye = centre + 2.6 * radius * np.array([np.sin(angle), 0.35, np.cos(angle)])
    scene.camera = phong.Camera.look_at(eye=eye, target=centre, fovy=45, near=radius, far=5 * radius)
    renderer.render_into(scene, color=color[i])  # colour only, into the array: no allocation
seconds = time.perf_counter() - t0
print(f"{views} views, colour only, in {seconds:.2f} s: {views / seconds:.1f} views/s")
print("depth range", float(depth[np.isfinite(depth)].min()), float(depth[np.isfinite(depth)].max()),
      "covered pixels per view", int((object_id >= 0).sum() / views))

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, axes = plt.subplots(3, 6, figsize=(12, 6.4))
for k, i in enumerate(range(0, views, 6)):
    axes[0, k].imshow(color[i])
    axes[1, k].imshow(np.where(np.isfinite(depth[i]), depth[i], np.nan), cmap="viridis")
    axes[2, k].imshow(object_id[i], cmap="gray", vmin=-1, vmax=0)
    axes[0, k].set_title(f"view {i}")
for ax in axes.ravel():
    ax.axis("off")
fig.tight_layout()
fig.savefig(out_png, dpi=80)
print("wrote", out_png)
