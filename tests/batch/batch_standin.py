#!/usr/bin/python3
"""batch_standin.py batch JOBS.jsonl -o OUT [--shard I/N] [--shards N] [--resume] [--threads T] [--progress P]

A stand-in for `phong batch` that keeps only its output contract (issue 20), so that the cluster harness
(slurm_cluster_test.sh) can be developed and proved without the renderer:
  - the shard: --shard I/N, else SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT, else JOB_COMPLETION_INDEX with
    --shards N, else 0 of 1;
  - the (job, view) pairs in job-file order, shard I taking the contiguous run [I*T/N, (I+1)*T/N);
  - OUT/<id>/<view:04d>.png with content that depends only on (job, view), OUT/<id>/cameras.json from every
    shard that touches the job (the same bytes from each), OUT/manifest/<I>-of-<N>.jsonl with one line per view
    (id, view, files and their SHA-256, ms), every file written atomically (a temporary name, then rename).
The PNGs are not images. STANDIN_CORRUPT_SHARD=I makes shard I write one wrong file: the harness must then fail.
"""
import argparse
import hashlib
import json
import os
import sys
import time


def write_atomically(path, data):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def shard_of(args):
    if args.shard:
        i, n = args.shard.split("/")
        return int(i), int(n)
    env = os.environ
    if "SLURM_ARRAY_TASK_ID" in env:
        return int(env["SLURM_ARRAY_TASK_ID"]), int(env["SLURM_ARRAY_TASK_COUNT"])
    if "JOB_COMPLETION_INDEX" in env and args.shards:
        return int(env["JOB_COMPLETION_INDEX"]), args.shards
    return 0, 1


def main():
    p = argparse.ArgumentParser()
    p.add_argument("command", choices=["batch"])
    p.add_argument("jobs")
    p.add_argument("-o", dest="out", required=True)
    p.add_argument("--shard")
    p.add_argument("--shards", type=int)
    p.add_argument("--resume", action="store_true")
    p.add_argument("--threads", type=int)
    p.add_argument("--progress", default="auto")
    args = p.parse_args()
    index, count = shard_of(args)
    if not 0 <= index < count:
        sys.exit(f"batch: shard {index} of {count} does not exist")

    base = os.path.dirname(os.path.abspath(args.jobs))
    jobs = [json.loads(line) for line in open(args.jobs) if line.strip()]
    pairs = []
    for job in jobs:
        scene = open(os.path.join(base, job["scene"]), "rb").read()
        views = job["orbit"]["count"] if "orbit" in job else len(job["views"])
        pairs += [(job, scene, v, views) for v in range(views)]
    mine = pairs[index * len(pairs) // count:(index + 1) * len(pairs) // count]

    os.makedirs(os.path.join(args.out, "manifest"), exist_ok=True)
    lines = []
    corrupt = os.environ.get("STANDIN_CORRUPT_SHARD") == str(index)
    for job, scene, view, views in mine:
        folder = os.path.join(args.out, job["id"])
        os.makedirs(folder, exist_ok=True)
        cameras = json.dumps([{"view": v, "width": 64, "height": 48} for v in range(views)]).encode()
        write_atomically(os.path.join(folder, "cameras.json"), cameras)
        files = {}
        aov_files = {"depth": "depth.pfm", "normal": "normal.pfm", "object_id": "object_id.png"}
        names = ["png"] + [aov_files[a] for a in job.get("aovs", []) if a != "color"]
        for ext in names:
            name = f"{view:04d}.{ext}"
            data = hashlib.sha256(scene + f"{job['id']}/{view}/{ext}".encode()).digest() * 4
            if corrupt:
                data, corrupt = data[:-1] + b"!", False
            write_atomically(os.path.join(folder, name), data)
            files[name] = hashlib.sha256(data).hexdigest()
        lines.append(json.dumps({"id": job["id"], "view": view, "files": files, "ms": time.monotonic_ns() % 97}))
    manifest = os.path.join(args.out, "manifest", f"{index}-of-{count}.jsonl")
    write_atomically(manifest, "".join(line + "\n" for line in lines).encode())
    print(f"batch: shard {index} of {count}: {len(mine)} views, 0 failed", file=sys.stderr)


if __name__ == "__main__":
    main()
