"""The pilot mill's published reference figures, read from reference/pilot_mill.json: the
measured lifter signature and the LS-DYNA SPH-FEM model's, drawn on the lifter signatures."""

import json
import os

from .common import warn

FILE_NAME = "pilot_mill.json"
PLOT_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the folder of plot_run.py


def candidate_paths(plot_dir=PLOT_DIR):
    """Where the file is looked for, in this order: beside the plot folder of a build or an
    installation (share/tumbler/plot and share/tumbler/reference), then in the source tree
    (coupling/plot and validation/reference)."""
    return [os.path.normpath(os.path.join(plot_dir, "..", "reference", FILE_NAME)),
            os.path.normpath(os.path.join(plot_dir, "..", "..", "validation", "reference", FILE_NAME))]


class Figure:
    """One published number; approximate when it was published as 'about' or '~'."""

    def __init__(self, entry):
        self.value = float(entry["value"])
        self.approximate = bool(entry.get("approximate", False))

    def text(self, fmt):
        """The number in fmt, with a leading '~' when approximate."""
        return ("~" if self.approximate else "") + fmt % self.value


def angles(group, keys):
    """[(name, Figure)] for the keys (like "largest_peak_deg", named "largest peak")."""
    return [(key[:-len("_deg")].replace("_", " "), Figure(group[key])) for key in keys]


class PilotReference:
    """The figures the lifter signatures are drawn against: the measured toe, shoulder and
    largest peak, the LS-DYNA SPH-FEM model's toe and shoulder and its peak lifter force
    (full length)."""

    def __init__(self, data):
        measured = data["measured"]
        model = data["ls_dyna_sph_fem"]
        self.measured_angles = angles(measured, ("toe_deg", "shoulder_deg", "largest_peak_deg"))
        self.model_angles = angles(model, ("toe_deg", "shoulder_deg"))
        self.model_peak_force_kN = Figure(model["peak_lifter_contact_force_kN"])


def load_pilot_reference(paths=None):
    """The reference from the first of the paths that exists, or None (said on stderr, not an
    error) when none exists or it cannot be read."""
    paths = candidate_paths() if paths is None else paths
    for path in paths:
        if not os.path.isfile(path):
            continue
        try:
            with open(path, encoding="utf-8") as fh:
                return PilotReference(json.load(fh))
        except KeyError as exc:
            reason = "no entry %s" % exc
        except (OSError, ValueError, TypeError) as exc:
            reason = str(exc)
        warn("cannot read the pilot-mill reference %s (%s): the lifter signatures are drawn without it"
             % (path, reason))
        return None
    warn("no pilot-mill reference (looked for %s): the lifter signatures are drawn without it"
         % " and ".join(paths))
    return None
