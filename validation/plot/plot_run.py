#!/usr/bin/python3
"""Plot the HDF5 result file of a Tumbler run.

Usage:
    /usr/bin/python3 plot_run.py RESULT.h5 [--out DIR]

Writes into DIR (default: the folder of RESULT.h5) and prints the path of
each file written:

    power.png         drive power [kW, full mill length] against time, with the
                      mean of each completed revolution and the mean net power
    spectra.png       collision energy spectra (normal and shear): collisions
                      per bin and share of the energy per bin, per pair type
    charge_field.png  time-averaged solid fraction over the mill cross-section
                      (only when the file has /charge_field)

Exit code 2 (with a message on stderr) when the file or a required group
(/time_series, /power, /spectra) is missing or unreadable.

HDF5 layout written by the Tumbler run:

    /case/parameters            string: the case file text
    /case                       attrs: tumbler_version, backend, precision, device (strings)
    /time_series/time           [s]
    /time_series/revolutions    [-] (shell angle / 2 pi)
    /time_series/torque         [N m] torque of the charge on the shell about the axis
                                (negative: resists rotation)
    /time_series/power          [W] drive power for the simulated length = -torque * omega
    /time_series/power_full_length [W] scaled to the mill's full length
    /power/revolution_mean      [W] full-length mean power of each completed revolution
    /power                      attrs: mean_net_power_W (full length, from the 2nd
                                revolution on or all if fewer), slice_length_m, full_length_m
    /spectra/bin_edges          [J] (bins+1 edges, log-spaced)
    /spectra/<pair>/normal_count, normal_energy, shear_count, shear_energy
                                (per bin; <pair> like "ball-ball", "ball-liner")
    /spectra/<pair>             attrs: useful_share (fraction of normal energy in
                                collisions above the threshold), useful_count,
                                total_normal_energy_J, total_shear_energy_J
    /spectra                    attrs: useful_threshold_J
    /charge_field/radius_edges [m], /charge_field/angle_edges_deg [deg, sensor convention],
    /charge_field/solid_fraction (matrix n_radius x n_angle),
    /charge_field/velocity_radial, /charge_field/velocity_tangential [m/s]
    /charge_field               attrs: toe_angle_deg, shoulder_angle_deg, samples

Conventions used in the plots:
  * Revolution i (i = 1, 2, ...) spans revolutions [r0 + i - 1, r0 + i] of
    /time_series/revolutions, r0 being its first sample; its time interval
    is found by interpolation.
  * Sensor angle: 0 deg at 9 o'clock, growing with the rotation; the mill
    turns counterclockwise as drawn, so 90 deg is 6 o'clock. A sensor angle
    theta is drawn at the mathematical angle 180 deg + theta.
"""

import argparse
import math
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # pragma: no cover - depends on the interpreter
    sys.stderr.write("plot_run.py: h5py is not available; run with /usr/bin/python3\n")
    sys.exit(2)


class InputError(Exception):
    """The result file or a required part of it is missing (exit code 2)."""


# --------------------------------------------------------------------------
# Reading


