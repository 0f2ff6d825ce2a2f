"""wear_profile.png: the wear measures along the pitch coordinate, folded over all lifters and
the axis, area-weighted per bin of about 5 mm, with the liner's parts shaded and labelled."""

import matplotlib.pyplot as plt
import numpy as np

from .common import InputError, attr, finite, need, optional_values, same_length, save_figure, values

WEAR_PART_GROUPS = (  # (label, part ids, colour)
    ("plate", (0,), "#9ecae1"),
    ("leading face", (1, 2), "#fdae6b"),
    ("top", (3,), "#a1d99b"),
    ("trailing face", (4, 5), "#bcbddc"),
    ("fillet", (6,), "#d9d9d9"),
)
WEAR_TARGET_BIN_M = 0.005

# The per-triangle measures read (with their units), and those the plot cannot do without.
WEAR_MEASURES = (("shear_dissipation", "J"), ("normal_dissipation", "J"), ("impact_excess_energy", "J"),
                 ("impact_angle_energy", "J"), ("archard_volume", "m^3"), ("mean_pressure", "Pa"),
                 ("mean_shear_stress", "Pa"))
REQUIRED_MEASURES = ("shear_dissipation", "normal_dissipation", "impact_excess_energy", "archard_volume")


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


class WearMap:
    """/wear read and binned along the pitch coordinate: the triangles with a positive area
    and a pitch coordinate (ok), their areas a, parts p and bin indices idx."""

    def __init__(self, h5, path):
        w = h5["wear"]
        area = values(h5, "wear/area", "m^2")
        n = len(area)
        pc = values(h5, "wear/pitch_coordinate", "m")
        part = values(h5, "wear/part", "1")
        self.measures = {key: optional_values(h5, "wear/" + key, unit) for key, unit in WEAR_MEASURES}
        self.lifter = optional_values(h5, "wear/lifter", "1")
        same_length(h5, [("wear/pitch_coordinate", pc), ("wear/part", part), ("wear/lifter", self.lifter)]
                    + [("wear/" + k, v) for k, v in self.measures.items()], n, "/wear/area")
        for key in REQUIRED_MEASURES:
            if self.measures[key] is None:
                need(h5, "wear/" + key)
        self.duration = attr(w, "duration_s")
        self.rate = attr(w, "archard_specific_wear_rate")
        pitch_len = attr(w, "pitch_length_m")
        self.part_names = [p.strip() for p in str(attr(w, "part_names", "") or "").split(",") if p.strip()]

        self.ok = np.isfinite(area) & (area > 0) & np.isfinite(pc)
        if not self.ok.any():
            raise InputError("%s: /wear has no triangle with a positive area and a pitch coordinate" % path)
        if not finite(pitch_len) or pitch_len <= 0:
            pitch_len = float(np.max(pc[self.ok]))
        self.area = area
        self.a, s, self.p = area[self.ok], pc[self.ok], np.round(part[self.ok]).astype(int)
        self.edges, self.idx = wear_bins(s, pitch_len)
        self.nb = len(self.edges) - 1
        self.width_mm = 1e3 * (self.edges[1] - self.edges[0])
        self.area_sum = np.bincount(self.idx, weights=self.a, minlength=self.nb)
        self.empty = self.area_sum <= 0
        self.x_mm = 1e3 * self.edges

    def per_area(self, q):
        """Area-weighted bin average of q / area, i.e. sum(q) / sum(area)."""
        if q is None:
            return None
        out = np.bincount(self.idx, weights=np.nan_to_num(q[self.ok]), minlength=self.nb) \
            / np.where(self.empty, 1.0, self.area_sum)
        out[self.empty] = np.nan
        return out

    def area_weighted(self, q):
        """Area-weighted bin average of q, already per area (a stress)."""
        return self.per_area(None if q is None else q * self.area)


def wear_panels(wm):
    """[(y label, [(values per bin or None, label, colour, line style)])], top to bottom."""
    m = wm.measures
    panels = [
        ("abrasion: shear dissipation\n[J/m²]", [(wm.per_area(m["shear_dissipation"]), "shear dissipation",
                                                    "tab:brown", "-")]),
        ("impact damage: normal dissipation\n[J/m²]", [(wm.per_area(m["normal_dissipation"]),
                                                        "normal dissipation", "tab:red", "-")]),
        ("impact energies\n[J/m²]", [(wm.per_area(m["impact_excess_energy"]),
                                      "excess kinetic energy of impacts (impact damage)", "tab:purple", "-"),
                                     (wm.per_area(m["impact_angle_energy"]),
                                      "angle-weighted impact energy (abrasion by impacts)", "tab:pink", "--")]),
    ]
    if finite(wm.duration) and wm.duration > 0:
        depth = wm.per_area(m["archard_volume"])
        panels.append(("Archard wear depth rate\n[mm per hour of running]",
                       [(depth * 1e3 * 3600.0 / wm.duration, "Archard depth (volume / area / duration)",
                         "tab:blue", "-")]))
    else:
        panels.append(("Archard wear depth\n[mm over the run]",
                       [(wm.per_area(m["archard_volume"]) * 1e3, "Archard depth (volume / area)", "tab:blue", "-")]))
    if m["mean_pressure"] is not None or m["mean_shear_stress"] is not None:
        panels.append(("mean contact stress\n[kPa]",
                       [(None if m["mean_pressure"] is None else wm.area_weighted(m["mean_pressure"]) / 1e3,
                         "mean pressure", "tab:gray", "-"),
                        (None if m["mean_shear_stress"] is None else wm.area_weighted(m["mean_shear_stress"]) / 1e3,
                         "mean shear stress", "tab:olive", "--")]))
    return panels


