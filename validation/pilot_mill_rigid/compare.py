#!/usr/bin/python3
"""Pilot-mill rigid-liner validation: compares two Tumbler runs (Young's modulus E and 2E)
with the pilot mill's published figures (validation/reference/pilot_mill.json: the
measurements and the LS-DYNA SPH-FEM model) and two power estimates.

    compare.py RESULT_E.h5 RESULT_2E.h5 [--out DIR]

Prints every number it compares and writes validation.png. Exit code 0 when the checks
below pass, 1 when one fails, 2 on missing input (a result file or the reference).

Checks:
  - doubling E moves the full-length net power by less than 2% and toe/shoulder by less
    than 2% (of the angles, in degrees);
  - the net power lies within the band spanned by the two estimates below, widened by 25%.
Toe and shoulder against the measurements are printed, not checked: the reference says
DEM and the LS-DYNA model both miss them by a few degrees.

Power estimates (full 1.22 m length, J = 25%, 73% critical, steel balls, 40% voids; the mill,
the ball density and the voids are read from the reference):
  Morrell C-model (Morrell 1996): empirical toe and shoulder angles, an inner charge
    surface from the charge's time in flight, a linear velocity profile through the
    charge; the charge-motion power is the potential-energy term plus the kinetic term.
    (Its gross-power calibration factor 1.26 and the no-load power are not applied: this is
    the net charge-motion power, about 13 kW for this mill, as the reference says.)
  Torque arm: P = 2 pi N M g r_g sin(alpha), M the charge mass, r_g the distance from the
    mill axis to the centroid of the charge at rest (a circular segment holding J of the
    section), alpha the dynamic angle of repose, 35 to 45 degrees.
"""

import argparse
import json
import math
import os
import sys

REFERENCE_FILE = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                               "..", "reference", "pilot_mill.json"))
# feature name -> key of the reference's "measured" and "ls_dyna_sph_fem" groups
FEATURE_KEYS = (("toe", "toe_deg"), ("shoulder", "shoulder_deg"), ("largest peak", "largest_peak_deg"),
                ("peak spacing", "peak_spacing_deg"), ("peak force kN", "peak_lifter_contact_force_kN"))


class Figure:
    """One published number; approximate when it was published as 'about' or '~'."""

    def __init__(self, entry):
        self.value = float(entry["value"])
        self.approximate = bool(entry.get("approximate", False))

    def text(self, fmt="%.0f"):
        """The number in fmt, with a leading '~' when approximate."""
        return ("~" if self.approximate else "") + fmt % self.value


class PilotReference:
    """The pilot mill's published figures (validation/reference/pilot_mill.json): the mill, the
    charge of the power estimates, and {feature: Figure} of the measured lifter signature and of
    the LS-DYNA SPH-FEM model."""

    def __init__(self, path=REFERENCE_FILE):
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
        mill = data["mill"]
        basis = data["power_estimates"]["basis"]
        self.D = Figure(mill["internal_diameter_m"]).value
        self.L = Figure(mill["internal_length_m"]).value
        self.J = Figure(mill["filling_J"]).value
        self.phi = Figure(mill["fraction_of_critical_speed"]).value
        self.rho_charge_t_m3 = Figure(mill["ball_density_kg_m3"]).value / 1000 * (1 - Figure(basis["charge_voids"]).value)
        self.measured = self.features(data["measured"])
        self.ls_dyna = self.features(data["ls_dyna_sph_fem"])

    @staticmethod
    def features(group):
        return {name: Figure(group[key]) for name, key in FEATURE_KEYS if key in group}

    def mill_text(self):
        """Like "1.41 m x 1.22 m (0.1 m slice scaled), J = 25%, 73% critical"."""
        return "%.3g m x %.3g m (0.1 m slice scaled), J = %.0f%%, %.0f%% critical" % (
            self.D, self.L, 100 * self.J, 100 * self.phi)


def load_reference():
    """The reference, or None after saying why it cannot be read."""
    try:
        return PilotReference()
    except OSError as exc:
        reason = exc.strerror or str(exc)
    except KeyError as exc:
        reason = f"no entry {exc}"
    except (ValueError, TypeError) as exc:
        reason = str(exc)
    print(f"compare.py: cannot read the reference {REFERENCE_FILE}: {reason}")
    return None


