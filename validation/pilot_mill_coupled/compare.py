#!/usr/bin/python3
"""Pilot-mill coupled validation: compares the two-way coupled run with the deformable rubber
liner and the same case with a rigid liner against the pilot mill's published figures
(validation/reference/pilot_mill.json: the measurements and the LS-DYNA SPH-FEM model) and the
two power estimates of the rigid validation.

    compare.py DEFORMABLE.h5 RIGID.h5 [--out DIR] [--lifter K]

Prints every number it compares, writes the same text to DIR/last_result.txt and draws
DIR/validation.png (the deformable and rigid signatures with the measured angles). Exit code
0 when the checks below pass, 1 when one fails, 2 on missing or unreadable input (a missing
file, or a missing /power, /charge_field or, in the deformable run, /sensors/lifter_K, or the
reference).

The table: feature | measured | LS-DYNA SPH-FEM | Tumbler deformable | Tumbler rigid, with
  - toe, shoulder, largest peak and peak spacing of the lifter signature (the features the
    run found, /sensors/lifter_K/features; which signal they were found on is printed),
  - the peak contact force on the lifter scaled to 1.22 m: the largest over the angle of
    contact_force_mean * scale_to_full_length, and the largest single sample of the
    revolutions the signature used (from revolution first_revolution on),
  - the full-length net power (/power mean_net_power_W) against the estimates,
  - the toe and shoulder of the time-averaged charge (/charge_field), as the rigid validation
    reports them.
K is the first sensor lifter in the file unless --lifter is given (the case instruments every lifter;
the features over all their passages, with their spread, are printed beside).

Checks, each with its verdict in the table's last column:
  - /case liner is "deformable" in the first file and "rigid" in the second;
  - the deformable run found the signature's features;
  - the deformable run's lifter-signature features against the measured ones, each within its
    band (FEATURE_BANDS: toe +-3 deg, shoulder +-6, largest peak +-5, peak spacing +-3): the
    agreement a signature must reach before a liner design is judged by it;
  - each run's net power lies in the band of the two estimates widened by 25% (as the
    rigid validation checks).
Printed, not checked: the peak force against LS-DYNA's ~8.0 kN (its peaks were higher than
measured), the charge field's toe and shoulder, and the energy balance of each revolution
(/energy).
"""

import argparse
import importlib.util
import math
import os
import sys



# The lifter signature's features, their /sensors/lifter_K/features key, and the band [deg] within
# which the deformable run's value must lie of the measured one.
FEATURE_BANDS = (("toe", "toe_deg", 3.0), ("shoulder", "shoulder_deg", 6.0),
                 ("largest peak", "largest_peak_deg", 5.0), ("peak spacing", "peak_spacing_deg", 3.0))


def feature_verdict(value, measured, band):
    """'PASS (-1.2 of +-3)' or 'FAIL (-5.6 of +-3)', or 'FAIL (not found)'; and whether it passed."""
    if value is None:
        return "FAIL (not found)", False
    diff = value - measured
    ok = abs(diff) <= band
    return "%s (%+.1f of +-%g)" % ("PASS" if ok else "FAIL", diff, band), ok


class InputError(Exception):
    """A result file or a part of it that the comparison needs is missing (exit code 2)."""


def rigid_compare():
    """The rigid validation's compare.py as a module: the power estimates and the reader of the
    reference (../reference/pilot_mill.json, the same file from either script's folder)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pilot_mill_rigid", "compare.py")
    spec = importlib.util.spec_from_file_location("pilot_mill_rigid_compare", path)
    module = importlib.util.module_from_spec(spec)
    sys.dont_write_bytecode = True  # no __pycache__ in the source tree
    spec.loader.exec_module(module)
    return module


def rigid_estimates(rigid, pilot):
    """Morrell's C-model and the torque-arm estimate (35 and 45 degrees), full length [kW]."""
    D, L, J, phi, rho = pilot.D, pilot.L, pilot.J, pilot.phi, pilot.rho_charge_t_m3
    p_morrell = rigid.morrell_c_model(D, L, J, phi, rho)[0]
    arm = [rigid.torque_arm(D, L, J, phi, rho * 1e3, al)[0] for al in (35.0, 45.0)]
    return p_morrell, arm


