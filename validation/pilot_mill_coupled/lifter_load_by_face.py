#!/usr/bin/python3
"""What loads a lifter along its passage: the contact force on each face of every sensor lifter
(/sensors/lifter_<k>/contact_force_leading, _top, _trailing; docs/outputs.md) binned against
the lifter's angle beside its deflection, over every lifter's passages.

    lifter_load_by_face.py RESULT.h5 [--skip-revolutions N] [--bin DEG] [--partial]

Prints per bin (sensor convention: 0 deg at 9 o'clock, 90 at the bottom) the mean load
(-deflection, mm), the mean force on the lifter and on each face (N, per simulated slice) and
the leading face's and the top's shares of the faces' sum, then the same at the bin of the
largest mean load (the signature's largest peak). Samples from N revolutions after full speed
(default 1) on. Exit code 0, 2 on bad input (no file, no face forces, a run not finished
without --partial).
"""
import argparse
import sys

import h5py
import numpy as np

FACES = ("leading", "top", "trailing")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("result")
    parser.add_argument("--skip-revolutions", type=float, default=1.0)
    parser.add_argument("--bin", type=float, default=10.0)
    parser.add_argument("--partial", action="store_true")
    a = parser.parse_args()
    try:
        f = h5py.File(a.result, "r")
    except OSError as e:
        print("lifter_load_by_face.py: %s: %s" % (a.result, e), file=sys.stderr)
        return 2
    status = f["/case"].attrs.get("status", "")
    status = status.decode() if isinstance(status, bytes) else str(status)
    if status != "complete" and not a.partial:
        print("lifter_load_by_face.py: %s: the run's status is '%s' (--partial reads it)" %
              (a.result, status), file=sys.stderr)
        return 2
    lifters = sorted((g for g in f["/sensors"] if g.startswith("lifter_")),
                     key=lambda g: int(g[7:]))
    angle, load, total = [], [], []
    faces = {face: [] for face in FACES}
    for g in lifters:
        s = f["/sensors/" + g]
        if "contact_force_leading" not in s:
            print("lifter_load_by_face.py: %s: /sensors/%s has no face forces (a mesh that names "
                  "no faces, or an older Tumbler)" % (a.result, g), file=sys.stderr)
            return 2
        n = min(len(s["angle_deg"]), len(s["contact_force_leading"]))
        keep = s["revolution"][:n] >= a.skip_revolutions
        angle.append(s["angle_deg"][:n][keep])
        load.append(-1e3 * s["deflection"][:n][keep])
        total.append(s["contact_force"][:n][keep])
        for face in FACES:
            faces[face].append(s["contact_force_" + face][:n][keep])
    angle = np.concatenate(angle)
    if angle.size == 0:
        print("lifter_load_by_face.py: %s: no samples %g revolutions after full speed" %
              (a.result, a.skip_revolutions), file=sys.stderr)
        return 2
    load, total = np.concatenate(load), np.concatenate(total)
    faces = {face: np.concatenate(v) for face, v in faces.items()}
    edges = np.arange(0.0, 360.0 + a.bin / 2, a.bin)
    which = np.clip(np.digitize(angle, edges) - 1, 0, len(edges) - 2)
    print("%s: %d lifters, %d samples from %g revolutions after full speed on" %
          (a.result, len(lifters), angle.size, a.skip_revolutions))
    print("| angle [deg] | load [mm] | force [N] | leading [N] | top [N] | trailing [N] | "
          "leading share | top share |")
    print("|---|---|---|---|---|---|---|---|")
    rows = []
    for b in range(len(edges) - 1):
        m = which == b
        if not m.any():
            continue
        means = [faces[face][m].mean() for face in FACES]
        parts = sum(means)
        rows.append((0.5 * (edges[b] + edges[b + 1]), load[m].mean(), total[m].mean(), *means,
                     means[0] / parts if parts > 0 else float("nan"),
                     means[1] / parts if parts > 0 else float("nan")))
    for r in rows:
        print("| %.0f | %.3f | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f |" % r)
    peak = max(rows, key=lambda r: r[1])
    print("largest mean load %.3f mm at %.0f deg: force %.1f N, leading %.2f, top %.2f, "
          "trailing %.2f of the faces' sum" %
          (peak[1], peak[0], peak[2], peak[6], peak[7], 1 - peak[6] - peak[7]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
