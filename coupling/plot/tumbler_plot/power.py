"""power.png: the drive power against time, the mean of each completed revolution and the
mean net power."""

import math

import matplotlib.pyplot as plt
import numpy as np

from .common import array, attr, need, revolution_times, save_figure


class PowerSeries:
    """The power datasets of the result file, cut to a common length; power in kW."""

    def __init__(self, h5):
        ts = need(h5, "time_series")
        pw = need(h5, "power")
        time = array(h5, "time_series/time")
        self.scaled = "power_full_length" in ts
        power = array(h5, "time_series/power_full_length" if self.scaled else "time_series/power")
        rev = array(h5, "time_series/revolutions") if "revolutions" in ts else None
        self.rev_mean = array(h5, "power/revolution_mean") if "revolution_mean" in pw else np.zeros(0)
        self.mean_w = attr(pw, "mean_net_power_W")
        self.slice_len = attr(pw, "slice_length_m")
        self.full_len = attr(pw, "full_length_m")

        self.n = min(len(time), len(power))
        self.time, power = time[:self.n], power[:self.n]
        self.rev = rev[:self.n] if rev is not None else None
        self.kw = power / 1000.0

    def has_mean(self):
        return self.mean_w is not None and math.isfinite(self.mean_w)


def draw_revolution_means(ax, p):
    edges = revolution_times(p.time, p.rev, len(p.rev_mean))
    means_kw = p.rev_mean / 1000.0
    ax.stairs(means_kw, edges, color="tab:red", lw=2.2, baseline=None,
              label="mean of each revolution")
    mids = 0.5 * (edges[:-1] + edges[1:])
    ax.plot(mids, means_kw, "o", color="tab:red", ms=5)
    if len(p.rev_mean) <= 15:
        for x, y in zip(mids, means_kw):
            ax.annotate("%.3g" % y, (x, y), textcoords="offset points", xytext=(0, 7),
                        ha="center", fontsize=8, color="tab:red")
    if len(p.rev_mean) >= 2:
        ax.axvspan(edges[0], edges[1], color="0.88", lw=0, zorder=0,
                   label="1st revolution (not in the mean)")


def clip_spikes(ax, kw):
    """Keep the means readable when the instantaneous power has large spikes."""
    finite = kw[np.isfinite(kw)]
    if finite.size <= 20:
        return
    lo, hi = np.percentile(finite, [0.5, 99.5])
    span = max(hi - lo, 1e-12)
    lo_all, hi_all = finite.min(), finite.max()
    if hi_all - lo_all > 1.6 * span:
        ax.set_ylim(lo - 0.15 * span, hi + 0.25 * span)
        ax.text(0.995, 0.01, "y axis clipped to the 0.5-99.5 %% range of the samples "
                "(min %.3g, max %.3g kW)" % (lo_all, hi_all),
                transform=ax.transAxes, ha="right", va="bottom", fontsize=7, color="0.35")


def revolution_axis(ax, p):
    """Revolutions on a secondary axis on top, or their count as a note."""
    time, rev = p.time, p.rev
    if rev is not None and p.n > 1 and np.all(np.diff(rev) > 0) and np.all(np.diff(time) > 0):
        sec = ax.secondary_xaxis("top", functions=(lambda t: np.interp(t, time, rev),
                                                   lambda r: np.interp(r, rev, time)))
        sec.set_xlabel("revolutions")
    elif rev is not None and p.n > 0:
        ax.text(0.005, 0.99, "%.2f revolutions in %.3g s" % (rev[-1] - rev[0], time[-1] - time[0]),
                transform=ax.transAxes, ha="left", va="top", fontsize=8)


def power_title(p):
    if not p.has_mean():
        return "Power draw"
    title = "Mean net power draw: %.4g kW" % (p.mean_w / 1000.0)
    if p.full_len:
        title += " (full length %.3g m" % p.full_len
        if p.slice_len:
            title += ", simulated %.3g m" % p.slice_len
        title += ")"
    return title


def plot_power(h5, path, out_dir):
    p = PowerSeries(h5)
    fig, ax = plt.subplots(figsize=(11, 5.5))
    ax.plot(p.time, p.kw, lw=0.6, color="tab:blue", alpha=0.55,
            label="instantaneous" + (" (full length)" if p.scaled else " (simulated slice)"))
    if len(p.rev_mean) and p.rev is not None and p.n > 1:
        draw_revolution_means(ax, p)
    if p.has_mean():
        ax.axhline(p.mean_w / 1000.0, color="black", ls="--", lw=1.2,
                   label="mean net power %.4g kW" % (p.mean_w / 1000.0))
    clip_spikes(ax, p.kw)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("power draw [kW]" + (" (full mill length)" if p.scaled else " (simulated slice)"))
    ax.grid(True, alpha=0.3)
    revolution_axis(ax, p)
    ax.set_title(power_title(p))
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    return save_figure(fig, h5, path, out_dir, "power.png")
