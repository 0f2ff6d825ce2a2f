#!/usr/bin/python3
"""Plot the HDF5 result file of a Tumbler run.

Usage:
    /usr/bin/python3 plot_run.py RESULT.h5 [--out DIR] [--reference pilot|none]

Writes into DIR (default: the folder of RESULT.h5) and prints the path of
each file written:

    power.png         drive power [kW, full mill length] against time, with the
                      mean of each completed revolution and the mean net power
    spectra.png       collision energy spectra (normal and shear): collisions
                      per bin and share of the energy per bin, per pair type
    charge_field.png  time-averaged solid fraction over the mill cross-section
                      (only when the file has /charge_field)
    signature_lifter_<k>.png
                      (one per /sensors/lifter_<k>) the lifter's deflection [mm]
                      against its angle: mean over the revolutions used, the
                      spread band (mean +- spread), min and max; the features
                      (toe, shoulder, largest and other peaks, S1-S7 shaded);
                      below, the charge's force on the lifter [kN, scaled to the
                      full length] against the same angle. With --reference pilot
                      (default) the pilot mill's measured toe 69, shoulder 202 and
                      largest peak ~105 deg are dashed lines, the LS-DYNA SPH-FEM
                      model's toe 65 and shoulder 190 dotted, its ~8.0 kN peak
                      lifter force dotted; --reference none draws none of them.
                      A rigid-liner run (or one whose deflection is all zero) gets
                      the force panel only.
    wear_profile.png  (with /wear) the wear measures along the pitch coordinate,
                      folded over all lifters and the axis: area-weighted averages
                      per bin of about 5 mm (widened when the triangles are
                      coarser) of the shear dissipation per area (abrasion), the
                      normal dissipation per area (impact damage), the impact
                      excess and angle-weighted energies per area, the Archard
                      depth rate [mm per hour of running] and the mean contact
                      stresses, with the parts (plate, leading face, top,
                      trailing face, fillet) shaded and labelled
    liner_stress.png  (with /liner_stress) the largest von Mises stress over the
                      liner against time, its maximum per revolution, and the
                      von Mises, pressure and strain histories of the points
    energy.png        (with /energy holding at least one revolution) per
                      revolution: the drive work beside the stacked terms
                      contact dissipation, rubber dissipation, change of the
                      charge's energy, change of the liner's energy and the
                      residual (so the stack's net height is the drive work when
                      residual = drive_work - the four others); the liner work
                      (a transfer between charge and liner, not a sink) as a
                      marker; and the relative residual

Exit code 2 (with a message on stderr) when the file or a required group
(/time_series, /power, /spectra) is missing or unreadable, or when an optional
group that is present lacks a dataset its plot needs (or has mismatched
lengths).

HDF5 layout written by the Tumbler run (every dataset has an attribute "units";
where a dataset's unit differs from the one below by a prefix (mm, kN, MPa,
...) it is converted; a unit the script does not know is taken to be the one
below, with a warning on stderr):

    /case/parameters            string: the case file text
    /case                       attrs: tumbler_version, backend, precision, device (strings),
                                liner ("rigid" | "deformable"; coupled runs)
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

  Coupled runs (each group optional):
    /sensors/lifter_<k>/time [s], angle_deg [deg] (sensor convention, in [0, 360)),
        revolution [1] (unwrapped revolutions of the lifter since full speed),
        deflection [m] (tip minus base along the lifter's tangential direction),
        contact_force [N] (magnitude of the charge's force on the lifter),
        contact_force_tangential, contact_force_radial,
        section_force_tangential, section_force_radial [N], strain [1] (virtual gauge);
        forces per simulated slice
    /sensors/lifter_<k>         attrs: lifter, scale_to_full_length (full / slice length)
    /sensors/lifter_<k>/by_angle/angle_deg [deg] (bin centres 0.5 .. 359.5) and, for
        q in deflection, contact_force, section_force_tangential, strain:
        q_mean, q_spread (std over revolutions), q_min, q_max (NaN in a bin without data)
    /sensors/lifter_<k>/by_angle  attrs: first_revolution, revolutions_used
    /sensors/lifter_<k>/features  attrs: found (0/1), toe_deg, shoulder_deg,
        largest_peak_deg, largest_peak_height, peak_spacing_deg, baseline, noise,
        message, signal (the series and its sign, e.g. "-deflection");
        datasets peak_deg, peak_height, segment_start_deg, segment_end_deg (7: S1..S7)
    /liner_stress/time [s], max_von_mises [Pa] (largest cell von Mises over the liner),
        revolution_max_von_mises [Pa] (one per revolution),
        points/point_<i>/von_mises, pressure [Pa], strain [1] (at the same times)
    /liner_stress/points/point_<i>  attrs: position (3 doubles) [m]
    /wear/ (n contact-surface triangles) centroid (n x 3) [m], area [m^2],
        part [1] (0 plate, 1 leading_side, 2 leading_chamfer, 3 top, 4 trailing_chamfer,
        5 trailing_side, 6 fillet, -1 unknown), lifter [1] (nearest lifter),
        pitch_coordinate [m] (arc length along the profile from the middle of the plate
        before that lifter: plate, trailing face, top, leading face, plate: along the rotation),
        normal_impulse, shear_impulse [N s], normal_work, shear_work,
        normal_dissipation, shear_dissipation, impact_excess_energy,
        impact_angle_energy [J], impact_count [1], sliding_load [N m],
        behind_face_steps [1], archard_volume [m^3], mean_pressure, mean_shear_stress [Pa]
    /wear                       attrs: duration_s, archard_specific_wear_rate [m^3/(N m)],
                                part_names (comma-separated, in id order), pitch_length_m
    /energy/ (one entry per completed revolution) drive_work, contact_dissipation,
        rubber_dissipation, charge_energy_change, liner_energy_change, liner_work,
        residual [J], relative_residual [1]

Conventions used in the plots:
  * Revolution i (i = 1, 2, ...) spans revolutions [r0 + i - 1, r0 + i] of
    /time_series/revolutions, r0 being its first sample; its time interval
    is found by interpolation. /power/revolution_mean and
    /liner_stress/revolution_max_von_mises are drawn over these intervals.
  * Sensor angle: 0 deg at 9 o'clock, growing with the rotation; the mill
    turns counterclockwise as drawn, so 90 deg is 6 o'clock. A sensor angle
    theta is drawn at the mathematical angle 180 deg + theta.
"""

