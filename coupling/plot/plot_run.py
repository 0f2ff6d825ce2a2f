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
                      The figures come from reference/pilot_mill.json beside this
                      folder (a build or an installation: share/tumbler/plot and
                      share/tumbler/reference), else from
                      ../../validation/reference/pilot_mill.json (the source tree:
                      coupling/plot); without either the signatures are drawn
                      without them, said on stderr.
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

The figures are drawn by the package tumbler_plot beside this file, one module
per figure; its docstring gives the HDF5 layout read and the conventions of the
plots. This script finds the package relative to its own file, so it runs the
same from the source tree, a build or an installation.
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ beside the package (source tree, installed copy)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import tumbler_plot  # noqa: E402,F401  (selects the file-only matplotlib backend)

try:
    import h5py  # noqa: E402,F401
except ImportError:  # pragma: no cover - depends on the interpreter
    sys.stderr.write("plot_run.py: h5py is not available; run with /usr/bin/python3\n")
    sys.exit(2)

from tumbler_plot.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
