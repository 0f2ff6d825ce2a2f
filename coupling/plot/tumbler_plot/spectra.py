"""spectra.png: the collision energy spectra (normal and shear), collisions per bin and the
share of the energy per bin, per pair type."""

import h5py
import matplotlib.pyplot as plt
import numpy as np

from .common import InputError, array, attr, colour_cycle, need, save_figure


def bin_values(g, name, nbins):
    """/spectra/<pair>/name as floats, zeros when missing or of the wrong length."""
    if name in g:
        v = np.asarray(g[name][()], dtype=float).reshape(-1)
        if len(v) == nbins:
            return v
    return np.zeros(nbins)


def draw_pair(ax, share_ax, g, pair, component, centres, colour):
    """One pair's counts (solid) and energy shares (dashed); its legend line and its largest count
    (None without collisions)."""
    nbins = len(centres)
    count = bin_values(g, component + "_count", nbins)
    energy = bin_values(g, component + "_energy", nbins)
    total_e = attr(g, "total_%s_energy_J" % component)
    if total_e is None:
        total_e = float(energy.sum())
    n_total = float(count.sum())
    e_sum = float(energy.sum())
    share = 100.0 * energy / e_sum if e_sum > 0 else np.zeros(nbins)

    if n_total <= 0:
        line, = ax.plot([], [], "o-", color=colour, ms=3.5, lw=1.5)
        line.set_label("%s: no collisions" % pair)
        return line, None
    c = np.where(count > 0, count, np.nan)
    line, = ax.plot(centres, c, "o-", color=colour, ms=3.5, lw=1.5)
    share_ax.plot(centres, np.where(share > 0, share, np.nan), "--", color=colour, lw=1.3)
    label = "%s: %.3g collisions, %.3g J" % (pair, n_total, total_e)
    if component == "normal":
        useful = attr(g, "useful_share")
        if useful is not None:
            label += ", useful %.1f %%" % (100.0 * useful)
    line.set_label(label)
    return line, float(count.max())


def draw_component(ax, sp, pairs, component, edges, centres, threshold):
    """The spectrum of one component (normal or shear) over all pairs."""
    share_ax = ax.twinx()
    colours = colour_cycle()
    handles = []
    any_counts = False
    max_count = 0.0
    for i, pair in enumerate(pairs):
        line, largest = draw_pair(ax, share_ax, sp[pair], pair, component, centres, colours[i % len(colours)])
        if largest is not None:
            any_counts = True
            max_count = max(max_count, largest)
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


def plot_spectra(h5, path, out_dir):
    sp = need(h5, "spectra")
    edges = array(h5, "spectra/bin_edges")
    if edges.ndim != 1 or len(edges) < 2:
        raise InputError("%s: /spectra/bin_edges needs at least 2 edges" % path)
    centres = np.sqrt(np.clip(edges[:-1], 1e-300, None) * np.clip(edges[1:], 1e-300, None))
    threshold = attr(sp, "useful_threshold_J")
    pairs = sorted(k for k in sp.keys() if isinstance(sp[k], h5py.Group))

    fig, axes = plt.subplots(1, 2, figsize=(14, 7.0))
    for component, ax in zip(("normal", "shear"), axes):
        draw_component(ax, sp, pairs, component, edges, centres, threshold)

    title = "Collision energy spectra"
    if threshold is not None:
        title += " (useful impacts: normal energy above %.3g J)" % threshold
    fig.suptitle(title)
    return save_figure(fig, h5, path, out_dir, "spectra.png")