import argparse
import math
import os
import re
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
    ax.grid(False)  # pcolormesh no longer removes the grid itself (matplotlib >= 3.5)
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

    cbar = fig.colorbar(mesh, ax=ax, shrink=0.7, pad=0.17)  # room for a shoulder label near 3 o'clock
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
# Units of the coupled run's datasets

# unit -> (base, factor to the base)
_UNITS = {
    "m": ("m", 1.0), "mm": ("m", 1e-3),
    "N": ("N", 1.0), "kN": ("N", 1e3),
    "Pa": ("Pa", 1.0), "kPa": ("Pa", 1e3), "MPa": ("Pa", 1e6),
    "J": ("J", 1.0), "kJ": ("J", 1e3),
    "s": ("s", 1.0), "deg": ("deg", 1.0),
    "m^2": ("m^2", 1.0), "mm^2": ("m^2", 1e-6),
    "m^3": ("m^3", 1.0), "mm^3": ("m^3", 1e-9),
    "N s": ("N s", 1.0), "N m": ("N m", 1.0),
    "W": ("W", 1.0), "kW": ("W", 1e3),
    "1": ("1", 1.0), "-": ("1", 1.0), "": ("1", 1.0),
}
_warned_units = set()


def values(h5, name, unit):
    """Dataset `name` (from the file's root) as floats in `unit`, converted from the dataset's
    "units" attribute. Without the attribute, or with one this script does not know (warned
    once), the values are taken to be in the layout's unit (the SI unit of `unit`'s kind)."""
    ds = need(h5, name)
    v = np.asarray(ds[()], dtype=float)
    base_dst, f_dst = _UNITS[unit]
    src = text(ds.attrs["units"]).strip() if "units" in ds.attrs else None
    if src is None or src not in _UNITS:
        if src is not None and src not in _warned_units:
            _warned_units.add(src)
            sys.stderr.write("plot_run.py: unknown unit '%s' of '/%s': taken as %s\n" % (src, name, base_dst))
        return v / f_dst
    base_src, f_src = _UNITS[src]
    if base_src != base_dst:
        raise InputError("%s: '/%s' is in '%s', expected a unit of %s"
                         % (h5.file.filename, name, src, base_dst))
    return v * (f_src / f_dst)


def optional_values(h5, name, unit):
    return values(h5, name, unit) if name in h5 else None


def same_length(h5, names_and_arrays, n, what):
    for name, a in names_and_arrays:
        if a is not None and len(a) != n:
            raise InputError("%s: '/%s' has %d entries, %s has %d"
                             % (h5.file.filename, name, len(a), what, n))


def liner_kind(h5):
    if "case" not in h5:
        return ""
    return (attr(h5["case"], "liner", "") or "").strip().lower()


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


# --------------------------------------------------------------------------
# Lifter signatures

# Pilot mill, J = 25%, 73% critical (shared/reference/pilot_mill.md).
PILOT_MEASURED = {"toe": 69.0, "shoulder": 202.0, "largest peak": 105.0}
PILOT_LS_DYNA = {"toe": 65.0, "shoulder": 190.0}
PILOT_LS_DYNA_PEAK_FORCE_KN = 8.0  # one lifter, scaled to 1.22 m

SEGMENT_COLOURS = ["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3"]


def sensor_groups(h5):
    """[(k, "lifter_<k>")] of /sensors, sorted by k."""
    if "sensors" not in h5 or not isinstance(h5["sensors"], h5py.Group):
        return []
    out = []
    for name in h5["sensors"].keys():
        m = re.fullmatch(r"lifter_(\d+)", name)
        if m and isinstance(h5["sensors"][name], h5py.Group):
            out.append((int(m.group(1)), name))
    return sorted(out)


