"""signature_lifter_<k>.png: a sensor lifter's deflection and the charge's force on it against
the lifter's angle, with the features found (toe, shoulder, peaks, S1-S7) and, given a
reference, the pilot mill's measured and modelled angles."""

import math
import re

import matplotlib.pyplot as plt
import numpy as np

from .common import (InputError, attr, finite, is_group, liner_kind, need, optional_values,
                     save_figure, text, values, warn)

SEGMENT_COLOURS = ["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3"]


def sensor_groups(h5):
    """[(k, "lifter_<k>")] of /sensors, sorted by k."""
    if not is_group(h5, "sensors"):
        return []
    out = []
    for name in h5["sensors"].keys():
        m = re.fullmatch(r"lifter_(\d+)", name)
        if m and is_group(h5["sensors"], name):
            out.append((int(m.group(1)), name))
    return sorted(out)


# --------------------------------------------------------------------------
# Reading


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


class Signature:
    """One sensor lifter's by-angle data (deflection in mm, forces in kN at the full length),
    its features and which panels it gets."""

    def __init__(self, h5, k, group):
        base = "sensors/" + group
        g = h5[base]
        lifter = attr(g, "lifter")
        self.lifter = int(round(lifter)) if finite(lifter) else k
        scale = attr(g, "scale_to_full_length")
        self.scale = scale if finite(scale) and scale > 0 else 1.0
        self.ba_name = base + "/by_angle"
        need(h5, self.ba_name)
        self.angle = values(h5, self.ba_name + "/angle_deg", "deg")
        n = len(self.angle)
        self.deflection = angle_stats(h5, self.ba_name, "deflection", "mm", n)
        self.force = angle_stats(h5, self.ba_name, "contact_force", "kN", n, self.scale)
        self.section = angle_stats(h5, self.ba_name, "section_force_tangential", "kN", n, self.scale)
        self.feats = read_features(h5, base)
        self.rigid = liner_kind(h5) == "rigid"
        d = self.deflection
        zero_deflection = d is not None and not np.any(np.nan_to_num(np.concatenate([d.mean, d.min, d.max])) != 0)
        self.show_deflection = d is not None and d.any() and not self.rigid and not zero_deflection
        self.show_force = self.force is not None and self.force.any()
        ba = h5[self.ba_name]
        self.first_revolution = attr(ba, "first_revolution")
        self.revolutions_used = attr(ba, "revolutions_used")

    def found(self):
        return self.feats is not None and self.feats["found"]

    def rows(self):
        return [r for r, on in (("deflection", self.show_deflection), ("force", self.show_force)) if on]


# --------------------------------------------------------------------------
# Drawing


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


def signature_axes(sig):
    """The figure with a deflection panel above a force panel (either may be left out); its axes
    and {row: axes}."""
    rows = sig.rows()
    heights = [3, 2] if len(rows) == 2 else [1]
    fig, axes = plt.subplots(len(rows), 1, figsize=(14, 9.0 if len(rows) == 2 else 5.8), sharex=True,
                             gridspec_kw={"height_ratios": heights})
    axes = np.atleast_1d(axes)
    return fig, axes, dict(zip(rows, axes))


def draw_deflection_panel(ax, sig):
    draw_angle_stats(ax, sig.angle, sig.deflection, "tab:blue", "deflection")
    ax.axhline(0.0, color="0.3", lw=0.6)
    ax.set_ylabel("lifter deflection, tip - base [mm]\n(tangential; + along the rotation)")


def draw_force_panel(ax, sig, reference):
    draw_angle_stats(ax, sig.angle, sig.force, "tab:green", "contact force")
    if sig.section is not None and sig.section.any():
        ax.plot(sig.angle, sig.section.mean, color="tab:purple", lw=1.0, ls="-.",
                label="section force behind the lifter, tangential (mean)")
    ax.axhline(0.0, color="0.3", lw=0.6)
    ax.set_ylabel("force on the lifter [kN]\n(full length, slice x %.3g)" % sig.scale)
    if reference is not None:
        force = reference.model_peak_force_kN
        ax.axhline(force.value, color="0.25", ls=":", lw=1.3,
                   label="LS-DYNA SPH-FEM peak lifter force %s kN" % force.text("%.1f"))


def draw_segments(axes, feats):
    """S1..S7 shaded on every panel and labelled above the top one."""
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


def draw_toe_and_shoulder(axes, feats):
    for key, name, colour in (("toe_deg", "toe", "tab:red"), ("shoulder_deg", "shoulder", "tab:orange")):
        value = feats[key]
        if finite(value):
            for j, ax in enumerate(axes):
                ax.axvline(value, color=colour, lw=1.6,
                           label="%s %.1f° (Tumbler)" % (name, value) if j == 0 else None)


