"""energy.png: per revolution, the drive work beside the stacked terms it goes into (contact
and rubber dissipation, changes of the charge's and the liner's energy, the residual), the liner
work as a marker, and the relative residual."""

import math

import matplotlib.pyplot as plt
import numpy as np

from .common import optional_values, same_length, save_figure, values

ENERGY_TERMS = (  # stacked, in this order: (dataset, label, colour, hatch)
    ("contact_dissipation", "contact dissipation (charge)", "tab:orange", None),
    ("rubber_dissipation", "rubber dissipation (liner)", "tab:green", None),
    ("charge_energy_change", "change of the charge's energy", "tab:blue", None),
    ("liner_energy_change", "change of the liner's energy", "tab:cyan", None),
    ("residual", "residual", "white", "///"),
)
BAR_WIDTH = 0.36


def energy_entries(h5):
    """The number of revolutions in /energy (0 without it)."""
    if "energy/drive_work" not in h5:
        return 0
    return int(np.asarray(h5["energy/drive_work"][()]).size)


def draw_balance(ax, x, drive, terms, liner_work, f, unit):
    """Drive work (left bars) against its stacked terms (right bars) and the liner work."""
    n = len(x)
    width = BAR_WIDTH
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


def draw_relative_residual(ax, x, relative):
    """Residual / drive work per revolution, in percent; red beyond 5%."""
    if relative is not None:
        pct = 100.0 * relative
        ax.bar(x, pct, 0.5, color=np.where(np.abs(pct) > 5, "tab:red", "0.5"))
        for xi, v in zip(x, pct):
            if math.isfinite(v):
                ax.annotate("%.2f %%" % v, (xi, v), textcoords="offset points",
                            xytext=(0, 3 if v >= 0 else -10), ha="center", fontsize=8)
        ax.axhline(0.0, color="0.2", lw=0.7)
        ax.margins(y=0.3)
    else:
        ax.text(0.5, 0.5, "no residual in the file", transform=ax.transAxes, ha="center", va="center")
    ax.set_ylabel("residual / drive work [%]", fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    ax.set_xticks(x)
    ax.set_xlabel("revolution")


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

    fig, (ax, ax_r) = plt.subplots(2, 1, figsize=(max(8, 1.2 * n + 5), 7.5), sharex=True,
                                   gridspec_kw={"height_ratios": [3, 1]})
    draw_balance(ax, x, drive, terms, liner_work, f, unit)
    if relative is None:
        with np.errstate(divide="ignore", invalid="ignore"):
            resid = terms[-1][0]
            relative = resid / drive if resid is not None else None
    draw_relative_residual(ax_r, x, relative)
    return save_figure(fig, h5, path, out_dir, "energy.png")