class AngleStats:
    """mean, spread, min, max of one by-angle quantity (arrays over the bins)."""

    def __init__(self, mean, spread, lo, hi):
        self.mean, self.spread, self.min, self.max = mean, spread, lo, hi

    def any(self):
        return bool(np.isfinite(self.mean).any())


def angle_stats(h5, base, q, unit, n, scale=1.0):
    """/base/q_{mean,spread,min,max} in unit, times scale; None without q_mean."""
    if "%s/%s_mean" % (base, q) not in h5:
        return None
    parts = []
    for suffix in ("mean", "spread", "min", "max"):
        name = "%s/%s_%s" % (base, q, suffix)
        a = optional_values(h5, name, unit)
        if a is None:
            a = np.full(n, np.nan)
        if a.shape != (n,):
            raise InputError("%s: '/%s' has shape %s, expected (%d,) like %s/angle_deg"
                             % (h5.file.filename, name, a.shape, n, base))
        parts.append(a * scale)
    return AngleStats(*parts)


def read_features(h5, base):
    """The features of /base/features as a dict, or None without the group."""
    name = base + "/features"
    if name not in h5:
        return None
    g = h5[name]
    f = {key: attr(g, key) for key in ("toe_deg", "shoulder_deg", "largest_peak_deg",
                                       "largest_peak_height", "peak_spacing_deg", "baseline", "noise")}
    for key, value in list(f.items()):
        if isinstance(value, str):  # a number written as a string: read it, else drop it
            try:
                f[key] = float(value)
            except ValueError:
                f[key] = None
    found = attr(g, "found", 0)
    f["found"] = bool(float(found)) if found not in (None, "") else False
    f["message"] = str(attr(g, "message", "") or "")
    signal = str(attr(g, "signal", "") or "").strip()
    f["signal"] = signal
    f["sign"] = -1.0 if signal.startswith("-") else 1.0
    f["series"] = signal.lstrip("+-").strip()
    for key in ("peak_deg", "peak_height", "segment_start_deg", "segment_end_deg"):
        full = "%s/%s" % (name, key)
        f[key] = np.asarray(h5[full][()], dtype=float).reshape(-1) if full in h5 else np.zeros(0)
    f["peak_height_unit"] = text(h5[name + "/peak_height"].attrs["units"]).strip() \
        if name + "/peak_height" in h5 and "units" in h5[name + "/peak_height"].attrs else ""
    return f


def height_text(value, unit):
    """A peak height in a readable unit (m -> mm, N -> kN)."""
    if not finite(value):
        return ""
    if unit == "m":
        return "%.3g mm" % (1e3 * value)
    if unit == "N":
        return "%.3g kN per slice" % (1e-3 * value)
    return "%.3g %s" % (value, unit) if unit not in ("", "-", "1") else "%.3g" % value


def draw_angle_stats(ax, angle, st, colour, what):
    ax.fill_between(angle, st.mean - st.spread, st.mean + st.spread, color=colour, alpha=0.25, lw=0,
                    label="%s: mean ± spread over revolutions" % what)
    ax.plot(angle, st.min, color=colour, lw=0.6, alpha=0.75, label="%s: min / max" % what)
    ax.plot(angle, st.max, color=colour, lw=0.6, alpha=0.75)
    ax.plot(angle, st.mean, color=colour, lw=1.8, label="%s: mean of the revolutions" % what)


def segment_spans(start, end):
    """The [a, b] pieces of a segment, split where it wraps past 360."""
    if not (math.isfinite(start) and math.isfinite(end)):
        return []
    if end >= start:
        return [(start, end)]
    return [(start, 360.0), (0.0, end)]


