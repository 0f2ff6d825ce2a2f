"""What every figure uses: reading datasets and attributes of the result file, converting
units, the footer naming the file and the build, and saving a figure."""

import math
import os
import sys

import h5py
import matplotlib.pyplot as plt
import numpy as np

PROG = "plot_run.py"  # the prefix of every message


class InputError(Exception):
    """The result file or a required part of it is missing (exit code 2)."""


def warn(message):
    """A message on stderr that does not stop the plotting."""
    sys.stderr.write("%s: %s\n" % (PROG, message))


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


def is_group(h5, name):
    return name in h5 and isinstance(h5[name], h5py.Group)


def liner_kind(h5):
    if "case" not in h5:
        return ""
    return (attr(h5["case"], "liner", "") or "").strip().lower()


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


# --------------------------------------------------------------------------
# Units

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
            warn("unknown unit '%s' of '/%s': taken as %s" % (src, name, base_dst))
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


# --------------------------------------------------------------------------
# Revolutions


def revolution_times(time, rev, count):
    """Start and end times of completed revolutions 1..count."""
    r0 = rev[0]
    marks = r0 + np.arange(count + 1)
    if len(rev) > 1 and np.all(np.diff(rev) >= 0):
        return np.interp(marks, rev, time)
    # Not monotonic (should not happen): spread evenly over the run.
    return np.linspace(time[0], time[-1], count + 1)


# --------------------------------------------------------------------------
# Styling and saving

DPI = 130


def colour_cycle():
    return plt.rcParams["axes.prop_cycle"].by_key()["color"]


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


def save_figure(fig, h5, path, out_dir, name):
    """Footer, tight layout above it, out_dir/name written and the figure closed; the path."""
    footer(fig, h5, path)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    target = os.path.join(out_dir, name)
    fig.savefig(target, dpi=DPI)
    plt.close(fig)
    return target
