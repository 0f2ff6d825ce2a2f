#!/usr/bin/python3
"""The dry and the wet run of one mill side by side: net power (full length), the pulp's share of
it, the charge's toe and shoulder, the pulp's toe and shoulder and where it is, and the dissipated
energy of the collisions by pair.

    compare_wet_dry.py DRY.h5 WET.h5
"""
import sys

import h5py
import numpy as np


def attr(f, group, name, default=float("nan")):
    return float(f[group].attrs[name]) if group in f and name in f[group].attrs else default


def spectra(f):
    out = {}
    if "spectra" not in f:
        return out
    for pair, g in f["spectra"].items():
        if isinstance(g, h5py.Group):
            out[pair] = (float(g.attrs.get("total_normal_energy_J", 0.0)),
                         float(np.sum(g["normal_count"][()])) if "normal_count" in g else 0.0)
    return out


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    try:
        dry, wet = h5py.File(argv[1], "r"), h5py.File(argv[2], "r")
    except OSError as e:
        print(f"compare_wet_dry.py: {e}", file=sys.stderr)
        return 2
    if "slurry" not in wet:
        print(f"compare_wet_dry.py: {argv[2]} has no /slurry (not a wet run)", file=sys.stderr)
        return 2
    rows = [("net power, full length [kW]", attr(dry, "power", "mean_net_power_W") / 1e3,
             attr(wet, "power", "mean_net_power_W") / 1e3),
            ("charge toe [deg]", attr(dry, "charge_field", "toe_angle_deg"),
             attr(wet, "charge_field", "toe_angle_deg")),
            ("charge shoulder [deg]", attr(dry, "charge_field", "shoulder_angle_deg"),
             attr(wet, "charge_field", "shoulder_angle_deg"))]
    p = wet["slurry/power"][()] if "slurry/power" in wet else np.array([])
    scale = attr(wet, "power", "full_length_m") / attr(wet, "power", "slice_length_m")
    pulp_kw = float(np.mean(p[len(p) // 2:])) * scale / 1e3 if len(p) else float("nan")
    print("| | dry | wet |")
    print("|---|---|---|")
    for name, a, b in rows:
        print(f"| {name} | {a:.2f} | {b:.2f} |")
    print(f"| the pulp's power, full length [kW] (second half of its samples) | | {pulp_kw:.3f} |")
    for name, key in [("pulp toe [deg]", "toe_angle_deg"), ("pulp shoulder [deg]",
                      "shoulder_angle_deg"), ("pulp in the bed (share)", "bed_share"),
                      ("pulp in the dilute charge (share)", "dilute_share"),
                      ("pulp beyond the charge, the pool (share)", "pool_share"),
                      ("the bed's voids filled (at rest: Void filling)", "bed_saturation")]:
        print(f"| {name} | | {attr(wet, 'slurry/field', key):.2f} |")
    sd, sw = spectra(dry), spectra(wet)
    for pair in sorted(set(sd) | set(sw)):
        ed, nd = sd.get(pair, (0.0, 0.0))
        ew, nw = sw.get(pair, (0.0, 0.0))
        if nd == 0 and nw == 0:
            continue
        print(f"| {pair}: dissipated normal energy [J] (collisions) | {ed:.4g} ({nd:.0f}) | "
              f"{ew:.4g} ({nw:.0f}) |")
    print("One realisation each over Mill/Revolutions: a feature's difference is read against "
          "the charge's run-to-run spread (docs/validation.md), not as significant alone.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