def text(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    return str(value)


def number(attrs, key):
    """A finite float attribute, else None."""
    if key not in attrs:
        return None
    try:
        value = float(attrs[key])
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def case_entries(case_text):
    """{"Subsection/Entry": value} of a deal.II case file's `set` lines (comments dropped)."""
    entries, path = {}, []
    for raw in case_text.splitlines():
        line = raw.split("#", 1)[0].strip()
        words = line.split(None, 1)
        if not words:
            continue
        if words[0] == "subsection" and len(words) == 2:
            path.append(words[1].strip())
        elif words[0] == "end" and path:
            path.pop()
        elif words[0] == "set" and len(words) == 2 and "=" in words[1]:
            key, value = words[1].split("=", 1)
            entries["/".join(path + [key.strip()])] = value.strip()
    return entries


def read(path, lifter, need_sensor):
    import h5py
    import numpy as np

    if not os.path.isfile(path):
        hint = " (the run did not finish: only %s.partial exists)" % path if os.path.isfile(path + ".partial") else ""
        raise InputError("missing %s%s" % (path, hint))
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise InputError("cannot open %s as HDF5: %s" % (path, exc))
    with f:
        for name in ("power", "charge_field", "power/revolution_mean"):
            if name not in f:
                raise InputError("%s: '/%s' is missing" % (path, name))
        r = {"path": path}
        case = f["case"].attrs if "case" in f else {}
        r["liner"] = text(case["liner"]).strip().lower() if "liner" in case else None
        r["particles"] = int(case["particles"]) if "particles" in case else None
        r["case"] = case_entries(text(f["case/parameters"][()])) if "case/parameters" in f else {}
        r["dt"] = number(case, "time_step_s")
        r["power_kW"] = number(f["power"].attrs, "mean_net_power_W")
        r["power_kW"] = r["power_kW"] / 1e3 if r["power_kW"] is not None else None
        r["revolution_mean_kW"] = [p / 1e3 for p in f["power/revolution_mean"][()]]
        r["cf_toe"] = number(f["charge_field"].attrs, "toe_angle_deg")
        r["cf_shoulder"] = number(f["charge_field"].attrs, "shoulder_angle_deg")

        # The sensor lifter.
        lifters = sorted(int(n[len("lifter_"):]) for n in (f["sensors"].keys() if "sensors" in f else [])
                         if n.startswith("lifter_") and n[len("lifter_"):].isdigit())
        k = lifter if lifter is not None else (lifters[0] if lifters else 0)
        base = "sensors/lifter_%d" % k
        r["lifter"] = k
        r["sensor"] = base in f
        if not r["sensor"]:
            if need_sensor:
                raise InputError("%s: '/%s' is missing (sensor lifters in the file: %s)"
                                 % (path, base, ", ".join(map(str, lifters)) or "none"))
        else:
            g = f[base]
            scale = number(g.attrs, "scale_to_full_length") or 1.0
            r["scale"] = scale
            ba = base + "/by_angle"
            if ba not in f or ba + "/angle_deg" not in f:
                raise InputError("%s: '/%s/angle_deg' is missing" % (path, ba))
            r["angle"] = np.asarray(f[ba + "/angle_deg"][()], dtype=float)
            for q in ("deflection", "contact_force"):
                for s in ("mean", "spread", "min", "max"):
                    name = "%s/%s_%s" % (ba, q, s)
                    r["%s_%s" % (q, s)] = np.asarray(f[name][()], dtype=float) if name in f else None
            first = number(f[ba].attrs, "first_revolution")
            used = number(f[ba].attrs, "revolutions_used")
            r["first_revolution"] = int(round(first)) if first is not None else None
            r["revolutions_used"] = int(round(used)) if used is not None else None

            # Peak force: over the angle of the mean, and the largest sample of the revolutions used.
            mean = r["contact_force_mean"]
            r["peak_mean_kN"] = r["peak_mean_deg"] = r["peak_sample_kN"] = r["peak_sample_deg"] = None
            if mean is not None and np.isfinite(mean).any():
                i = int(np.nanargmax(mean))
                r["peak_mean_kN"] = float(mean[i]) * scale / 1e3
                r["peak_mean_deg"] = float(r["angle"][i])
            if base + "/contact_force" in f and base + "/revolution" in f and base + "/angle_deg" in f:
                force = np.asarray(f[base + "/contact_force"][()], dtype=float)
                rev = np.asarray(f[base + "/revolution"][()], dtype=float)
                ang = np.asarray(f[base + "/angle_deg"][()], dtype=float)
                n = min(len(force), len(rev), len(ang))
                force, rev, ang = force[:n], rev[:n], ang[:n]
                sel = np.isfinite(force)
                if r["first_revolution"] is not None:
                    sel &= np.floor(rev) >= r["first_revolution"]
                    if r["revolutions_used"]:
                        sel &= np.floor(rev) < r["first_revolution"] + r["revolutions_used"]
                if sel.any():
                    i = int(np.argmax(np.where(sel, force, -np.inf)))
                    r["peak_sample_kN"] = float(force[i]) * scale / 1e3
                    r["peak_sample_deg"] = float(ang[i])
            elif r["contact_force_max"] is not None and np.isfinite(r["contact_force_max"]).any():
                i = int(np.nanargmax(r["contact_force_max"]))
                r["peak_sample_kN"] = float(r["contact_force_max"][i]) * scale / 1e3
                r["peak_sample_deg"] = float(r["angle"][i])

            ft = base + "/features"
            feats = {"found": False, "signal": "", "message": ""}
            if ft in f:
                a = f[ft].attrs
                feats["found"] = bool(number(a, "found"))
                feats["signal"] = text(a["signal"]) if "signal" in a else ""
                feats["message"] = text(a["message"]) if "message" in a else ""
                for key in ("toe_deg", "shoulder_deg", "largest_peak_deg", "peak_spacing_deg"):
                    feats[key] = number(a, key)
                feats["peaks"] = [float(x) for x in f[ft + "/peak_deg"][()]] if ft + "/peak_deg" in f else []
            elif need_sensor:
                raise InputError("%s: '/%s' is missing" % (path, ft))
            r["features"] = feats
            # Every sensor lifter's passages together (Sensors/Lifters = all): the features'
            # spread over passages.
            r["passages"] = None
            if "sensors/passages" in f:
                a = f["sensors/passages"].attrs
                r["passages"] = {k: number(a, k) for k in a.keys() if k not in ("signal", "message")}

        r["energy"] = None
        if "energy/drive_work" in f and len(f["energy/drive_work"][()]):
            e = {name: [float(x) for x in f["energy/" + name][()]] for name in
                 ("drive_work", "contact_dissipation", "rubber_dissipation", "charge_energy_change",
                  "liner_energy_change", "liner_work", "residual", "relative_residual") if "energy/" + name in f}
            r["energy"] = e
        r["max_von_mises_MPa"] = None
        if "liner_stress/max_von_mises" in f:
            v = np.asarray(f["liner_stress/max_von_mises"][()], dtype=float)
            if np.isfinite(v).any():
                r["max_von_mises_MPa"] = float(np.nanmax(v)) / 1e6
    return r


def feature(r, key):
    if not r.get("sensor") or not r["features"]["found"]:
        return None
    return r["features"].get(key)


def cell(value, fmt="%.1f"):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return fmt % value if not isinstance(value, str) else value


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("deformable", help="result.h5 of the run with Coupling/Liner = deformable")
    ap.add_argument("rigid", help="result.h5 of the same case with Coupling/Liner = rigid")
    ap.add_argument("--out", default=".", help="folder for last_result.txt and validation.png")
    ap.add_argument("--lifter", type=int, default=None, help="sensor lifter (default: the first in the file)")
    a = ap.parse_args()
    try:
        d = read(a.deformable, a.lifter, need_sensor=True)
        r = read(a.rigid, a.lifter if a.lifter is not None else d["lifter"], need_sensor=False)
    except InputError as exc:
        print("compare.py: %s" % exc)
        return 2
    except ImportError as exc:
        print("compare.py: %s (run with /usr/bin/python3)" % exc)
        return 2

    rigid = rigid_compare()
    pilot = rigid.load_reference()
    if pilot is None:
        return 2
    measured = {k: f.value for k, f in pilot.measured.items()}
    ls_dyna = {k: f.value for k, f in pilot.ls_dyna.items()}
    p_morrell, arm = rigid_estimates(rigid, pilot)
    lines = []
    out = lines.append

    out("Pilot mill, two-way coupled: %s, graded 10/20/30 mm steel" % pilot.mill_text())
    rubber = ["%s %s" % (label, d["case"].get("Rubber/" + key, "default"))
              for label, key in (("model", "Model"), ("mu", "Shear modulus"), ("nu", "Poisson's ratio"),
                                 ("f", "Blatz-Ko f"))]
    out("  deformable liner, rubber as the case file sets it: %s; rigid: the same surface, undeformed"
        % ", ".join(rubber))
    for name, x in (("deformable", d), ("rigid", r)):
        desc = ["%s" % x["path"]]
        if x["particles"] is not None:
            desc.append("particles %d" % x["particles"])
        if x["dt"] is not None:
            desc.append("dt %.3e s" % x["dt"])
        if x.get("sensor"):
            desc.append("sensor lifter %d" % x["lifter"])
            if x.get("revolutions_used") is not None:
                desc.append("signature of %d revolutions from revolution %s on"
                            % (x["revolutions_used"], x["first_revolution"]))
        out("  %s: %s" % (name, ", ".join(desc)))

    failures = []
    rows = []
    for name, key, band in FEATURE_BANDS:
        verdict, ok = feature_verdict(feature(d, key), measured[name], band)
        if not ok:
            failures.append("lifter signature %s %s" % (name, verdict))
        rows.append(("%s, lifter signature [deg]" % name, pilot.measured[name].text(),
                     pilot.ls_dyna[name].text(), cell(feature(d, key)), cell(feature(r, key)), verdict))
    lo = min(p_morrell, arm[0]) * 0.75
    hi = max(p_morrell, arm[1]) * 1.25
    power_ok = {name: x["power_kW"] is not None and lo <= x["power_kW"] <= hi
                for name, x in (("deformable", d), ("rigid", r))}

    def force_cell(x, key, deg_key):
        if not x.get("sensor") or x.get(key) is None:
            return "-"
        return "%.2f at %.1f deg" % (x[key], x[deg_key])

    rows += [
        ("peak lifter force, %.3g m, mean curve [kN]" % pilot.L, "-", pilot.ls_dyna["peak force kN"].text("%.1f"),
         force_cell(d, "peak_mean_kN", "peak_mean_deg"), force_cell(r, "peak_mean_kN", "peak_mean_deg"), "-"),
        ("  largest single sample [kN]", "-", "-",
         force_cell(d, "peak_sample_kN", "peak_sample_deg"), force_cell(r, "peak_sample_kN", "peak_sample_deg"),
         "-"),
        ("net power, full length [kW]", "%.0f-%.0f (est.)" % (min(p_morrell, arm[0]), max(p_morrell, arm[1])), "-",
         cell(d["power_kW"], "%.2f"), cell(r["power_kW"], "%.2f"),
         "%s (band %.2f .. %.2f)" % ("PASS" if all(power_ok.values()) else "FAIL", lo, hi)),
        ("toe, time-averaged charge [deg]", pilot.measured["toe"].text(), pilot.ls_dyna["toe"].text(),
         cell(d["cf_toe"]), cell(r["cf_toe"]), "-"),
        ("shoulder, time-averaged charge [deg]", pilot.measured["shoulder"].text(),
         pilot.ls_dyna["shoulder"].text(), cell(d["cf_shoulder"]), cell(r["cf_shoulder"]), "-"),
    ]
    header = ("feature", "measured", "LS-DYNA SPH-FEM", "Tumbler deformable", "Tumbler rigid",
              "verdict (deformable - measured)")
    widths = [max(len(row[i]) for row in rows + [header]) for i in range(6)]
    fmt_row = lambda row: " | ".join(c.ljust(widths[i]) if i == 0 else c.rjust(widths[i]) for i, c in enumerate(row))
    out("")
    out(fmt_row(header))
    out("-+-".join("-" * w for w in widths))
    for row in rows:
        out(fmt_row(row))
    out("")
    for name, x in (("deformable", d), ("rigid", r)):
        if x.get("sensor"):
            ft = x["features"]
            status = "found" if ft["found"] else "NOT found"
            msg = (": " + ft["message"]) if ft["message"] else ""
            listed = ft.get("peaks", [])
            peaks = "peaks at " + ", ".join("%.1f" % p for p in listed) if len(listed) <= 12 else \
                "%d peaks from %.1f to %.1f" % (len(listed), min(listed), max(listed))
            out("  %s: features %s on %s%s%s" % (name, status, ft["signal"] or "(signal not named)", msg,
                                                  "; " + peaks + " deg" if peaks and ft["found"] else ""))
        else:
            out("  %s: no sensor lifter %d in the file" % (name, x["lifter"]))
    for name, x in (("deformable", d), ("rigid", r)):
        ps = x.get("passages")
        if not ps or not ps.get("passages"):
            continue
        parts = []
        for label, key, _ in FEATURE_BANDS:
            n = int(ps.get(key + "_count") or 0)
            parts.append("%s %s" % (label, "%.1f +- %.1f (%d)" % (ps[key + "_mean"], ps[key + "_spread"], n)
                                    if n > 1 else "-"))
        out("  %s, over %d passages of %d lifters (mean +- spread, passages where found): %s deg"
            % (name, int(ps["passages"]), int(ps["lifters"]), ", ".join(parts)))
    out("  angles: 0 at 9 o'clock, growing with the rotation; the measured toe/shoulder are the lifter "
        "signal's, also set against the charge field's")
    out("  largest single sample: the largest contact_force sample of the revolutions the signature used, x %s"
        % ("%.4g" % d["scale"] if d.get("scale") else "scale_to_full_length"))
    out("Power estimates (full length): Morrell C-model %.2f kW; torque arm, dynamic angle of repose 35-45 deg: "
        "%.2f .. %.2f kW" % (p_morrell, arm[0], arm[1]))
    for name, x in (("deformable", d), ("rigid", r)):
        revs = ", ".join("%.2f" % p for p in x["revolution_mean_kW"])
        out("  %s: net power %s kW (per revolution: %s)" % (name, cell(x["power_kW"], "%.2f"), revs))
    if d["power_kW"] is not None and r["power_kW"] is not None and r["power_kW"] != 0:
        out("  deformable / rigid power: %+.2f%%" % (100 * (d["power_kW"] / r["power_kW"] - 1)))
    for name, x in (("deformable", d), ("rigid", r)):
        for what, key, ref in (("toe", "toe_deg", "toe"), ("shoulder", "shoulder_deg", "shoulder")):
            v = feature(x, key)
            if v is not None:
                out("  %s %s - measured: %+.1f deg (- LS-DYNA: %+.1f deg)" % (name, what, v - measured[ref],
                                                                               v - ls_dyna[ref]))
    if feature(d, "toe_deg") is not None and feature(r, "toe_deg") is not None:
        out("  deformable - rigid: toe %+.1f deg, shoulder %s deg" % (
            feature(d, "toe_deg") - feature(r, "toe_deg"),
            cell(None if feature(d, "shoulder_deg") is None or feature(r, "shoulder_deg") is None
                 else feature(d, "shoulder_deg") - feature(r, "shoulder_deg"), "%+.1f")))
    if d["max_von_mises_MPa"] is not None:
        out("  deformable liner: largest von Mises stress %.3g MPa" % d["max_von_mises_MPa"])
    for name, x in (("deformable", d), ("rigid", r)):
        e = x["energy"]
        if e and "relative_residual" in e:
            rel = ", ".join("%.2f%%" % (100 * v) for v in e["relative_residual"])
            out("  %s energy balance, residual / drive work per revolution: %s" % (name, rel))

    if d["liner"] != "deformable":
        failures.append("%s: /case liner is %s, not deformable" % (a.deformable, d["liner"] or "missing"))
    if r["liner"] != "rigid":
        failures.append("%s: /case liner is %s, not rigid" % (a.rigid, r["liner"] or "missing"))
    if not d["features"]["found"]:
        failures.append("the deformable run found no signature features (%s)" % (d["features"]["message"] or "no message"))
    out("Power band (estimates widened by 25%%): %.2f .. %.2f kW" % (lo, hi))
    for name, x in (("deformable", d), ("rigid", r)):
        if not power_ok[name]:
            failures.append("%s net power %s kW outside the estimates' band" % (name, cell(x["power_kW"], "%.2f")))

    try:
        out("wrote %s" % plot(d, r, a.out, p_morrell, arm, pilot))
    except ImportError:
        out("(matplotlib missing: no plot)")
    out("FAIL: " + "; ".join(failures) if failures else "PASS")

    report = "\n".join(lines) + "\n"
    sys.stdout.write(report)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "last_result.txt"), "w") as fh:
        fh.write(report)
    return 1 if failures else 0


