"""liner_stress.png: the largest von Mises stress over the liner against time, its maximum per
revolution, and the von Mises, pressure and strain histories of the points."""

import re

import matplotlib.pyplot as plt
import numpy as np

from .common import (colour_cycle, is_group, optional_values, revolution_times, same_length, save_figure,
                     values)

POINT_SERIES = (("von_mises", "MPa"), ("pressure", "MPa"), ("strain", "1"))
POINT_ROWS = (("von_mises", "von Mises at the points\n[MPa]"), ("pressure", "pressure at the points\n[MPa]"),
              ("strain", "strain at the points\n[-]"))


def read_points(h5, n):
    """[(i, position, {series: values or None})] of /liner_stress/points/point_<i>, sorted by i."""
    points = []
    if not is_group(h5, "liner_stress/points"):
        return points
    for name in h5["liner_stress/points"].keys():
        m = re.fullmatch(r"point_(\d+)", name)
        if not m:
            continue
        base = "liner_stress/points/" + name
        series = {}
        for key, unit in POINT_SERIES:
            series[key] = optional_values(h5, base + "/" + key, unit)
        same_length(h5, [(base + "/" + k, v) for k, v in series.items()], n, "/liner_stress/time")
        pos = h5[base].attrs.get("position")
        pos = np.asarray(pos, dtype=float).reshape(-1) if pos is not None else np.zeros(0)
        points.append((int(m.group(1)), pos, series))
    points.sort(key=lambda item: item[0])
    return points


def revolution_edges(h5, t, count):
    """Time edges of the completed revolutions: from /time_series, else spread evenly over t."""
    edges = None
    if "time_series/time" in h5 and "time_series/revolutions" in h5:
        ts_t = values(h5, "time_series/time", "s")
        ts_r = values(h5, "time_series/revolutions", "1")
        m = min(len(ts_t), len(ts_r))
        if m > 1:
            edges = revolution_times(ts_t[:m], ts_r[:m], count)
    if edges is None and len(t) > 1:
        edges = np.linspace(t[0], t[-1], count + 1)
    return edges


def draw_largest(ax, h5, t, vm, rev_max):
    """The largest von Mises stress over the liner and the maximum of each revolution."""
    ax.plot(t, vm, lw=0.7, color="tab:red", alpha=0.7, label="largest cell von Mises stress")
    if rev_max is not None and len(rev_max):
        edges = revolution_edges(h5, t, len(rev_max))
        if edges is not None:
            ax.stairs(rev_max, edges, color="black", lw=1.8, baseline=None, label="maximum of each revolution")
            if len(rev_max) <= 15:
                for x, y in zip(0.5 * (edges[:-1] + edges[1:]), rev_max):
                    ax.annotate("%.3g" % y, (x, y), textcoords="offset points", xytext=(0, 5), ha="center",
                                fontsize=8)
    finite_vm = vm[np.isfinite(vm)]
    if finite_vm.size:
        i = int(np.nanargmax(vm))
        ax.set_title("Liner stress: largest von Mises %.3g MPa at t = %.3g s" % (vm[i], t[i]))
    else:
        ax.set_title("Liner stress")
    ax.set_ylim(bottom=0)


def draw_point_series(ax, t, points, key):
    colours = colour_cycle()
    for j, (i, pos, series) in enumerate(points):
        if series[key] is None:
            continue
        where = "(%s) m" % ", ".join("%.3g" % c for c in pos) if len(pos) else ""
        ax.plot(t, series[key], lw=0.9, color=colours[j % len(colours)],
                label="point %d %s" % (i, where))
    if key == "pressure":
        ax.axhline(0.0, color="0.3", lw=0.6)


def plot_liner_stress(h5, path, out_dir):
    t = values(h5, "liner_stress/time", "s")
    n = len(t)
    vm = values(h5, "liner_stress/max_von_mises", "MPa")
    rev_max = optional_values(h5, "liner_stress/revolution_max_von_mises", "MPa")
    same_length(h5, [("liner_stress/max_von_mises", vm)], n, "/liner_stress/time")
    points = read_points(h5, n)
    rows = [("von Mises, largest over the liner\n[MPa]", None)]
    for key, label in POINT_ROWS:
        if any(pt[2][key] is not None for pt in points):
            rows.append((label, key))

    fig, axes = plt.subplots(len(rows), 1, figsize=(12, 3.0 * len(rows) + 1.0), sharex=True)
    axes = np.atleast_1d(axes)
    draw_largest(axes[0], h5, t, vm, rev_max)
    for ax, (label, key) in zip(axes, rows):
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, alpha=0.3)
        if key is not None:
            draw_point_series(ax, t, points, key)
    for j, ax in enumerate(axes):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="lower right" if j == 0 else "upper right", fontsize=8, framealpha=0.85)
    axes[-1].set_xlabel("time [s]")
    return save_figure(fig, h5, path, out_dir, "liner_stress.png")
