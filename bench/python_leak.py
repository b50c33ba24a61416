"""The Python module's long-run check (issue 17): N renders of a 256×256 bunny in one process; the resident
set at render 100 and at the end. make test runs a shorter version (python/tests/test_leaks.py).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_leak.py BUNNY.obj [renders]
"""
import sys
import time

import phong


def rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS")


def main():
    mesh = sys.argv[1]
    renders = int(sys.argv[2]) if len(sys.argv) > 2 else 10_000
    scene = phong.load(mesh)
    scene.image.width = scene.image.height = 256
    renderer = phong.Renderer()
    at100 = None
    t0 = time.perf_counter()
    for i in range(1, renders + 1):
        # Every 10th frame also the AOVs, every 100th from a new Renderer: each path's allocations.
        aovs = ("color", "depth", "object_id", "triangle_id", "normal") if i % 10 == 0 else ("color",)
        (phong.Renderer() if i % 100 == 0 else renderer).render(scene, aovs=aovs)
        if i == 100:
            at100 = rss_mib()
        if i % 2000 == 0:
            print(f"render {i}: RSS {rss_mib():.1f} MiB", flush=True)
    end = rss_mib()
    print(f"{renders} renders in {time.perf_counter() - t0:.1f} s: RSS {at100:.1f} MiB at render 100, "
          f"{end:.1f} MiB at the end, growth {end - at100:+.2f} MiB")


if __name__ == "__main__":
    main()
