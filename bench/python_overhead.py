"""The Python module's overhead (issue 17): a 512×512 bunny frame from Python against the same frame from
the C++ API (the CLI's `render --benchmark`, a loop over Renderer::render), in alternating rounds so both
see the same machine load; per round the median and the best frame.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py build/phong BUNNY.obj [rounds] [frames] [threads]

threads: the tiled renderer's threads in both (0, the default: one per core; 1 is steadier on a busy machine).
"""
import json
import statistics
import subprocess
import sys
import time

import numpy as np

import phong


def python_frames(renderer, scene, frames, into):
    buf = np.zeros((scene.image.height, scene.image.width, 3), np.uint8)
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        if into:
            renderer.render_into(scene, color=buf)
        else:
            renderer.render(scene)
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times), min(times)


def main():
    cli, mesh = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    frames = int(sys.argv[4]) if len(sys.argv) > 4 else 100
    threads = int(sys.argv[5]) if len(sys.argv) > 5 else 0
    scene = phong.load(mesh)
    scene.image.width = scene.image.height = 512
    renderer = phong.Renderer(threads=threads)
    renderer.render(scene)  # prepared and sized
    rows = {"cpp": [], "render_into": [], "render": []}
    for _ in range(rounds):
        command = [cli, "render", mesh, "--width", "512", "--height", "512", "--benchmark", str(frames)]
        out = subprocess.run(command + (["--threads", str(threads)] if threads else []),
                             check=True, capture_output=True, text=True).stdout
        j = json.loads(out)
        rows["cpp"].append((j["median_ms"], j["min_ms"]))
        rows["render_into"].append(python_frames(renderer, scene, frames, True))
        rows["render"].append(python_frames(renderer, scene, frames, False))
    print(f"512x512 bunny, {rounds} rounds x {frames} frames, threads {threads or 'one per core'}, "
          f"simd {renderer.stats['simd']}")
    best = {k: min(m for m, _ in v) for k, v in rows.items()}
    fastest = {k: min(b for _, b in v) for k, v in rows.items()}
    for k in rows:
        print(f"  {k:12s} best-round median {best[k]:7.3f} ms  fastest frame {fastest[k]:7.3f} ms  "
              f"ratio to C++ (medians) {best[k] / best['cpp']:.3f}  (fastest) {fastest[k] / fastest['cpp']:.3f}")


if __name__ == "__main__":
    main()
