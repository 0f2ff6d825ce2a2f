"""charge_field.png: the time-averaged solid fraction over the mill cross-section, with the
charge's toe and shoulder."""

import math
import os

import matplotlib.pyplot as plt
import numpy as np

from .common import DPI, InputError, array, attr, footer, need


def draw_solid_fraction(fig, r_edges, a_edges, sf):
    """The polar map in the sensor convention; its axes and mesh."""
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
    return ax, mesh


def draw_toe_and_shoulder(ax, toe, shoulder, r_max):
    for angle, name, colour in ((toe, "toe", "tab:red"), (shoulder, "shoulder", "tab:orange")):
        if angle is None or not math.isfinite(angle):
            continue
        t = math.radians(angle)
        ax.plot([t, t], [0, r_max * 1.02], color=colour, lw=2.2, ls="--")
        ax.annotate("%s %.0f°" % (name, angle), xy=(t, r_max * 1.02), xytext=(t, r_max * 1.17),
                    ha="center", va="center", color=colour, fontsize=11, fontweight="bold",
                    annotation_clip=False,
                    arrowprops=dict(arrowstyle="-", color=colour, lw=1))


def draw_rotation_arrow(ax, r_max):
    """Just outside the shell around 12 o'clock (sensor 270 deg): counterclockwise, from
    1 o'clock towards 11 o'clock (growing sensor angle)."""
    arc = np.radians(np.linspace(245, 295, 30))
    ax.plot(arc, np.full_like(arc, r_max * 1.1), color="black", lw=1.5, clip_on=False)
    ax.annotate("", xy=(arc[-1], r_max * 1.1), xytext=(arc[-3], r_max * 1.1),
                arrowprops=dict(arrowstyle="-|>", color="black", lw=1.5), annotation_clip=False)
    ax.text(math.radians(305), r_max * 1.2, "rotation", ha="center", va="center", fontsize=9)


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
    ax, mesh = draw_solid_fraction(fig, r_edges, a_edges, sf)
    r_max = r_edges[-1]
    draw_toe_and_shoulder(ax, toe, shoulder, r_max)
    draw_rotation_arrow(ax, r_max)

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
    fig.savefig(target, dpi=DPI, bbox_inches="tight", pad_inches=0.25)
    plt.close(fig)
    return target