def plot_signature(h5, path, out_dir, k, group, reference):
    base = "sensors/" + group
    g = h5[base]
    lifter = attr(g, "lifter")
    lifter = int(round(lifter)) if finite(lifter) else k
    scale = attr(g, "scale_to_full_length")
    scale = scale if finite(scale) and scale > 0 else 1.0
    ba_name = base + "/by_angle"
    need(h5, ba_name)
    angle = values(h5, ba_name + "/angle_deg", "deg")
    n = len(angle)
    deflection = angle_stats(h5, ba_name, "deflection", "mm", n)
    force = angle_stats(h5, ba_name, "contact_force", "kN", n, scale)
    section = angle_stats(h5, ba_name, "section_force_tangential", "kN", n, scale)
    feats = read_features(h5, base)
    rigid = liner_kind(h5) == "rigid"
    zero_deflection = deflection is not None and not np.any(
        np.nan_to_num(np.concatenate([deflection.mean, deflection.min, deflection.max])) != 0)
    show_deflection = deflection is not None and deflection.any() and not rigid and not zero_deflection
    show_force = force is not None and force.any()
    if not show_deflection and not show_force:
        sys.stderr.write("plot_run.py: /%s has neither deflection nor contact force by angle: "
                         "no signature plot\n" % ba_name)
        return None

    rows = [r for r, on in (("deflection", show_deflection), ("force", show_force)) if on]
    heights = [3, 2] if len(rows) == 2 else [1]
    fig, axes = plt.subplots(len(rows), 1, figsize=(14, 9.0 if len(rows) == 2 else 5.8), sharex=True,
                             gridspec_kw={"height_ratios": heights})
    axes = np.atleast_1d(axes)
    ax_of = dict(zip(rows, axes))

    if show_deflection:
        ax = ax_of["deflection"]
        draw_angle_stats(ax, angle, deflection, "tab:blue", "deflection")
        ax.axhline(0.0, color="0.3", lw=0.6)
        ax.set_ylabel("lifter deflection, tip - base [mm]\n(tangential; + along the rotation)")
    if show_force:
        ax = ax_of["force"]
        draw_angle_stats(ax, angle, force, "tab:green", "contact force")
        if section is not None and section.any():
            ax.plot(angle, section.mean, color="tab:purple", lw=1.0, ls="-.",
                    label="section force behind the lifter, tangential (mean)")
        ax.axhline(0.0, color="0.3", lw=0.6)
        ax.set_ylabel("force on the lifter [kN]\n(full length, slice x %.3g)" % scale)
        if reference == "pilot":
            ax.axhline(PILOT_LS_DYNA_PEAK_FORCE_KN, color="0.25", ls=":", lw=1.3,
                       label="LS-DYNA SPH-FEM peak lifter force ~%.1f kN" % PILOT_LS_DYNA_PEAK_FORCE_KN)

    # S1..S7 and the features, on every panel.
    found = feats is not None and feats["found"]
    if found:
        starts, ends = feats["segment_start_deg"], feats["segment_end_deg"]
        top_ax = axes[0]
        previous_x = -1e9
        row = 0
        for i in range(min(len(starts), len(ends))):
            spans = segment_spans(starts[i], ends[i])
            if not spans:
                continue
            colour = SEGMENT_COLOURS[i % len(SEGMENT_COLOURS)]
            for a0, a1 in spans:
                for ax in axes:
                    ax.axvspan(a0, a1, color=colour, alpha=0.10, lw=0, zorder=0)
            a0, a1 = max(spans, key=lambda span: span[1] - span[0])
            x = 0.5 * (a0 + a1)
            # Labels above the top panel; close neighbours (S3 70-85 and S4 75-90 in the
            # reference) take turns in two rows.
            row = 1 - row if x - previous_x < 9 else 0
            previous_x = x
            top_ax.text(x, 1.006 + 0.045 * row, "S%d" % (i + 1), color=colour,
                        transform=top_ax.get_xaxis_transform(), ha="center", va="bottom", fontsize=9,
                        fontweight="bold")
        for key, name, colour in (("toe_deg", "toe", "tab:red"), ("shoulder_deg", "shoulder", "tab:orange")):
            value = feats[key]
            if finite(value):
                for j, ax in enumerate(axes):
                    ax.axvline(value, color=colour, lw=1.6,
                               label="%s %.1f° (Tumbler)" % (name, value) if j == 0 else None)
        # Peaks drawn on the panel of the signal the features were found on.
        target = "force" if feats["series"].startswith("contact_force") and show_force else \
            ("deflection" if show_deflection else "force")
        curve = deflection.mean if target == "deflection" else force.mean
        ax = ax_of[target]
        order = np.argsort(angle)
        ok = np.isfinite(curve[order])

        def on_curve(deg):
            if not ok.any():
                return np.nan
            return float(np.interp(deg, angle[order][ok], curve[order][ok], period=360.0))

        others = [d for d in feats["peak_deg"] if math.isfinite(d)
                  and not (finite(feats["largest_peak_deg"]) and abs(d - feats["largest_peak_deg"]) < 1e-6)]
        if others:
            listed = ", ".join("%.0f°" % d for d in others) if len(others) <= 6 else "%d of them" % len(others)
            ax.plot(others, [on_curve(d) for d in others], "v", color="black", ms=6, mfc="white",
                    label="other peaks (%s)" % listed, zorder=5)
        big = feats["largest_peak_deg"]
        if finite(big):
            h = height_text(feats["largest_peak_height"], feats["peak_height_unit"])
            ax.plot([big], [on_curve(big)], "*", color="crimson", ms=15, mec="black", mew=0.6, zorder=6,
                    label="largest peak %.1f°%s" % (big, " (height %s)" % h if h else ""))
        if feats["series"] == "deflection" and show_deflection and finite(feats["baseline"]):
            ax_of["deflection"].axhline(1e3 * feats["sign"] * feats["baseline"], color="0.45", lw=0.8, ls="-.",
                                        label="baseline of the signal")
    elif feats is not None:
        axes[0].text(0.5, 0.5, "features not found" + (": " + feats["message"] if feats["message"] else ""),
                     transform=axes[0].transAxes, ha="center", va="center", color="tab:red", fontsize=10,
                     bbox=dict(facecolor="white", edgecolor="tab:red", alpha=0.9))

    if reference == "pilot":
        for j, ax in enumerate(axes):
            for name, value in PILOT_MEASURED.items():
                ax.axvline(value, color="black", ls="--", lw=1.1, alpha=0.85,
                           label=("measured (pilot mill): toe %.0f°, shoulder %.0f°, largest peak ~%.0f°"
                                  % (PILOT_MEASURED["toe"], PILOT_MEASURED["shoulder"],
                                     PILOT_MEASURED["largest peak"])) if j == 0 and name == "toe" else None)
            for name, value in PILOT_LS_DYNA.items():
                ax.axvline(value, color="0.25", ls=":", lw=1.4,
                           label=("LS-DYNA SPH-FEM model: toe %.0f°, shoulder %.0f°"
                                  % (PILOT_LS_DYNA["toe"], PILOT_LS_DYNA["shoulder"]))
                           if j == 0 and name == "toe" else None)

    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    axes[-1].set_xlim(0, 360)
    axes[-1].set_xticks(np.arange(0, 361, 30))
    axes[-1].set_xlabel("lifter angle [deg]: 0 at 9 o'clock, growing with the rotation\n"
                        "(90 = bottom, 180 = 3 o'clock, 270 = top)")

    ba = h5[ba_name]
    first = attr(ba, "first_revolution")
    used = attr(ba, "revolutions_used")
    title = "Lifter %d signature" % lifter
    if finite(used):
        title += ": %d revolution%s" % (int(round(used)), "" if int(round(used)) == 1 else "s")
        if finite(first):
            title += " from revolution %d on" % int(round(first))
    if feats is not None and feats["signal"]:
        title += "; features of %s" % feats["signal"]
    if not show_deflection and deflection is not None:
        title += "\n(rigid liner: no deflection; the contact force only)" if rigid else \
            "\n(deflection zero throughout: the contact force only)"
    axes[0].set_title(title, pad=30 if found else 6)
    if found:
        extra = []
        if finite(feats["peak_spacing_deg"]):
            extra.append("peak spacing %.1f°" % feats["peak_spacing_deg"])
        if finite(feats["noise"]):
            unit = "mm" if feats["series"] == "deflection" else ""
            value = 1e3 * feats["noise"] if unit == "mm" else feats["noise"]
            extra.append("noise %.3g%s" % (value, " " + unit if unit else ""))
        if feats["message"]:
            extra.append(feats["message"])
        if extra:
            axes[-1].text(1.01, 0.0, "\n".join(extra), transform=axes[-1].transAxes, ha="left", va="bottom",
                          fontsize=8, color="0.2")
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, "signature_lifter_%d.png" % k)
    fig.savefig(target, dpi=130)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------