def morrell_c_model(D, L, J, phi, rho_charge_t_m3, d_ball=0.02, g=9.81):
    """Net charge-motion power [kW] and Morrell's empirical toe/shoulder (math angles, rad)."""
    rm = D / 2
    N = phi * 42.3 / math.sqrt(D - d_ball) / 60  # rev/s
    phi_c = phi if phi > 0.35 * (3.364 - J) else 0.35 * (3.364 - J)
    th_t = 2.5307 * (1.2796 - J) * (1 - math.exp(-19.42 * (phi_c - phi))) + math.pi / 2
    th_s = math.pi / 2 - (th_t - math.pi / 2) * ((0.3386 + 0.1041 * phi) + (1.54 - 2.5673 * phi) * J)
    z = (1 - J) ** 0.4532
    r_mean = rm / 2 * (1 + (1 - 2 * math.pi * J / (2 * math.pi + th_s - th_t)) ** 0.5)
    t_charge = (2 * math.pi - th_t + th_s) / (2 * math.pi * N / 2)
    t_flight = (2 * r_mean * (math.sin(th_s) - math.sin(th_t)) / g) ** 0.5
    beta = t_charge / (t_flight + t_charge)
    ri = rm * (1 - 2 * math.pi * beta * J / (2 * math.pi + th_s - th_t)) ** 0.5
    potential = (math.pi * g * L * N * rm / (3 * (rm - z * ri))
                 * (2 * rm ** 3 - 3 * z * rm ** 2 * ri + ri ** 3 * (3 * z - 2))
                 * rho_charge_t_m3 * (math.sin(th_s) - math.sin(th_t)))
    kinetic = L * rho_charge_t_m3 * (N * rm * math.pi / (rm - z * ri)) ** 3 * ((rm - z * ri) ** 4 - ri ** 4 * (z - 1) ** 4)
    return potential + kinetic, th_t, th_s, {"N_rev_s": N, "z": z, "r_i": ri, "beta": beta,
                                              "potential_kW": potential, "kinetic_kW": kinetic}


def torque_arm(D, L, J, phi, rho_charge, alpha_deg, d_ball=0.02, g=9.81):
    """Power [kW] of the charge's weight held at its rest centroid, tilted by alpha."""
    r = D / 2
    # Segment half-angle th with area fraction J: (th - sin th cos th) / pi = J.
    lo, hi = 0.0, math.pi
    for _ in range(100):
        th = 0.5 * (lo + hi)
        if (th - math.sin(th) * math.cos(th)) / math.pi < J:
            lo = th
        else:
            hi = th
    r_g = 2.0 / 3.0 * r * math.sin(th) ** 3 / (th - math.sin(th) * math.cos(th))
    M = J * math.pi * r * r * L * rho_charge
    N = phi * 42.3 / math.sqrt(D - d_ball) / 60
    return 2 * math.pi * N * M * g * r_g * math.sin(math.radians(alpha_deg)) / 1e3, M, r_g


