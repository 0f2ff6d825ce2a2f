"""The command line of plot_run.py: checks the result file and writes the figures it holds."""

import argparse
import os
import sys

import h5py

from .charge_field import plot_charge_field
from .common import PROG, InputError, is_group, need
from .energy import energy_entries, plot_energy
from .liner_stress import plot_liner_stress
from .power import plot_power
from .reference import load_pilot_reference
from .signature import plot_signature, sensor_groups
from .spectra import plot_spectra
from .wear import plot_wear

REQUIRED_GROUPS = ("time_series", "power", "spectra")


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description="Plot the HDF5 result file of a Tumbler run.")
    parser.add_argument("result", help="the run's result file (HDF5)")
    parser.add_argument("--out", default=None, help="folder for the PNGs (default: the file's folder)")
    parser.add_argument("--reference", choices=("pilot", "none"), default="pilot",
                        help="reference angles drawn on the lifter signatures: the pilot mill's "
                             "measurements and LS-DYNA model (default), or none")
    return parser.parse_args(argv)


def open_result(path):
    """The result file opened for reading; InputError when it is missing or not HDF5."""
    if not os.path.isfile(path):
        hint = " (the run did not finish: only %s.partial exists)" % path \
            if os.path.isfile(path + ".partial") else ""
        raise InputError("%s: no such file%s" % (path, hint))
    try:
        return h5py.File(path, "r")
    except OSError as exc:
        raise InputError("%s: cannot open as HDF5: %s" % (path, exc))


def check_required(h5, path):
    for group in REQUIRED_GROUPS:
        if not is_group(h5, group):
            raise InputError("%s: required group '/%s' is missing" % (path, group))
    need(h5, "time_series/time")
    if "power" not in h5["time_series"] and "power_full_length" not in h5["time_series"]:
        raise InputError("%s: required dataset '/time_series/power' is missing" % path)
    need(h5, "spectra/bin_edges")


def plot_signatures(h5, path, out_dir, reference_choice):
    """One figure per sensor lifter; the pilot mill's reference is read only when drawn."""
    groups = sensor_groups(h5)
    reference = load_pilot_reference() if groups and reference_choice == "pilot" else None
    written = []
    for k, group in groups:
        target = plot_signature(h5, path, out_dir, k, group, reference)
        if target:
            written.append(target)
    return written


def plot_all(h5, path, out_dir, reference_choice):
    """Every figure the file has data for, in a fixed order; their paths."""
    written = [plot_power(h5, path, out_dir), plot_spectra(h5, path, out_dir)]
    if "charge_field" in h5:
        written.append(plot_charge_field(h5, path, out_dir))
    written += plot_signatures(h5, path, out_dir, reference_choice)
    if "wear" in h5:
        written.append(plot_wear(h5, path, out_dir))
    if "liner_stress" in h5:
        written.append(plot_liner_stress(h5, path, out_dir))
    if "energy" in h5 and energy_entries(h5) > 0:
        written.append(plot_energy(h5, path, out_dir))
    return written


def main(argv=None):
    args = parse_arguments(argv)
    path = args.result
    out_dir = args.out if args.out else (os.path.dirname(os.path.abspath(path)) or ".")
    try:
        with open_result(path) as h5:
            check_required(h5, path)
            os.makedirs(out_dir, exist_ok=True)
            written = plot_all(h5, path, out_dir, args.reference)
    except InputError as exc:
        sys.stderr.write("%s: %s\n" % (PROG, exc))
        return 2
    for target in written:
        print(target)
    return 0