# Wear along the lifter pitch

WEAR_PART_GROUPS = (  # (label, part ids, colour)
    ("plate", (0,), "#9ecae1"),
    ("leading face", (1, 2), "#fdae6b"),
    ("top", (3,), "#a1d99b"),
    ("trailing face", (4, 5), "#bcbddc"),
    ("fillet", (6,), "#d9d9d9"),
)
WEAR_TARGET_BIN_M = 0.005


def wear_bins(pitch_coordinate, length):
    """Bin edges over [0, length]: about 5 mm, widened (up to 50 mm) while more than 5% of
    the bins spanned by the triangles hold no centroid (triangles coarser than 5 mm)."""
    lo, hi = float(np.min(pitch_coordinate)), float(np.max(pitch_coordinate))
    width = WEAR_TARGET_BIN_M
    while True:
        n = max(1, int(round(length / width)))
        edges = np.linspace(0.0, length, n + 1)
        idx = np.clip(np.searchsorted(edges, pitch_coordinate, side="right") - 1, 0, n - 1)
        occupied = np.zeros(n, dtype=bool)
        occupied[idx] = True
        first, last = np.clip(np.searchsorted(edges, [lo, hi], side="right") - 1, 0, n - 1)
        span = occupied[first:last + 1]
        if n == 1 or width >= 0.05 or span.mean() >= 0.95:
            return edges, idx
        width *= 1.25