def read(path):
    import h5py
    with h5py.File(path, "r") as f:
        return {"power_kW": f["/power"].attrs["mean_net_power_W"] / 1e3,
                "toe": float(f["/charge_field"].attrs["toe_angle_deg"]),
                "shoulder": float(f["/charge_field"].attrs["shoulder_angle_deg"]),
                "revolution_mean_kW": [p / 1e3 for p in f["/power/revolution_mean"][:]],
                "time": f["/time_series/time"][:], "power": f["/time_series/power_full_length"][:],
                "dt": float(f["/case"].attrs["time_step_s"]), "particles": int(f["/case"].attrs["particles"])}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("result_e")
    ap.add_argument("result_2e")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    for p in (a.result_e, a.result_2e):
        if not os.path.exists(p):
            print(f"compare.py: missing {p} (did the run finish? a .partial file means it did not)")
            return 2
    ref = load_reference()
    if ref is None:
        return 2
    measured = {k: f.value for k, f in ref.measured.items()}
    ls_dyna = {k: f.value for k, f in ref.ls_dyna.items()}
    e1, e2 = read(a.result_e), read(a.result_2e)
    D, L, J, phi, rho = ref.D, ref.L, ref.J, ref.phi, ref.rho_charge_t_m3
    p_morrell, th_t, th_s, w = morrell_c_model(D, L, J, phi, rho)
    arm = [torque_arm(D, L, J, phi, rho * 1e3, al) for al in (35.0, 45.0)]
    sensor = lambda math_rad: (math.degrees(math_rad) + 180.0) % 360.0

    print(f"Pilot mill, rigid liner: {ref.mill_text()}, graded 10/20/30 mm steel")
    print(f"  particles {e1['particles']}, dt {e1['dt']:.3e} s (E) / {e2['dt']:.3e} s (2E)")
    print("Power estimates (full length):")
    print(f"  Morrell C-model: N = {w['N_rev_s']*60:.2f} rpm, toe {sensor(th_t):.1f} deg, shoulder {sensor(th_s):.1f} deg (sensor convention),")
    print(f"    z = {w['z']:.4f}, beta = {w['beta']:.4f}, r_i = {w['r_i']:.4f} m, potential {w['potential_kW']:.2f} kW + kinetic {w['kinetic_kW']:.2f} kW = {p_morrell:.2f} kW")
    print(f"  torque arm: M = {arm[0][1]:.0f} kg, r_g = {arm[0][2]:.4f} m, alpha 35..45 deg: {arm[0][0]:.2f} .. {arm[1][0]:.2f} kW")
    print("Tumbler:")
    for name, r in (("E = 1e8 Pa", e1), ("E = 2e8 Pa", e2)):
        revs = ", ".join(f"{p:.2f}" for p in r["revolution_mean_kW"])
        print(f"  {name}: net power {r['power_kW']:.2f} kW (per revolution: {revs}), toe {r['toe']:.1f} deg, shoulder {r['shoulder']:.1f} deg")
    print(f"  measured on the pilot mill: toe {ref.measured['toe'].text()}, shoulder {ref.measured['shoulder'].text()}; "
          f"LS-DYNA SPH-FEM: toe {ref.ls_dyna['toe'].text()}, shoulder {ref.ls_dyna['shoulder'].text()}")
    print(f"  toe - measured: {e1['toe'] - measured['toe']:+.1f} deg, shoulder - measured: {e1['shoulder'] - measured['shoulder']:+.1f} deg")

    failures = []
    dp = abs(e2["power_kW"] / e1["power_kW"] - 1)
    dtoe = abs(e2["toe"] - e1["toe"]) / e1["toe"]
    dsh = abs(e2["shoulder"] - e1["shoulder"]) / e1["shoulder"]
    print(f"Doubling E: power {100*dp:.2f}%, toe {100*dtoe:.2f}%, shoulder {100*dsh:.2f}% (each must be < 2%)")
    if dp >= 0.02: failures.append("power moves by more than 2% when E doubles")
    if dtoe >= 0.02: failures.append("toe moves by more than 2% when E doubles")
    if dsh >= 0.02: failures.append("shoulder moves by more than 2% when E doubles")
    lo = min(p_morrell, arm[0][0]) * 0.75
    hi = max(p_morrell, arm[1][0]) * 1.25
    print(f"Power band (estimates widened by 25%): {lo:.2f} .. {hi:.2f} kW")
    if not lo <= e1["power_kW"] <= hi: failures.append("net power outside the estimates' band")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
        for name, r in (("E = 1e8 Pa", e1), ("E = 2e8 Pa", e2)):
            ax[0].plot(r["time"], r["power"] / 1e3, lw=0.7, label=f"{name}: mean {r['power_kW']:.1f} kW")
        ax[0].axhline(p_morrell, color="k", ls="--", label=f"Morrell C-model {p_morrell:.1f} kW")
        ax[0].axhspan(arm[0][0], arm[1][0], color="grey", alpha=0.2, label="torque arm, 35-45 deg")
        ax[0].set_xlabel("time [s]"); ax[0].set_ylabel(f"net power, {L:.3g} m [kW]"); ax[0].legend(fontsize=8)
        ax[0].set_title("Power draw")
        labels = ["toe", "shoulder"]
        x = range(2)
        ax[1].bar([i - 0.3 for i in x], [e1["toe"], e1["shoulder"]], 0.2, label="Tumbler E")
        ax[1].bar([i - 0.1 for i in x], [e2["toe"], e2["shoulder"]], 0.2, label="Tumbler 2E")
        ax[1].bar([i + 0.1 for i in x], [measured["toe"], measured["shoulder"]], 0.2, label="measured")
        ax[1].bar([i + 0.3 for i in x], [ls_dyna["toe"], ls_dyna["shoulder"]], 0.2, label="LS-DYNA SPH-FEM")
        ax[1].set_xticks(list(x)); ax[1].set_xticklabels(labels); ax[1].set_ylabel("angle [deg], 0 at 9 o'clock, growing with rotation")
        ax[1].legend(fontsize=8); ax[1].set_title("Toe and shoulder of the charge")
        fig.tight_layout()
        out = os.path.join(a.out, "validation.png")
        fig.savefig(out, dpi=120)
        print(f"wrote {out}")
    except ImportError:
        print("(matplotlib missing: no plot)")

    if failures:
        print("FAIL: " + "; ".join(failures))
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
