"""Cameras from intrinsics land points where K projects them; depth is metres along the axis; ids are exact."""
import numpy as np
import pytest

import phong
from conftest import quad

W, H = 160, 120
K = np.array([[150.0, 0.0, 61.0], [0.0, 140.0, 47.5], [0.0, 0.0, 1.0]])  # principal point far off-centre
CV_FROM_GL = np.diag([1.0, -1.0, -1.0, 1.0])  # OpenGL camera axes → OpenCV camera axes (and back)


def rotation(axis, degrees):
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(4)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def pose():
    """A world_from_camera (OpenCV axes) that is neither identity nor axis-aligned."""
    T = rotation(1, 25) @ rotation(0, -10) @ rotation(2, 5)
    T[:3, 3] = (0.4, -0.3, 1.2)
    return T


# Marker centres in OpenCV camera space (x right, y down, z forward).
MARKERS_CV = [(-0.9, -0.6, 3.0), (0.7, -0.4, 2.5), (0.0, 0.0, 3.5), (-0.5, 0.7, 2.2), (1.1, 0.6, 4.0)]


def marker_scene(world_from_cv, convention):
    objects = []
    for c in MARKERS_CV:
        half = 2.5 * c[2] / K[0, 0]  # about 5 pixels across
        v, f = quad(c, half)  # in the camera's plane z = const
        v_world = (world_from_cv @ np.c_[v, np.ones(len(v))].T).T[:, :3]
        objects.append(phong.Object(phong.Mesh(v_world, f)))
    T = world_from_cv if convention == "opencv" else world_from_cv @ CV_FROM_GL
    camera = phong.Camera.from_intrinsics(K, width=W, height=H, world_from_camera=T, convention=convention,
                                          near=0.05, far=50)
    return phong.Scene(image=phong.Image(width=W, height=H), camera=camera, objects=objects, cull="none")


@pytest.mark.parametrize("convention", ["opencv", "opengl"])
def test_markers_land_at_K_projection(convention):
    out = phong.Renderer().render(marker_scene(pose(), convention), aovs=("object_id", "depth"))
    ids, depth = out["object_id"], out["depth"]
    rows, cols = np.mgrid[0:H, 0:W]
    for i, (x, y, z) in enumerate(MARKERS_CV):
        mask = ids == i
        assert mask.sum() >= 16, f"marker {i} covers {mask.sum()} pixels"
        u, v = K[0, 0] * x / z + K[0, 2], K[1, 1] * y / z + K[1, 2]  # OpenCV pixel coordinates
        # The mean of the covered pixels' centres (integer coordinates in K's convention).
        assert abs(cols[mask].mean() - u) <= 0.5 and abs(rows[mask].mean() - v) <= 0.5, (i, u, v)
        assert np.allclose(depth[mask], z, rtol=1e-5)  # the marker plane is at z along the axis


def test_both_conventions_draw_the_same_picture():
    a = phong.Renderer().render(marker_scene(pose(), "opencv"))["color"]
    b = phong.Renderer().render(marker_scene(pose(), "opengl"))["color"]
    assert np.array_equal(a, b)


@pytest.mark.parametrize("distance", [0.37, 3.7, 37.0])
def test_plane_depth_is_its_distance(distance):
    # A plane perpendicular to the viewing axis at `distance` from the eye, seen by a look-at camera.
    eye = np.array([0.25, -0.5, 1.0])
    v, f = quad(eye - (0, 0, distance), 10.0 * distance)
    scene = phong.Scene(image=phong.Image(width=64, height=48),
                        camera=phong.Camera.look_at(eye=eye, target=eye - (0, 0, 1), near=0.01, far=1000),
                        objects=[phong.Object(phong.Mesh(v, f))])
    out = phong.Renderer().render(scene, aovs=("depth", "object_id", "normal"))
    assert (out["object_id"] == 0).all()
    assert out["depth"].dtype == np.float32
    assert np.abs(out["depth"] / distance - 1).max() <= 1e-6
    assert np.allclose(out["normal"], (0, 0, 1), atol=1e-6)


def test_ids_background_and_triangles():
    # Two squares side by side; each split along its diagonal from (-1,-1) to (1,1).
    left, right = quad((-1.2, 0, 0), 1.0), quad((1.2, 0, 0), 1.0)
    scene = phong.Scene(image=phong.Image(width=200, height=100),
                        camera=phong.Camera.look_at(eye=(0, 0, 4), fovy=40),
                        objects=[phong.Object(phong.Mesh(*left)), phong.Object(phong.Mesh(*right)),
                                 phong.Object(phong.Mesh(*quad((0, 0, -1), 3.0)))])  # behind both
    out = phong.Renderer().render(scene, aovs=("object_id", "triangle_id", "depth", "normal", "color"))
    ids, tri, depth, normal = out["object_id"], out["triangle_id"], out["depth"], out["normal"]
    assert ids.dtype == np.int32 and tri.dtype == np.int32
    assert ids[2, 2] == -1 and tri[2, 2] == -1 and np.isinf(depth[2, 2]) and (normal[2, 2] == 0).all()
    # Image row 50 is y = 0; columns left and right of each square's centre, away from its diagonal.
    camera_px = lambda x, y: (int(round(100 + x * 50 / (4 * np.tan(np.radians(20))))),
                              int(round(50 - y * 50 / (4 * np.tan(np.radians(20))))))
    for obj, cx in ((0, -1.2), (1, 1.2)):
        col, row = camera_px(cx + 0.5, -0.5)  # below the diagonal: triangle 0 (0, 1, 2)
        assert ids[row, col] == obj and tri[row, col] == 0
        col, row = camera_px(cx - 0.5, 0.5)   # above it: triangle 1 (0, 2, 3)
        assert ids[row, col] == obj and tri[row, col] == 1
    # Between the squares the third object shows (x = 0.1, y = -0.05 at z = 0 is below its diagonal).
    col, row = camera_px(0.1, -0.05)
    assert ids[row, col] == 2 and tri[row, col] == 0
    # ids are never blended: every value is an object index or -1.
    assert set(np.unique(ids)) <= {-1, 0, 1, 2}