def plot_wear(h5, path, out_dir):
    w = h5["wear"]
    area = values(h5, "wear/area", "m^2")
    n = len(area)
    pc = values(h5, "wear/pitch_coordinate", "m")
    part = values(h5, "wear/part", "1")
    names = {}
    for key, unit in (("shear_dissipation", "J"), ("normal_dissipation", "J"), ("impact_excess_energy", "J"),
                      ("impact_angle_energy", "J"), ("archard_volume", "m^3"), ("mean_pressure", "Pa"),
                      ("mean_shear_stress", "Pa")):
        names[key] = optional_values(h5, "wear/" + key, unit)
    lifter = optional_values(h5, "wear/lifter", "1")
    same_length(h5, [("wear/pitch_coordinate", pc), ("wear/part", part), ("wear/lifter", lifter)]
                + [("wear/" + k, v) for k, v in names.items()], n, "/wear/area")
    for key in ("shear_dissipation", "normal_dissipation", "impact_excess_energy", "archard_volume"):
        if names[key] is None:
            need(h5, "wear/" + key)
    duration = attr(w, "duration_s")
    rate = attr(w, "archard_specific_wear_rate")
    pitch_len = attr(w, "pitch_length_m")
    part_names = [p.strip() for p in str(attr(w, "part_names", "") or "").split(",") if p.strip()]

    ok = np.isfinite(area) & (area > 0) & np.isfinite(pc)
    if not ok.any():
        raise InputError("%s: /wear has no triangle with a positive area and a pitch coordinate" % path)
    if not finite(pitch_len) or pitch_len <= 0:
        pitch_len = float(np.max(pc[ok]))
    a, s, p = area[ok], pc[ok], np.round(part[ok]).astype(int)
    edges, idx = wear_bins(s, pitch_len)
    nb = len(edges) - 1
    width_mm = 1e3 * (edges[1] - edges[0])
    area_sum = np.bincount(idx, weights=a, minlength=nb)
    empty = area_sum <= 0

    def per_area(q):
        """Area-weighted bin average of q / area, i.e. sum(q) / sum(area)."""
        if q is None:
            return None
        out = np.bincount(idx, weights=np.nan_to_num(q[ok]), minlength=nb) / np.where(empty, 1.0, area_sum)
        out[empty] = np.nan
        return out

    def area_weighted(q):  # q already per area (a stress)
        return per_area(None if q is None else q * area)

    x_mm = 1e3 * edges
    panels = [
        ("abrasion: shear dissipation\n[J/m²]", [(per_area(names["shear_dissipation"]), "shear dissipation",
                                                    "tab:brown", "-")]),
        ("impact damage: normal dissipation\n[J/m²]", [(per_area(names["normal_dissipation"]),
                                                        "normal dissipation", "tab:red", "-")]),
        ("impact energies\n[J/m²]", [(per_area(names["impact_excess_energy"]),
                                      "excess kinetic energy of impacts (impact damage)", "tab:purple", "-"),
                                     (per_area(names["impact_angle_energy"]),
                                      "angle-weighted impact energy (abrasion by impacts)", "tab:pink", "--")]),
    ]
    if finite(duration) and duration > 0:
        depth = per_area(names["archard_volume"])
        panels.append(("Archard wear depth rate\n[mm per hour of running]",
                       [(depth * 1e3 * 3600.0 / duration, "Archard depth (volume / area / duration)",
                         "tab:blue", "-")]))
    else:
        panels.append(("Archard wear depth\n[mm over the run]",
                       [(per_area(names["archard_volume"]) * 1e3, "Archard depth (volume / area)", "tab:blue", "-")]))
    if names["mean_pressure"] is not None or names["mean_shear_stress"] is not None:
        panels.append(("mean contact stress\n[kPa]",
                       [(None if names["mean_pressure"] is None else area_weighted(names["mean_pressure"]) / 1e3,
                         "mean pressure", "tab:gray", "-"),
                        (None if names["mean_shear_stress"] is None else area_weighted(names["mean_shear_stress"]) / 1e3,
                         "mean shear stress", "tab:olive", "--")]))

    fig, axes = plt.subplots(len(panels), 1, figsize=(12, 2.35 * len(panels) + 1.6), sharex=True)
    axes = np.atleast_1d(axes)

    # Parts: the part holding most of a bin's area, merged into the groups of the plot.
    group_of = {}
    for gi, (_, ids, _) in enumerate(WEAR_PART_GROUPS):
        for i in ids:
            group_of[i] = gi
    n_parts = max(int(p.max()) + 2, 8)
    part_area = np.zeros((nb, n_parts))
    np.add.at(part_area, (idx, np.where(p >= 0, p, n_parts - 1)), a)
    dominant = np.where(empty, -1, np.argmax(part_area, axis=1))
    dominant[dominant == n_parts - 1] = -1
    group_bin = np.array([group_of.get(int(d), -1) for d in dominant])
    runs = []
    start = 0
    for i in range(1, nb + 1):
        if i == nb or group_bin[i] != group_bin[start]:
            runs.append((start, i, group_bin[start]))
            start = i
    shown = set()
    for b0, b1, gi in runs:
        if gi < 0:
            continue
        label, _, colour = WEAR_PART_GROUPS[gi]
        for ax in axes:
            ax.axvspan(x_mm[b0], x_mm[b1], color=colour, alpha=0.35, lw=0, zorder=0)
        if x_mm[b1] - x_mm[b0] >= 0.035 * x_mm[-1] or gi not in shown:
            axes[0].text(0.5 * (x_mm[b0] + x_mm[b1]), 1.02, label, transform=axes[0].get_xaxis_transform(),
                         ha="center", va="bottom", fontsize=8.5, rotation=0 if x_mm[b1] - x_mm[b0] > 40 else 60)
        shown.add(gi)
    # Thin lines where the detailed part changes inside a group (side / chamfer).
    for i in range(1, nb):
        if dominant[i] != dominant[i - 1] and dominant[i] >= 0 and dominant[i - 1] >= 0 \
                and group_bin[i] == group_bin[i - 1]:
            for ax in axes:
                ax.axvline(x_mm[i], color="0.5", lw=0.6, ls=":")

    for ax, (ylabel, curves) in zip(axes, panels):
        drawn = False
        for y, label, colour, ls in curves:
            if y is None:
                continue
            ax.stairs(np.where(np.isfinite(y), y, np.nan), x_mm, color=colour, lw=1.6, ls=ls, label=label,
                      baseline=None)
            drawn = True
        if not drawn:
            ax.text(0.5, 0.5, "not in the file", transform=ax.transAxes, ha="center", va="center", color="0.4")
        ax.set_ylabel(ylabel, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0)
        if drawn:
            ax.legend(loc="upper right", fontsize=8, framealpha=0.85)
    axes[-1].set_xlim(x_mm[0], x_mm[-1])
    axes[-1].set_xlabel("pitch coordinate [mm]: arc length along the liner profile from the middle of the "
                        "plate before the lifter")

    n_lifters = len(np.unique(lifter[ok])) if lifter is not None else None
    title = "Liner wear along the lifter pitch, folded over %s and the axis" % (
        "%d lifter%s" % (n_lifters, "" if n_lifters == 1 else "s") if n_lifters else "all lifters")
    details = ["%d triangles" % int(ok.sum()), "%.3g m²" % float(a.sum()), "bins %.3g mm" % width_mm]
    if finite(duration):
        details.append("%.3g s of running" % duration)
    if finite(rate):
        details.append("Archard k/H = %.3g m³/(N m)" % rate)
    unknown = int((p < 0).sum())
    if unknown:
        details.append("%d triangles of unknown part" % unknown)
    fig.suptitle(title + "\n(" + ", ".join(details) + ")", fontsize=11)
    if part_names:
        fig.text(0.995, 0.005, "parts: " + ", ".join("%d %s" % (i, nm) for i, nm in enumerate(part_names)),
                 fontsize=7, color="0.4", ha="right", va="bottom")
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, "wear_profile.png")
    fig.savefig(target, dpi=130)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------
