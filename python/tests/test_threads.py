"""render releases the GIL: threads give serial bytes, two 1-thread renderers in two threads run in parallel,
and loading meshes in a threaded interpreter never forks (the own OBJ/PLY/STL readers serve)."""
import os
import pathlib
import threading
import time

import numpy as np
import pytest

import phong
from conftest import quad


def scene_for(i):
    # A sphere-ish mesh built in numpy, seen from a camera that differs per index.
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 65), np.linspace(0.01, np.pi - 0.01, 33))
    V = np.c_[(np.sin(v) * np.cos(u)).ravel(), np.cos(v).ravel(), (np.sin(v) * np.sin(u)).ravel()]
    cols = u.shape[1]
    F = []
    for r in range(u.shape[0] - 1):
        for c in range(cols - 1):
            a, b = r * cols + c, r * cols + c + 1
            F += [[a, b, a + cols], [b, b + cols, a + cols]]
    mesh = phong.Mesh(V, np.array(F), normals=V)
    angle = 0.4 * i
    return phong.Scene(image=phong.Image(width=96, height=72),
                       camera=phong.Camera.look_at(eye=(3 * np.sin(angle), 0.5, 3 * np.cos(angle))),
                       materials={"m": phong.Material(diffuse=(0.7, 0.3, 0.2), specular=(1, 1, 1), shininess=20)},
                       objects=[phong.Object(mesh, material="m")],
                       lights=[phong.PointLight(position=(2, 3, 4))])


def test_four_threads_fifty_renders_each_equal_serial():
    scenes = [scene_for(i) for i in range(8)]
    serial = [phong.Renderer(threads=1).render(s)["color"] for s in scenes]
    failures = []

    def work(t):
        r = phong.Renderer(threads=1)
        for k in range(50):
            i = (t + k) % len(scenes)
            if not np.array_equal(r.render(scenes[i])["color"], serial[i]):
                failures.append((t, k))

    threads = [threading.Thread(target=work, args=(t,)) for t in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not failures


def test_a_shared_renderer_is_safe():
    scenes = [scene_for(i) for i in range(4)]
    serial = [phong.Renderer().render(s)["color"] for s in scenes]
    shared, failures = phong.Renderer(threads=1), []

    def work(t):
        for k in range(20):
            if not np.array_equal(shared.render(scenes[(t + k) % 4])["color"], serial[(t + k) % 4]):
                failures.append((t, k))

    threads = [threading.Thread(target=work, args=(t,)) for t in range(3)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    assert not failures


def speedup(run, workers):
    """(Time of run(w) for each worker one after the other) / (time of all at once, one thread each)."""
    t0 = time.perf_counter()
    for w in workers:
        run(w)
    serial = time.perf_counter() - t0
    threads = [threading.Thread(target=run, args=(w,)) for w in workers]
    t0 = time.perf_counter()
    [t.start() for t in threads]
    [t.join() for t in threads]
    return serial / (time.perf_counter() - t0)


def test_two_renderers_in_two_threads_run_in_parallel():
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core")
    scene = scene_for(0)
    scene.image = phong.Image(width=960, height=720)

    def run(r):
        buf = np.zeros((720, 960, 3), np.uint8)
        for _ in range(40):
            r.render_into(scene, color=buf)

    renderers = [phong.Renderer(threads=1), phong.Renderer(threads=1)]
    one, two = phong.Renderer(threads=1), phong.Renderer(threads=2)
    for r in renderers + [one, two]:
        run(r)  # warm: buffers sized, scene prepared

    def native():
        """What the machine's two processors give this work: the same frames on a 2-thread renderer (C++
        threads, no GIL involved) against a 1-thread one."""
        t0 = time.perf_counter()
        run(one)
        run(one)
        t1 = time.perf_counter()
        run(two)
        run(two)
        return (t1 - t0) / (time.perf_counter() - t1)

    # Held, the GIL would serialise the two renders: ~1.0x. Released, they run as fast as the processors let
    # this work run on two threads — which is not 2x everywhere (two hyperthreads of one core share its
    # vector units: 1.2-1.9x measured on one machine) — so the bar is the native gain measured beside ours,
    # in each round: at least half of it. A round whose native gain is below 1.2 says nothing (the
    # processors were not both free).
    rounds = []
    for _ in range(6):
        ours, control = speedup(run, renderers), native()
        rounds.append((ours, control))
        if control >= 1.2 and ours >= 1 + 0.5 * (control - 1):
            break
    print(f"two 1-thread renderers in two threads against serial, and the native 2-thread gain: "
          f"{[(round(a, 2), round(b, 2)) for a, b in rounds]}")
    useful = [(a, b) for a, b in rounds if b >= 1.2]
    if not useful:
        pytest.skip(f"two processors were never free: the native gain reached {max(b for _, b in rounds):.2f}x")
    assert any(a >= 1 + 0.5 * (b - 1) for a, b in useful), rounds


def test_loading_meshes_from_threads_while_rendering(tmp_path):
    v, f = quad((0, 0, 0), 1.0)
    obj, ply, stl = tmp_path / "q.obj", tmp_path / "q.ply", tmp_path / "q.stl"
    obj.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in v) + "".join(f"f {a+1} {b+1} {c+1}\n" for a, b, c in f))
    ply.write_text("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 2\nproperty list uchar int vertex_indices\nend_header\n" +
                   "".join(f"{x} {y} {z}\n" for x, y, z in v) + "".join(f"3 {a} {b} {c}\n" for a, b, c in f))
    stl.write_text("solid q\n" + "".join(
        "facet normal 0 0 1\nouter loop\n" + "".join(f"vertex {v[i][0]} {v[i][1]} {v[i][2]}\n" for i in tri) +
        "endloop\nendfacet\n" for tri in f) + "endsolid q\n")
    errors, stop = [], threading.Event()

    def render_loop():
        r = phong.Renderer(threads=1)
        s = scene_for(1)
        while not stop.is_set():
            r.render(s)

    def load_loop(path):
        try:
            for _ in range(30 if path.suffix != ".glb" else 5):
                assert phong.load(str(path)).objects[0].mesh.triangle_count == (2 if path.suffix != ".glb" else 12)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    # A glTF binary goes to Assimp, in a child process: from a threaded interpreter too.
    glb = pathlib.Path("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb")
    paths = [obj, ply, stl] + ([glb] if glb.exists() else [])
    renderers = [threading.Thread(target=render_loop) for _ in range(2)]
    loaders = [threading.Thread(target=load_loop, args=(p,)) for p in paths]
    [t.start() for t in renderers + loaders]
    for t in loaders:
        t.join(timeout=60)
        assert not t.is_alive(), "a mesh load hung"
    stop.set()
    [t.join() for t in renderers]
    assert not errors


def test_assimp_formats_are_imported_by_a_spawned_helper():
    glb = pathlib.Path("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb")
    if not glb.exists():
        pytest.skip(f"{glb} absent (Debian: assimp-testmodels)")
    assert phong.load(str(glb)).objects[0].mesh.triangle_count == 12
    # A helper that fails proves the helper is what runs (a forked child would have answered).
    try:
        phong._core._set_assimp_helper(["/bin/sh", "-c", "exit 3", "sh"])
        with pytest.raises(phong.Error, match="failed without an answer"):
            phong.load(str(glb))
    finally:
        import importlib
        importlib.reload(phong)  # sets the real helper again
    assert phong.load(str(glb)).objects[0].mesh.triangle_count == 12
