"""No growth: the resident set stays flat over many renders (the 10,000-render run is bench/python_leak.py)."""
import gc

import numpy as np

import phong
from test_threads import scene_for


def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def test_rss_does_not_grow_over_renders():
    r = phong.Renderer(threads=1)
    scenes = [scene_for(i) for i in range(4)]
    for i in range(100):  # warm: every buffer sized, numpy's allocator settled
        r.render(scenes[i % 4], aovs=("color", "depth", "object_id"))
    gc.collect()
    before = rss_kib()
    for i in range(1500):
        out = r.render(scenes[i % 4], aovs=("color", "depth", "object_id") if i % 10 == 0 else ("color",))
        assert out["color"].shape == (72, 96, 3)
        # A new scene object each time too: conversion must not keep anything alive.
        if i % 50 == 0:
            r.render(scene_for(i % 7))
    gc.collect()
    grown = rss_kib() - before
    print(f"RSS growth over 1500 renders: {grown} KiB")
    assert grown <= 5 * 1024  # the bound for 100 → 10,000 renders