# Liner stress


def plot_liner_stress(h5, path, out_dir):
    t = values(h5, "liner_stress/time", "s")
    n = len(t)
    vm = values(h5, "liner_stress/max_von_mises", "MPa")
    rev_max = optional_values(h5, "liner_stress/revolution_max_von_mises", "MPa")
    same_length(h5, [("liner_stress/max_von_mises", vm)], n, "/liner_stress/time")
    points = []
    if "liner_stress/points" in h5 and isinstance(h5["liner_stress/points"], h5py.Group):
        for name in h5["liner_stress/points"].keys():
            m = re.fullmatch(r"point_(\d+)", name)
            if not m:
                continue
            base = "liner_stress/points/" + name
            series = {}
            for key, unit in (("von_mises", "MPa"), ("pressure", "MPa"), ("strain", "1")):
                series[key] = optional_values(h5, base + "/" + key, unit)
            same_length(h5, [(base + "/" + k, v) for k, v in series.items()], n, "/liner_stress/time")
            pos = h5[base].attrs.get("position")
            pos = np.asarray(pos, dtype=float).reshape(-1) if pos is not None else np.zeros(0)
            points.append((int(m.group(1)), pos, series))
    points.sort(key=lambda item: item[0])
    rows = [("von Mises, largest over the liner\n[MPa]", None)]
    for key, label in (("von_mises", "von Mises at the points\n[MPa]"), ("pressure", "pressure at the points\n[MPa]"),
                       ("strain", "strain at the points\n[-]")):
        if any(pt[2][key] is not None for pt in points):
            rows.append((label, key))

    fig, axes = plt.subplots(len(rows), 1, figsize=(12, 3.0 * len(rows) + 1.0), sharex=True)
    axes = np.atleast_1d(axes)
    ax = axes[0]
    ax.plot(t, vm, lw=0.7, color="tab:red", alpha=0.7, label="largest cell von Mises stress")
    if rev_max is not None and len(rev_max):
        edges = None
        if "time_series/time" in h5 and "time_series/revolutions" in h5:
            ts_t = values(h5, "time_series/time", "s")
            ts_r = values(h5, "time_series/revolutions", "1")
            m = min(len(ts_t), len(ts_r))
            if m > 1:
                edges = revolution_times(ts_t[:m], ts_r[:m], len(rev_max))
        if edges is None and n > 1:
            edges = np.linspace(t[0], t[-1], len(rev_max) + 1)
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
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (label, key) in zip(axes, rows):
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, alpha=0.3)
        if key is None:
            continue
        for j, (i, pos, series) in enumerate(points):
            if series[key] is None:
                continue
            where = "(%s) m" % ", ".join("%.3g" % c for c in pos) if len(pos) else ""
            ax.plot(t, series[key], lw=0.9, color=colours[j % len(colours)],
                    label="point %d %s" % (i, where))
        if key == "pressure":
            ax.axhline(0.0, color="0.3", lw=0.6)
    for j, ax in enumerate(axes):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="lower right" if j == 0 else "upper right", fontsize=8, framealpha=0.85)
    axes[-1].set_xlabel("time [s]")
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, "liner_stress.png")
    fig.savefig(target, dpi=130)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------
# Energy balance