def text(value):
    """A string from an HDF5 string attribute or dataset value."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def need(h5, name):
    if name not in h5:
        raise InputError("%s: required '/%s' is missing" % (h5.file.filename, name.lstrip("/")))
    return h5[name]


def array(h5, name):
    return np.asarray(need(h5, name)[()], dtype=float)


def attr(obj, name, default=None):
    if name in obj.attrs:
        value = obj.attrs[name]
        if isinstance(value, (bytes, str)):
            return text(value)
        value = np.asarray(value)
        return float(value.reshape(-1)[0]) if value.size else default
    return default


def case_label(h5):
    if "case" not in h5:
        return ""  # no /case: say nothing about the build
    case = h5["case"]
    parts = []
    for key in ("backend", "precision", "device"):
        value = attr(case, key)
        if value:
            parts.append(str(value))
    version = attr(case, "tumbler_version")
    label = "Tumbler %s" % version if version else "Tumbler"
    return label + (" (" + ", ".join(parts) + ")" if parts else "")


def footer(fig, h5, path):
    label = case_label(h5)
    fig.text(0.005, 0.005, os.path.basename(path) + ("  |  " + label if label else ""),
             fontsize=7, color="0.4", ha="left", va="bottom")


# --------------------------------------------------------------------------
# Power


def revolution_times(time, rev, count):
    """Start and end times of completed revolutions 1..count."""
    r0 = rev[0]
    marks = r0 + np.arange(count + 1)
    if len(rev) > 1 and np.all(np.diff(rev) >= 0):
        return np.interp(marks, rev, time)
    # Not monotonic (should not happen): spread evenly over the run.
    return np.linspace(time[0], time[-1], count + 1)


def plot_power(h5, path, out_dir):
    ts = need(h5, "time_series")
    pw = need(h5, "power")
    time = array(h5, "time_series/time")
    if "power_full_length" in ts:
        power = array(h5, "time_series/power_full_length")
        scaled = True
    else:
        power = array(h5, "time_series/power")
        scaled = False
    rev = array(h5, "time_series/revolutions") if "revolutions" in ts else None
    rev_mean = array(h5, "power/revolution_mean") if "revolution_mean" in pw else np.zeros(0)
    mean_w = attr(pw, "mean_net_power_W")
    slice_len = attr(pw, "slice_length_m")
    full_len = attr(pw, "full_length_m")

    n = min(len(time), len(power))
    time, power = time[:n], power[:n]
    if rev is not None:
        rev = rev[:n]
    kw = power / 1000.0

    fig, ax = plt.subplots(figsize=(11, 5.5))
    ax.plot(time, kw, lw=0.6, color="tab:blue", alpha=0.55,
            label="instantaneous" + (" (full length)" if scaled else " (simulated slice)"))

    if len(rev_mean) and rev is not None and n > 1:
        edges = revolution_times(time, rev, len(rev_mean))
        means_kw = rev_mean / 1000.0
        ax.stairs(means_kw, edges, color="tab:red", lw=2.2, baseline=None,
                  label="mean of each revolution")
        mids = 0.5 * (edges[:-1] + edges[1:])
        ax.plot(mids, means_kw, "o", color="tab:red", ms=5)
        if len(rev_mean) <= 15:
            for x, y in zip(mids, means_kw):
                ax.annotate("%.3g" % y, (x, y), textcoords="offset points", xytext=(0, 7),
                            ha="center", fontsize=8, color="tab:red")
        if len(rev_mean) >= 2:
            ax.axvspan(edges[0], edges[1], color="0.88", lw=0, zorder=0,
                       label="1st revolution (not in the mean)")
    if mean_w is not None and math.isfinite(mean_w):
        ax.axhline(mean_w / 1000.0, color="black", ls="--", lw=1.2,
                   label="mean net power %.4g kW" % (mean_w / 1000.0))

    # Keep the means readable when the instantaneous power has large spikes.
    finite = kw[np.isfinite(kw)]
    if finite.size > 20:
        lo, hi = np.percentile(finite, [0.5, 99.5])
        span = max(hi - lo, 1e-12)
        lo_all, hi_all = finite.min(), finite.max()
        if hi_all - lo_all > 1.6 * span:
            ax.set_ylim(lo - 0.15 * span, hi + 0.25 * span)
            ax.text(0.995, 0.01, "y axis clipped to the 0.5-99.5 %% range of the samples "
                    "(min %.3g, max %.3g kW)" % (lo_all, hi_all),
                    transform=ax.transAxes, ha="right", va="bottom", fontsize=7, color="0.35")

    ax.set_xlabel("time [s]")
    ax.set_ylabel("power draw [kW]" + (" (full mill length)" if scaled else " (simulated slice)"))
    ax.grid(True, alpha=0.3)

    if rev is not None and n > 1 and np.all(np.diff(rev) > 0) and np.all(np.diff(time) > 0):
        sec = ax.secondary_xaxis("top", functions=(lambda t: np.interp(t, time, rev),
                                                   lambda r: np.interp(r, rev, time)))
        sec.set_xlabel("revolutions")
    elif rev is not None and n > 0:
        ax.text(0.005, 0.99, "%.2f revolutions in %.3g s" % (rev[-1] - rev[0], time[-1] - time[0]),
                transform=ax.transAxes, ha="left", va="top", fontsize=8)

    if mean_w is not None and math.isfinite(mean_w):
        title = "Mean net power draw: %.4g kW" % (mean_w / 1000.0)
        if full_len:
            title += " (full length %.3g m" % full_len
            if slice_len:
                title += ", simulated %.3g m" % slice_len
            title += ")"
    else:
        title = "Power draw"
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, "power.png")
    fig.savefig(target, dpi=130)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------
# Collision spectra


def plot_spectra(h5, path, out_dir):
    sp = need(h5, "spectra")
    edges = array(h5, "spectra/bin_edges")
    if edges.ndim != 1 or len(edges) < 2:
        raise InputError("%s: /spectra/bin_edges needs at least 2 edges" % path)
    nbins = len(edges) - 1
    centres = np.sqrt(np.clip(edges[:-1], 1e-300, None) * np.clip(edges[1:], 1e-300, None))
    threshold = attr(sp, "useful_threshold_J")
    pairs = sorted(k for k in sp.keys() if isinstance(sp[k], h5py.Group))

    fig, axes = plt.subplots(1, 2, figsize=(14, 7.0))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for col, (component, ax) in enumerate(zip(("normal", "shear"), axes)):
        share_ax = ax.twinx()
        handles = []
        any_counts = False
        max_count = 0.0
        for i, pair in enumerate(pairs):
            g = sp[pair]
            colour = colours[i % len(colours)]

            def get(name):
                if name in g:
                    v = np.asarray(g[name][()], dtype=float).reshape(-1)
                    if len(v) == nbins:
                        return v
                return np.zeros(nbins)

            count = get(component + "_count")
            energy = get(component + "_energy")
            total_e = attr(g, "total_%s_energy_J" % component)
            if total_e is None:
                total_e = float(energy.sum())
            n_total = float(count.sum())
            e_sum = float(energy.sum())
            share = 100.0 * energy / e_sum if e_sum > 0 else np.zeros(nbins)

            if n_total > 0:
                any_counts = True
                max_count = max(max_count, float(count.max()))
                c = np.where(count > 0, count, np.nan)
                line, = ax.plot(centres, c, "o-", color=colour, ms=3.5, lw=1.5)
                share_ax.plot(centres, np.where(share > 0, share, np.nan), "--", color=colour, lw=1.3)
                label = "%s: %.3g collisions, %.3g J" % (pair, n_total, total_e)
                if component == "normal":
                    useful = attr(g, "useful_share")
                    if useful is not None:
                        label += ", useful %.1f %%" % (100.0 * useful)
            else:
                line, = ax.plot([], [], "o-", color=colour, ms=3.5, lw=1.5)
                label = "%s: no collisions" % pair
            line.set_label(label)
            handles.append(line)

        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(edges[0], edges[-1])
        if any_counts:
            ax.set_ylim(top=max_count * 3.0)
        else:
            ax.set_ylim(0.5, 10)
            ax.text(0.5, 0.5, "no %s collisions recorded" % component, transform=ax.transAxes,
                    ha="center", va="center", color="0.4")
        share_ax.set_ylim(bottom=0)
        if threshold is not None and threshold > 0 and component == "normal":
            vl = ax.axvline(threshold, color="black", ls=":", lw=1.4,
                            label="useful-impact threshold %.3g J" % threshold)
            handles.append(vl)
        elif threshold is not None and threshold > 0:
            ax.axvline(threshold, color="0.5", ls=":", lw=1.0)
        ax.set_xlabel("%s collision energy per collision [J]" % component)
        ax.set_ylabel("collisions per bin (solid, markers)")
        share_ax.set_ylabel("share of the pair's %s energy per bin [%%] (dashed)" % component)
        ax.grid(True, which="major", alpha=0.3)
        ax.set_title("%s energy spectrum" % component.capitalize())
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=1,
                  fontsize=8.5, frameon=False)

    title = "Collision energy spectra"
    if threshold is not None:
        title += " (useful impacts: normal energy above %.3g J)" % threshold
    fig.suptitle(title)
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, "spectra.png")
    fig.savefig(target, dpi=130)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------
# Charge field


def plot_charge_field(h5, path, out_dir):
    cf = h5["charge_field"]
    r_edges = array(h5, "charge_field/radius_edges")
    a_edges = array(h5, "charge_field/angle_edges_deg")
    sf = np.asarray(need(h5, "charge_field/solid_fraction")[()], dtype=float)
    if sf.shape != (len(r_edges) - 1, len(a_edges) - 1):
        raise InputError("%s: /charge_field/solid_fraction has shape %s, expected %d x %d"
                         % (path, sf.shape, len(r_edges) - 1, len(a_edges) - 1))
    toe = attr(cf, "toe_angle_deg")
    shoulder = attr(cf, "shoulder_angle_deg")
    samples = attr(cf, "samples")

    fig = plt.figure(figsize=(8.5, 8.6))
    ax = fig.add_subplot(111, projection="polar")
    # Sensor convention drawn directly: 0 deg at 9 o'clock (west), angles
    # growing counterclockwise with the mill's rotation, i.e. a sensor angle
    # theta lies at the mathematical angle 180 deg + theta; 90 deg is at the
    # bottom (6 o'clock).
    ax.set_theta_zero_location("W")
    ax.set_theta_direction(1)
    theta, radius = np.meshgrid(np.radians(a_edges), r_edges)
    mesh = ax.pcolormesh(theta, radius, np.ma.masked_invalid(sf), cmap="viridis",
                         vmin=0.0, vmax=max(0.65, float(np.nanmax(sf)) if np.isfinite(sf).any() else 0.65),
                         shading="flat")
    ax.set_ylim(0, r_edges[-1])
    ax.set_thetagrids(np.arange(0, 360, 30), ["%d°" % d for d in range(0, 360, 30)])
    ax.tick_params(axis="y", labelsize=7, colors="white")
    ax.grid(True, alpha=0.35)

    r_max = r_edges[-1]
    for angle, name, colour in ((toe, "toe", "tab:red"), (shoulder, "shoulder", "tab:orange")):
        if angle is None or not math.isfinite(angle):
            continue
        t = math.radians(angle)
        ax.plot([t, t], [0, r_max * 1.02], color=colour, lw=2.2, ls="--")
        ax.annotate("%s %.0f°" % (name, angle), xy=(t, r_max * 1.02), xytext=(t, r_max * 1.17),
                    ha="center", va="center", color=colour, fontsize=11, fontweight="bold",
                    annotation_clip=False,
                    arrowprops=dict(arrowstyle="-", color=colour, lw=1))

    # Rotation arrow just outside the shell around 12 o'clock (sensor 270 deg):
    # counterclockwise, from 1 o'clock towards 11 o'clock (growing sensor angle).
    arc = np.radians(np.linspace(245, 295, 30))
    ax.plot(arc, np.full_like(arc, r_max * 1.1), color="black", lw=1.5, clip_on=False)
    ax.annotate("", xy=(arc[-1], r_max * 1.1), xytext=(arc[-3], r_max * 1.1),
                arrowprops=dict(arrowstyle="-|>", color="black", lw=1.5), annotation_clip=False)
    ax.text(math.radians(305), r_max * 1.2, "rotation", ha="center", va="center", fontsize=9)

    cbar = fig.colorbar(mesh, ax=ax, shrink=0.7, pad=0.1)
    cbar.set_label("time-averaged solid fraction [-]")
    title = "Charge cross-section: time-averaged solid fraction"
    if samples is not None:
        title += "\n(%d samples)" % int(round(samples))
    ax.set_title(title, pad=48)
    fig.text(0.5, 0.045,
             "Angles in the sensor convention: 0° at 9 o'clock, growing with the rotation; "
             "the mill turns counterclockwise as drawn\n(90° = 6 o'clock, 180° = 3 o'clock). "
             "Radius [m] from the mill axis; view along the axis.",
             ha="center", va="bottom", fontsize=8.5, color="0.25")
    footer(fig, h5, path)
    target = os.path.join(out_dir, "charge_field.png")
    fig.savefig(target, dpi=130, bbox_inches="tight", pad_inches=0.25)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------


def main(argv=None):
    parser = argparse.ArgumentParser(description="Plot the HDF5 result file of a Tumbler run.")
    parser.add_argument("result", help="the run's result file (HDF5)")
    parser.add_argument("--out", default=None, help="folder for the PNGs (default: the file's folder)")
    args = parser.parse_args(argv)

    path = args.result
    out_dir = args.out if args.out else (os.path.dirname(os.path.abspath(path)) or ".")
    try:
        if not os.path.isfile(path):
            hint = " (the run did not finish: only %s.partial exists)" % path \
                if os.path.isfile(path + ".partial") else ""
            raise InputError("%s: no such file%s" % (path, hint))
        try:
            h5 = h5py.File(path, "r")
        except OSError as exc:
            raise InputError("%s: cannot open as HDF5: %s" % (path, exc))
        with h5:
            for group in ("time_series", "power", "spectra"):
                if group not in h5 or not isinstance(h5[group], h5py.Group):
                    raise InputError("%s: required group '/%s' is missing" % (path, group))
            for name in ("time_series/time",):
                need(h5, name)
            if "power" not in h5["time_series"] and "power_full_length" not in h5["time_series"]:
                raise InputError("%s: required dataset '/time_series/power' is missing" % path)
            need(h5, "spectra/bin_edges")
            os.makedirs(out_dir, exist_ok=True)
            written = [plot_power(h5, path, out_dir), plot_spectra(h5, path, out_dir)]
            if "charge_field" in h5:
                written.append(plot_charge_field(h5, path, out_dir))
    except InputError as exc:
        sys.stderr.write("plot_run.py: %s\n" % exc)
        return 2
    for target in written:
        print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
