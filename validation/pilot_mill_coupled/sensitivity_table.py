#!/usr/bin/python3
"""The sensitivity study's table: each variant's lifter-signature features against the base
runs' (sensitivity.sh), with the uncertainty that says whether a change is the variant's or the
charge's chaos.

    sensitivity_table.py [--tumbler PROGRAM] [--partial] [--skip-revolutions N] [--base PREFIX]
                         NAME=RESULT ...

NAME=RESULT: a run's name and its result file. The runs whose names start with PREFIX (default
"base") are realisations of the base case; every other run is one variant. The features come
from `tumbler compare RESULT... --pool-lifters` (every lifter's passages, features of the
per-angle mean; docs/signals.md); --partial and --skip-revolutions (default 1: the first
revolution after the spin-up is not yet the steady charge) are passed on to it.

For each feature the table gives the variant's value (of its passages' mean) and its
difference from the base, with a standard error:
  - with two or more base runs, from their run-to-run spread s (the features of each run's
    mean), but no less than what the passages alone give a run's mean, sigma_p / sqrt(m) (the
    base passages' spread over the m passages a run has: a few runs can agree by chance):
    SE = max(s, sigma_p / sqrt(m)) sqrt(1 + 1/n), the variant taken to scatter as one more base
    run does; a difference beyond Student's t (n - 1 degrees of freedom, 95%) SE is marked "*";
  - with one base run, from the passages' spreads, sigma_v^2/n_v + sigma_b^2/n_b (marked
    "passages": the passages of one run share its charge, so this understates the spread); a
    difference beyond 2 SE is marked "*".
Exit code 0, or 2 on bad input.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

FEATURES = ("toe", "shoulder", "largest peak", "peak spacing")
# Student's t, two-sided 95%, by degrees of freedom (beyond 30: the normal's 1.96).
T_95 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26,
        10: 2.23, 12: 2.18, 15: 2.13, 20: 2.09, 30: 2.04}


def t_95(dof):
    return next((T_95[k] for k in sorted(T_95) if k >= dof), 1.96)


def features(tumbler, files, partial, skip, out):
    """features.csv of `tumbler compare FILES --pool-lifters` as {feature: row}."""
    command = [tumbler, "compare", *files, "--pool-lifters", "--skip-revolutions", str(skip),
               "--out", out]
    if partial:
        command.append("--partial")
    ran = subprocess.run(command, capture_output=True, text=True)
    if ran.returncode != 0:
        print("sensitivity_table.py: %s failed:\n%s%s" % (" ".join(command), ran.stdout,
                                                           ran.stderr), file=sys.stderr)
        sys.exit(2)
    rows = {}
    with open(os.path.join(out, "features.csv")) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            rows[row["feature"]] = {k: float(v) if k != "feature" else v for k, v in row.items()}
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", metavar="NAME=RESULT")
    parser.add_argument("--tumbler", default="tumbler")
    parser.add_argument("--partial", action="store_true")
    parser.add_argument("--base", default="base")
    parser.add_argument("--skip-revolutions", type=float, default=1.0)
    a = parser.parse_args()
    runs = []
    for spec in a.runs:
        name, sep, path = spec.partition("=")
        if not sep or not name or not os.path.isfile(path):
            print("sensitivity_table.py: '%s' is not NAME=RESULT with an existing file" % spec,
                  file=sys.stderr)
            return 2
        runs.append((name, path))
    base = [p for n, p in runs if n.startswith(a.base)]
    variants = [(n, p) for n, p in runs if not n.startswith(a.base)]
    if not base:
        print("sensitivity_table.py: no base run (a name starting with '%s')" % a.base,
              file=sys.stderr)
        return 2
    work = tempfile.mkdtemp(prefix="sensitivity_")
    b = features(a.tumbler, base, a.partial, a.skip_revolutions, os.path.join(work, "base"))
    by_runs = len(base) > 1
    print("Lifter-signature features [deg, sensor convention] of every lifter's passages; base: "
          "%d run%s, %d passages; differences from the base with their standard error (%s); "
          "* beyond its 95%% limit" %
          (len(base), "s" if by_runs else "", int(b["toe"]["simulated_passages"]),
           "run to run" if by_runs else "passages, which understates it"))
    print()
    print("| run | passages | " + " | ".join(FEATURES) + " |")
    print("|---|---|" + "---|" * len(FEATURES))

    def base_cell(f):
        r = b[f]
        if by_runs:
            return "%.1f +- %.1f (runs)" % (r["simulated_realisation_mean"],
                                              r["simulated_realisation_spread"])
        return "%.1f +- %.1f (passages)" % (r["simulated"], r["simulated_passage_spread"])

    print("| base | %d | %s |" % (int(b["toe"]["simulated_passages"]),
                                 " | ".join(base_cell(f) for f in FEATURES)))
    for name, path in variants:
        v = features(a.tumbler, [path], a.partial, a.skip_revolutions, os.path.join(work, name))
        cells = []
        for f in FEATURES:
            x, r = v[f]["simulated"], b[f]
            if by_runs:
                ref, n, s = (r["simulated_realisation_mean"], r["simulated_realisations"],
                             r["simulated_realisation_spread"])
                per_run = max(r["simulated_passages"] / len(base), 1)
                s = max(s, r["simulated_passage_spread"] / math.sqrt(per_run))
                se = s * math.sqrt(1 + 1 / n)
                limit = t_95(int(n) - 1)
            else:
                ref = r["simulated"]
                se = math.sqrt(v[f]["simulated_passage_spread"] ** 2 /
                               max(v[f]["simulated_passages"], 1) +
                               r["simulated_passage_spread"] ** 2 / max(r["simulated_passages"], 1))
                limit = 2.0
            d = x - ref
            mark = "*" if math.isfinite(d) and math.isfinite(se) and abs(d) > limit * se else ""
            cells.append("%.1f (%+.1f +- %.1f%s)" % (x, d, se, mark))
        print("| %s | %d | %s |" % (name, int(v["toe"]["simulated_passages"]), " | ".join(cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