ENERGY_TERMS = (  # stacked, in this order: (dataset, label, colour, hatch)
    ("contact_dissipation", "contact dissipation (charge)", "tab:orange", None),
    ("rubber_dissipation", "rubber dissipation (liner)", "tab:green", None),
    ("charge_energy_change", "change of the charge's energy", "tab:blue", None),
    ("liner_energy_change", "change of the liner's energy", "tab:cyan", None),
    ("residual", "residual", "white", "///"),
)


def energy_entries(h5):
    if "energy/drive_work" not in h5:
        return 0
    return int(np.asarray(h5["energy/drive_work"][()]).size)


def plot_energy(h5, path, out_dir):
    drive = values(h5, "energy/drive_work", "J")
    n = len(drive)
    terms = [(optional_values(h5, "energy/" + key, "J"), label, colour, hatch)
             for key, label, colour, hatch in ENERGY_TERMS]
    liner_work = optional_values(h5, "energy/liner_work", "J")
    relative = optional_values(h5, "energy/relative_residual", "1")
    same_length(h5, [("energy/" + key, t[0]) for (key, _, _, _), t in zip(ENERGY_TERMS, terms)]
                + [("energy/liner_work", liner_work), ("energy/relative_residual", relative)],
                n, "/energy/drive_work")
    biggest = np.nanmax(np.abs(drive)) if np.isfinite(drive).any() else 0.0
    unit, f = ("kJ", 1e-3) if biggest >= 1e3 else ("J", 1.0)
    x = np.arange(1, n + 1)
    width = 0.36

    fig, (ax, ax_r) = plt.subplots(2, 1, figsize=(max(8, 1.2 * n + 5), 7.5), sharex=True,
                                   gridspec_kw={"height_ratios": [3, 1]})
    ax.bar(x - width / 2 - 0.01, drive * f, width, color="0.35", label="drive work")
    pos = np.zeros(n)
    neg = np.zeros(n)
    for y, label, colour, hatch in terms:
        if y is None:
            continue
        v = np.nan_to_num(y) * f
        bottom = np.where(v >= 0, pos, neg)
        ax.bar(x + width / 2 + 0.01, v, width, bottom=bottom, color=colour, edgecolor="0.2", lw=0.5,
               hatch=hatch, label=label)
        pos += np.where(v >= 0, v, 0)
        neg += np.where(v < 0, v, 0)
    net = pos + neg
    ax.hlines(net, x + 0.01, x + width + 0.01, colors="black", lw=2.0,
              label="net sum of the stacked terms")
    if liner_work is not None:
        ax.plot(x + width / 2 + 0.01, liner_work * f, "D", color="black", mfc="yellow", ms=7,
                label="liner work (charge on liner: a transfer, not stacked)")
    ax.axhline(0.0, color="0.2", lw=0.7)
    ax.set_ylabel("energy per revolution [%s]" % unit)
    ax.set_title("Energy balance per revolution: drive work (left) against its terms (right, stacked)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    if relative is None:
        with np.errstate(divide="ignore", invalid="ignore"):
            resid = terms[-1][0]
            relative = resid / drive if resid is not None else None
    if relative is not None:
        pct = 100.0 * relative
        ax_r.bar(x, pct, 0.5, color=np.where(np.abs(pct) > 5, "tab:red", "0.5"))
        for xi, v in zip(x, pct):
            if math.isfinite(v):
                ax_r.annotate("%.2f %%" % v, (xi, v), textcoords="offset points",
                              xytext=(0, 3 if v >= 0 else -10), ha="center", fontsize=8)
        ax_r.axhline(0.0, color="0.2", lw=0.7)
        ax_r.margins(y=0.3)
    else:
        ax_r.text(0.5, 0.5, "no residual in the file", transform=ax_r.transAxes, ha="center", va="center")
    ax_r.set_ylabel("residual / drive work [%]", fontsize=9)
    ax_r.grid(True, axis="y", alpha=0.3)
    ax_r.set_xticks(x)
    ax_r.set_xlabel("revolution")
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, "energy.png")
    fig.savefig(target, dpi=130)
    plt.close(fig)
    return target


# --------------------------------------------------------------------------


def main(argv=None):
    parser = argparse.ArgumentParser(description="Plot the HDF5 result file of a Tumbler run.")
    parser.add_argument("result", help="the run's result file (HDF5)")
    parser.add_argument("--out", default=None, help="folder for the PNGs (default: the file's folder)")
    parser.add_argument("--reference", choices=("pilot", "none"), default="pilot",
                        help="reference angles drawn on the lifter signatures: the pilot mill's "
                             "measurements and LS-DYNA model (default), or none")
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
            for k, group in sensor_groups(h5):
                target = plot_signature(h5, path, out_dir, k, group, args.reference)
                if target:
                    written.append(target)
            if "wear" in h5:
                written.append(plot_wear(h5, path, out_dir))
            if "liner_stress" in h5:
                written.append(plot_liner_stress(h5, path, out_dir))
            if "energy" in h5 and energy_entries(h5) > 0:
                written.append(plot_energy(h5, path, out_dir))
    except InputError as exc:
        sys.stderr.write("plot_run.py: %s\n" % exc)
        return 2
    for target in written:
        print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