def draw_peaks(ax_of, sig):
    """The peaks, on the panel of the signal the features were found on, and that signal's
    baseline."""
    feats = sig.feats
    target = "force" if feats["series"].startswith("contact_force") and sig.show_force else \
        ("deflection" if sig.show_deflection else "force")
    curve = sig.deflection.mean if target == "deflection" else sig.force.mean
    ax = ax_of[target]
    angle = sig.angle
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
    if feats["series"] == "deflection" and sig.show_deflection and finite(feats["baseline"]):
        ax_of["deflection"].axhline(1e3 * feats["sign"] * feats["baseline"], color="0.45", lw=0.8, ls="-.",
                                    label="baseline of the signal")


def draw_not_found(ax, feats):
    ax.text(0.5, 0.5, "features not found" + (": " + feats["message"] if feats["message"] else ""),
            transform=ax.transAxes, ha="center", va="center", color="tab:red", fontsize=10,
            bbox=dict(facecolor="white", edgecolor="tab:red", alpha=0.9))


def angle_list(angles):
    return ", ".join("%s %s°" % (name, figure.text("%.0f")) for name, figure in angles)


def draw_reference_angles(axes, reference):
    """The measured angles dashed, the LS-DYNA SPH-FEM model's dotted, on every panel."""
    measured = "measured (pilot mill): " + angle_list(reference.measured_angles)
    model = "LS-DYNA SPH-FEM model: " + angle_list(reference.model_angles)
    for j, ax in enumerate(axes):
        for i, (_, figure) in enumerate(reference.measured_angles):
            ax.axvline(figure.value, color="black", ls="--", lw=1.1, alpha=0.85,
                       label=measured if j == 0 and i == 0 else None)
        for i, (_, figure) in enumerate(reference.model_angles):
            ax.axvline(figure.value, color="0.25", ls=":", lw=1.4,
                       label=model if j == 0 and i == 0 else None)


def finish_axes(axes):
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    axes[-1].set_xlim(0, 360)
    axes[-1].set_xticks(np.arange(0, 361, 30))
    axes[-1].set_xlabel("lifter angle [deg]: 0 at 9 o'clock, growing with the rotation\n"
                        "(90 = bottom, 180 = 3 o'clock, 270 = top)")


def signature_title(sig):
    title = "Lifter %d signature" % sig.lifter
    used, first = sig.revolutions_used, sig.first_revolution
    if finite(used):
        title += ": %d revolution%s" % (int(round(used)), "" if int(round(used)) == 1 else "s")
        if finite(first):
            title += " from revolution %d on" % int(round(first))
    if sig.feats is not None and sig.feats["signal"]:
        title += "; features of %s" % sig.feats["signal"]
    if not sig.show_deflection and sig.deflection is not None:
        title += "\n(rigid liner: no deflection; the contact force only)" if sig.rigid else \
            "\n(deflection zero throughout: the contact force only)"
    return title


def draw_feature_notes(ax, feats):
    """Peak spacing, noise and the message of the features, beside the bottom panel."""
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
        ax.text(1.01, 0.0, "\n".join(extra), transform=ax.transAxes, ha="left", va="bottom",
                fontsize=8, color="0.2")


def plot_signature(h5, path, out_dir, k, group, reference):
    """The signature of /sensors/<group>; reference: a PilotReference or None. None (said on
    stderr) when the lifter has neither deflection nor force by angle."""
    sig = Signature(h5, k, group)
    if not sig.show_deflection and not sig.show_force:
        warn("/%s has neither deflection nor contact force by angle: no signature plot" % sig.ba_name)
        return None

    fig, axes, ax_of = signature_axes(sig)
    if sig.show_deflection:
        draw_deflection_panel(ax_of["deflection"], sig)
    if sig.show_force:
        draw_force_panel(ax_of["force"], sig, reference)
    if sig.found():
        draw_segments(axes, sig.feats)
        draw_toe_and_shoulder(axes, sig.feats)
        draw_peaks(ax_of, sig)
    elif sig.feats is not None:
        draw_not_found(axes[0], sig.feats)
    if reference is not None:
        draw_reference_angles(axes, reference)

    finish_axes(axes)
    axes[0].set_title(signature_title(sig), pad=30 if sig.found() else 6)
    if sig.found():
        draw_feature_notes(axes[-1], sig.feats)
    return save_figure(fig, h5, path, out_dir, "signature_lifter_%d.png" % k)
