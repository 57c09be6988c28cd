#!/usr/bin/env python3
"""Turns a simulated trial's log into a motion-capture-style recording (data/examples/recordings/).

Keeps what a tracker sees: the poses of the object and of hand 0's palm and pads, each body on its
own rate (the object at 100 Hz, the hand's links at 50 Hz), with Gaussian noise (0.15 mm, 0.05
degrees: a good tracker's); drops the contacts, the grippers and everything else. The phases'
start times are the log's. Writes RECORDING.json (ihmbench.recording/1) and the poses CSV beside it.

  scripts/recording-from-log.py LOG OUT_DIR NAME [--ycb data/ycb]
Only for making the example again; ihmbench itself needs no Python.
"""
import argparse, csv, gzip, json, math, os, random


def rotate(q, axis, angle):
    s = math.sin(angle / 2)
    r = [math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s]
    w1, x1, y1, z1 = r
    w2, x2, y2, z2 = q
    return [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]


def noisy(pose, rng):
    p = [x + rng.gauss(0, 0.00015) for x in pose["position"]]
    axis = [rng.gauss(0, 1) for _ in range(3)]
    n = math.sqrt(sum(a * a for a in axis))
    q = rotate(pose["orientation_wxyz"], [a / n for a in axis], math.radians(rng.gauss(0, 0.05)))
    return p, q


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("log")
    ap.add_argument("out_dir")
    ap.add_argument("name")
    ap.add_argument("--ycb", default="data/ycb")
    a = ap.parse_args()
    opener = gzip.open if a.log.endswith(".gz") else open
    with opener(a.log, "rt") as f:
        header = json.loads(f.readline())
        steps = [json.loads(line) for line in f]
    tracked = ["object", "hand0/palm", "hand0/finger_left", "hand0/finger_right"]
    bodies = []
    for b in header["bodies"]:
        if b["name"] not in tracked and "pose" not in b:
            continue  # untracked moving bodies (hand 1) are not in the recording
        b = dict(b)
        for part in b.get("shape", []):
            if "mesh" in part:  # the shipped YCB mesh, relative to the recording
                obj = os.path.basename(os.path.dirname(part["mesh"]))
                part["mesh"] = os.path.relpath(os.path.join(a.ycb, obj, "textured.obj"), a.out_dir)
        bodies.append(b)
    phases = {}
    for s in steps:
        phases.setdefault(s["phase"], s["t"])
    phases["end"] = steps[-1]["t"] + header["dt_s"]
    rng = random.Random(1)
    rows = []
    for i, s in enumerate(steps):
        for name in tracked:
            # The hand's links every other step and at the last (the tracker's end).
            if name not in s["poses"] or (name != "object" and i % 2 and i + 1 < len(steps)):
                continue
            t = s["t"]
            p, q = noisy(s["poses"][name], rng)
            rows.append([f"{t:.4f}", name] + [f"{x:.6f}" for x in p] + [f"{x:.6f}" for x in q])
    rows.sort(key=lambda r: (float(r[0]), r[1]))
    poses = a.name + ".poses.csv"
    with open(os.path.join(a.out_dir, poses), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["t_s", "body", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"])
        w.writerows(rows)
    recording = {"format": "ihmbench.recording/1", "task": header["task"], "engine": "mocap",
                 "poses": poses, "rate_hz": 100, "phases": {k: round(v, 4) for k, v in phases.items()},
                 "bodies": bodies}
    with open(os.path.join(a.out_dir, a.name + ".json"), "w") as f:
        json.dump(recording, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