def plot(d, r, out_dir, p_morrell, arm, pilot):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    measured, model = pilot.measured, pilot.ls_dyna
    fig = plt.figure(figsize=(15, 9))
    grid = fig.add_gridspec(2, 2, width_ratios=[2.2, 1], hspace=0.35, wspace=0.25)
    ax_d = fig.add_subplot(grid[0, 0])
    ax_f = fig.add_subplot(grid[1, 0], sharex=ax_d)
    ax_a = fig.add_subplot(grid[0, 1])
    ax_p = fig.add_subplot(grid[1, 1])
    runs = (("deformable", d, "tab:blue"), ("rigid", r, "tab:red"))

    # Signatures: deflection (only the deformable liner bends) and the force on the lifter.
    drawn = False
    for name, x, colour in runs:
        if not x.get("sensor") or x.get("deflection_mean") is None:
            continue
        m = 1e3 * x["deflection_mean"]
        if not np.any(np.nan_to_num(m) != 0):
            continue
        s = 1e3 * (x["deflection_spread"] if x["deflection_spread"] is not None else np.zeros_like(m))
        ax_d.fill_between(x["angle"], m - s, m + s, color=colour, alpha=0.25, lw=0)
        ax_d.plot(x["angle"], m, color=colour, lw=1.6, label="Tumbler %s: mean ± spread" % name)
        drawn = True
    if not drawn:
        ax_d.text(0.5, 0.5, "no deflection in either run", transform=ax_d.transAxes, ha="center")
    ax_d.set_ylabel("lifter deflection, tip - base [mm]")
    ax_d.set_title("Lifter signature (the rigid liner does not bend: its force only, below)")
    for name, x, colour in runs:
        if not x.get("sensor") or x.get("contact_force_mean") is None:
            continue
        k = x["scale"] / 1e3
        m = k * x["contact_force_mean"]
        s = k * (x["contact_force_spread"] if x["contact_force_spread"] is not None else np.zeros_like(m))
        ax_f.fill_between(x["angle"], m - s, m + s, color=colour, alpha=0.2, lw=0)
        ax_f.plot(x["angle"], m, color=colour, lw=1.4, label="Tumbler %s: mean ± spread" % name)
    peak_force = model["peak force kN"]
    ax_f.axhline(peak_force.value, color="0.25", ls=":", lw=1.3,
                 label="LS-DYNA peak %s kN" % peak_force.text("%.1f"))
    ax_f.set_ylabel("force on the lifter, %.3g m [kN]" % pilot.L)
    ax_f.set_xlabel("lifter angle [deg], 0 at 9 o'clock, growing with the rotation")
    ax_f.set_xlim(0, 360)
    ax_f.set_xticks(np.arange(0, 361, 30))
    measured_label = "measured: toe %s, shoulder %s, peak %s" % tuple(
        measured[key].text() for key in ("toe", "shoulder", "largest peak"))
    model_label = "LS-DYNA: toe %s, shoulder %s" % (model["toe"].text(), model["shoulder"].text())
    for j, ax in enumerate((ax_d, ax_f)):
        for key in ("toe", "shoulder", "largest peak"):
            ax.axvline(measured[key].value, color="black", ls="--", lw=1.1,
                       label=measured_label if key == "toe" else None)
        for key in ("toe", "shoulder"):
            ax.axvline(model[key].value, color="0.3", ls=":", lw=1.3,
                       label=model_label if key == "toe" else None)
        for name, x, colour in runs:
            for key in ("toe_deg", "shoulder_deg"):
                v = feature(x, key)
                if v is not None:
                    ax.axvline(v, color=colour, lw=1.0, alpha=0.8,
                               label="Tumbler %s: toe / shoulder" % name if key == "toe_deg" else None)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7.5, loc="upper right" if j == 1 else "lower right", framealpha=0.9)

    # Angles against the measurement.
    keys = [("toe", "toe_deg", "cf_toe"), ("shoulder", "shoulder_deg", "cf_shoulder"),
            ("largest peak", "largest_peak_deg", None)]
    series = [("LS-DYNA SPH-FEM", [model[k].value for k, _, _ in keys], "0.55", None),
              ("deformable, signature", [feature(d, f) for _, f, _ in keys], "tab:blue", None),
              ("rigid, signature", [feature(r, f) for _, f, _ in keys], "tab:red", None),
              ("deformable, charge field", [d[c] if c else None for _, _, c in keys], "tab:blue", "//"),
              ("rigid, charge field", [r[c] if c else None for _, _, c in keys], "tab:red", "//")]
    width = 0.16
    for i, (label, vals, colour, hatch) in enumerate(series):
        xs = [j + (i - 2) * width for j in range(len(keys))]
        v = [np.nan if x is None else x - measured[k].value for x, (k, _, _) in zip(vals, keys)]
        ax_a.bar(xs, v, width, color=colour if hatch is None else "white", edgecolor=colour, hatch=hatch,
                 label=label)
        for xi, vi in zip(xs, v):
            if math.isfinite(vi):
                ax_a.annotate("%+.1f" % vi, (xi, vi), textcoords="offset points", xytext=(0, 2 if vi >= 0 else -9),
                              ha="center", fontsize=6.5)
    ax_a.axhline(0.0, color="black", lw=1.0)
    ax_a.set_xticks(range(len(keys)))
    ax_a.set_xticklabels(["%s\n(measured %s)" % (k, measured[k].text()) for k, _, _ in keys])
    ax_a.set_ylabel("angle - measured [deg]")
    ax_a.set_title("Angles against the measurement")
    ax_a.legend(fontsize=7, loc="best", framealpha=0.9)
    ax_a.grid(True, axis="y", alpha=0.3)
    ax_a.margins(y=0.2)

    # Power per revolution.
    for name, x, colour in runs:
        revs = np.arange(1, len(x["revolution_mean_kW"]) + 1)
        ax_p.plot(revs, x["revolution_mean_kW"], "o-", color=colour,
                  label="%s: mean %s kW" % (name, cell(x["power_kW"], "%.1f")))
    ax_p.axhline(p_morrell, color="black", ls="--", label="Morrell C-model %.1f kW" % p_morrell)
    ax_p.axhspan(arm[0], arm[1], color="grey", alpha=0.2, label="torque arm, 35-45 deg")
    ax_p.set_xlabel("revolution")
    ax_p.xaxis.get_major_locator().set_params(integer=True)
    ax_p.set_ylabel("net power, %.3g m [kW]" % pilot.L)
    ax_p.set_title("Power draw per revolution")
    ax_p.legend(fontsize=7.5)
    ax_p.grid(True, alpha=0.3)

    fig.suptitle("Pilot mill, J = 25%, 73% critical: deformable against rigid liner, with the measurement")
    os.makedirs(out_dir, exist_ok=True)
    target = os.path.join(out_dir, "validation.png")
    fig.savefig(target, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return target


if __name__ == "__main__":
    sys.exit(main())