def dominant_parts(wm):
    """Per bin: the part holding most of its area (-1: none or unknown) and that part's group
    in WEAR_PART_GROUPS (-1: none)."""
    group_of = {}
    for gi, (_, ids, _) in enumerate(WEAR_PART_GROUPS):
        for i in ids:
            group_of[i] = gi
    p = wm.p
    n_parts = max(int(p.max()) + 2, 8)
    part_area = np.zeros((wm.nb, n_parts))
    np.add.at(part_area, (wm.idx, np.where(p >= 0, p, n_parts - 1)), wm.a)
    dominant = np.where(wm.empty, -1, np.argmax(part_area, axis=1))
    dominant[dominant == n_parts - 1] = -1
    group_bin = np.array([group_of.get(int(d), -1) for d in dominant])
    return dominant, group_bin


def runs_of(group_bin):
    """[(first bin, end bin, group)] of the runs of equal groups."""
    nb = len(group_bin)
    runs = []
    start = 0
    for i in range(1, nb + 1):
        if i == nb or group_bin[i] != group_bin[start]:
            runs.append((start, i, group_bin[start]))
            start = i
    return runs


def draw_parts(axes, wm):
    """The parts, merged into the groups of the plot, shaded on every panel and labelled above
    the top one; thin lines where the detailed part changes inside a group (side / chamfer)."""
    x_mm = wm.x_mm
    dominant, group_bin = dominant_parts(wm)
    shown = set()
    for b0, b1, gi in runs_of(group_bin):
        if gi < 0:
            continue
        label, _, colour = WEAR_PART_GROUPS[gi]
        for ax in axes:
            ax.axvspan(x_mm[b0], x_mm[b1], color=colour, alpha=0.35, lw=0, zorder=0)
        if x_mm[b1] - x_mm[b0] >= 0.035 * x_mm[-1] or gi not in shown:
            axes[0].text(0.5 * (x_mm[b0] + x_mm[b1]), 1.02, label, transform=axes[0].get_xaxis_transform(),
                         ha="center", va="bottom", fontsize=8.5, rotation=0 if x_mm[b1] - x_mm[b0] > 40 else 60)
        shown.add(gi)
    for i in range(1, wm.nb):
        if dominant[i] != dominant[i - 1] and dominant[i] >= 0 and dominant[i - 1] >= 0 \
                and group_bin[i] == group_bin[i - 1]:
            for ax in axes:
                ax.axvline(x_mm[i], color="0.5", lw=0.6, ls=":")


def draw_panel(ax, ylabel, curves, x_mm):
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


def wear_title(wm):
    lifter = wm.lifter
    n_lifters = len(np.unique(lifter[wm.ok])) if lifter is not None else None
    title = "Liner wear along the lifter pitch, folded over %s and the axis" % (
        "%d lifter%s" % (n_lifters, "" if n_lifters == 1 else "s") if n_lifters else "all lifters")
    details = ["%d triangles" % int(wm.ok.sum()), "%.3g m²" % float(wm.a.sum()), "bins %.3g mm" % wm.width_mm]
    if finite(wm.duration):
        details.append("%.3g s of running" % wm.duration)
    if finite(wm.rate):
        details.append("Archard k/H = %.3g m³/(N m)" % wm.rate)
    unknown = int((wm.p < 0).sum())
    if unknown:
        details.append("%d triangles of unknown part" % unknown)
    return title + "\n(" + ", ".join(details) + ")"


def plot_wear(h5, path, out_dir):
    wm = WearMap(h5, path)
    panels = wear_panels(wm)
    fig, axes = plt.subplots(len(panels), 1, figsize=(12, 2.35 * len(panels) + 1.6), sharex=True)
    axes = np.atleast_1d(axes)
    draw_parts(axes, wm)
    for ax, (ylabel, curves) in zip(axes, panels):
        draw_panel(ax, ylabel, curves, wm.x_mm)
    axes[-1].set_xlim(wm.x_mm[0], wm.x_mm[-1])
    axes[-1].set_xlabel("pitch coordinate [mm]: arc length along the liner profile from the middle of the "
                        "plate before the lifter")
    fig.suptitle(wear_title(wm), fontsize=11)
    if wm.part_names:
        fig.text(0.995, 0.005, "parts: " + ", ".join("%d %s" % (i, nm) for i, nm in enumerate(wm.part_names)),
                 fontsize=7, color="0.4", ha="right", va="bottom")
    return save_figure(fig, h5, path, out_dir, "wear_profile.png")
