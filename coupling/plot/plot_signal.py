#!/usr/bin/python3
"""Plot sensor records of `tumbler signal` and the overlay of `tumbler compare`.

Usage:
    /usr/bin/python3 plot_signal.py --out DIR RECORD.csv [RECORD.csv ...]
    /usr/bin/python3 plot_signal.py --out DIR --overlay OVERLAY.csv

A record (docs/signals.md: `# key: value` header lines, then the columns time_s, revolution,
shell_angle_deg, value) becomes DIR/<record name>.png: above, the value against the sensor's
angle (sensor_angle_deg + shell_angle_deg, 0 at 9 o'clock, growing with the rotation, 90 at the
bottom), one thin line per complete passage of the sensor at full speed and their mean; below, the value against time over the whole record. An overlay (sensor_angle_deg,
simulated_mean, simulated_spread, measured) becomes DIR/overlay.png: the simulated mean with
its spread band over passages and the measured record aligned and calibrated onto it.
Prints each file written; exit code 2 for a file it cannot read.
"""

import os
import sys

sys.dont_write_bytecode = True

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PROG = "plot_signal.py"


def fail(message):
    sys.stderr.write("%s: %s\n" % (PROG, message))
    sys.exit(2)


def read(path):
    """The header (dict) and columns (dict of arrays) of a CSV with `#` header lines."""
    header, names, rows = {}, None, []
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if not line:
                    continue
                if line.startswith("#"):
                    key, sep, value = line[1:].partition(":")
                    if sep and names is None:
                        key = key.strip()
                        header[key] = (header[key] + "\n" if key in header else "") + value.strip()
                    continue
                if names is None:
                    names = [n.strip() for n in line.split(",")]
                    continue
                rows.append([float(x) for x in line.split(",")])
    except (OSError, ValueError) as e:
        fail("%s: %s" % (path, e))
    if names is None or not rows:
        fail("%s: no columns or no rows" % path)
    data = np.array(rows)
    return header, {n: data[:, i] for i, n in enumerate(names)}


def plot_record(path, out):
    header, c = read(path)
    for need in ("time_s", "revolution", "shell_angle_deg", "value"):
        if need not in c:
            fail("%s: no '%s' column" % (path, need))
    at_zero = float(header.get("sensor_angle_deg", "0"))
    unwrapped = at_zero + 360.0 * c["revolution"] + c["shell_angle_deg"]
    turn = np.floor(unwrapped / 360.0)
    angle = unwrapped - 360.0 * turn
    full_speed = float(header.get("full_speed_time_s", "0"))
    units = header.get("units", "")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7.5))
    # Every complete passage at full speed: not the one in which full speed began, nor the last.
    steady_turns = np.unique(turn[c["time_s"] >= full_speed])[1:-1]
    grid = np.arange(0.5, 360.0, 1.0)
    profiles = []
    for t in steady_turns:
        m = turn == t
        top.plot(angle[m], c["value"][m], color="0.75", lw=0.6)
        profiles.append(np.interp(grid, angle[m], c["value"][m]))
    if profiles:
        top.plot(grid, np.mean(profiles, axis=0), color="C0", lw=1.8,
                 label="mean of %d passage%s" % (len(profiles), "" if len(profiles) == 1 else "s"))
        top.legend(loc="best", fontsize=8)
    top.set_xlim(0, 360)
    top.set_xticks(range(0, 361, 30))
    top.set_xlabel("sensor angle [deg] (0 at 9 o'clock, 90 at the bottom)")
    top.set_ylabel("%s [%s]" % (header.get("quantity", "value"), units))
    top.set_title("%s, %.1f rpm, D = %.3g m" % (header.get("sensor", os.path.basename(path)),
                                                float(header.get("speed_rpm", "nan")),
                                                float(header.get("mill_diameter_m", "nan"))),
                  fontsize=10)
    top.grid(alpha=0.3)
    bottom.plot(c["time_s"], c["value"], lw=0.5)
    bottom.axvline(full_speed, color="k", ls=":", lw=0.8)
    bottom.set_xlabel("time [s] (dotted: full speed)")
    bottom.set_ylabel("[%s]" % units)
    bottom.grid(alpha=0.3)
    note = "; ".join("%s: %s" % (k, header[k].splitlines()[0])
                     for k in ("sample_rate_Hz", "anti_alias", "noise_rms", "adc") if k in header)
    fig.text(0.01, 0.005, note, fontsize=6.5, color="0.4")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    name = os.path.join(out, os.path.splitext(os.path.basename(path))[0] + ".png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    print(name)


def plot_overlay(path, out):
    header, c = read(path)
    a = c["sensor_angle_deg"]
    fig, ax = plt.subplots(figsize=(9, 4.8))
    s, sd = c["simulated_mean"], c["simulated_spread"]
    ax.fill_between(a, s - sd, s + sd, color="C0", alpha=0.2, lw=0, label="simulated spread")
    ax.plot(a, s, color="C0", lw=1.6, label="simulated: %s" % header.get("simulated", ""))
    ax.plot(a, c["measured"], color="C3", lw=1.2,
            label="measured (aligned, calibrated): %s" % os.path.basename(header.get("measured", "")))
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 30))
    ax.set_xlabel("sensor angle [deg] (0 at 9 o'clock, 90 at the bottom)")
    ax.set_ylabel("[%s]" % header.get("units", ""))
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    name = os.path.join(out, "overlay.png")
    fig.savefig(name, dpi=120)
    plt.close(fig)
    print(name)


def main(argv):
    out, overlay, records = ".", None, []
    i = 0
    while i < len(argv):
        if argv[i] == "--out" and i + 1 < len(argv):
            out = argv[i + 1]
            i += 2
        elif argv[i] == "--overlay" and i + 1 < len(argv):
            overlay = argv[i + 1]
            i += 2
        else:
            records.append(argv[i])
            i += 1
    if overlay is None and not records:
        fail("nothing to plot (usage: see the docstring)")
    os.makedirs(out, exist_ok=True)
    if overlay is not None:
        plot_overlay(overlay, out)
    for r in records:
        plot_record(r, out)


if __name__ == "__main__":
    main(sys.argv[1:])
