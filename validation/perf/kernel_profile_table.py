#!/usr/bin/env python3
"""The table of an Nsight Compute capture of charge, liner or SPH steps: each part of the step's share of the
GPU time, its launches, achieved DRAM bandwidth and occupancy.
    kernel_profile_table.py NCU_RAW.csv [--kernels]
--kernels: then the 20 kernels of most GPU time, each with its launches and mean time.
The CSV is `ncu --csv --print-units base --page raw --metrics ...` (gpu_charge_batch.sh). The
solver's kernels are lambdas; nvcc names each after the member function that defines it
(SolverCore::compute_forces, ...), which is the part a row stands for. Standard library only."""
import csv
import re
import sys
from collections import OrderedDict

# The step's parts, in the order the table lists them; the first pattern found in a kernel's
# name decides.
PARTS = [
    ("forces (contact law, walls)", r"compute_forces"),
    ("integrate + displacement test", r"integrate"),
    ("list build: count and write", r"build_list"),
    ("list build: cell keys, cell ranges, positions at build", r"rebuild_lists"),
    ("list build: reorder slots", r"reorder"),
    ("wall corners to vertices", r"map_corners_to_vertices|flush_corner_impulses"),
    ("wall torque and contact sums", r"take_mean_wall_torque|active_entries"),
    # The explicit liner (ExplicitLinerCore): the cells' forces and each DoF's gather of them, the
    # nodes' central-difference update and their powers.
    ("liner: cell forces and gather",
     r"cell_forces_by_gauss_points|ExplicitLinerCore.*(internal_force|cell_forces|gather_forces|"
     r"step_force|count_inverted_cells)"),
    ("liner: node update and powers", r"ExplicitLinerCore.*advance"),
    ("liner: surface forces, driven nodes", r"ExplicitLinerCore"),
    # The coupling's exchange (SurfaceLinkCore) and the charge's test of its moved walls.
    ("exchange: surface to walls, impulses to surface", r"SurfaceLinkCore"),
    ("exchange: the walls' moved test", r"wall_vertices_written|copy_wall_vertices_to"),
    # The slurry's SPH step (SphCore): each pass a member of its own.
    ("sph: density rate (continuity, diffusion)", r"SphCore.*drift_density"),
    ("sph: accelerations", r"SphCore.*update_accelerations"),
    ("sph: wall particles' state", r"SphCore.*update_wall_state"),
    ("sph: fluid's force on the wall particles", r"SphCore.*update_wall_forces"),
    ("sph: pressures, viscosities", r"SphCore.*update_(pressures|viscosities)"),
    ("sph: binning (cell keys, ranges)", r"SphCore.*bin"),
    ("sph: kicks, wall impulses", r"SphCore.*(kick|book_wall_impulse)"),
    # Kernels of CUB/thrust without a solver lambda: the rebuild's sorts and scans.
    ("list build: sort and scan (CUB)", r"[Rr]adix|[Ss]can|[Ss]ort|cub::|thrust::"),
]


def part_of(name):
    for label, pattern in PARTS:
        if re.search(pattern, name):
            return label
    return "other"


def main(path, list_kernels=False):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f)]
    header_at = next(i for i, r in enumerate(rows) if "Kernel Name" in r)
    header = rows[header_at]
    col = {name: header.index(name) for name in header}
    need = ["gpu__time_duration.sum", "dram__bytes_read.sum", "dram__bytes_write.sum",
            "dram__throughput.avg.pct_of_peak_sustained_elapsed",
            "sm__warps_active.avg.pct_of_peak_sustained_active", "launch__registers_per_thread"]
    for n in need:
        if n not in col:
            sys.exit(f"{path}: no column {n}")
    sums = OrderedDict((label, None) for label, _ in PARTS)
    sums["other"] = None
    total_ns = 0.0
    kernels = {}
    for r in rows[header_at + 1:]:
        if not r or not r[col["ID"]].strip().isdigit():
            continue  # the units row
        v = lambda n: float(r[col[n]].replace(",", "") or 0)
        t = v("gpu__time_duration.sum")
        part = part_of(r[col["Kernel Name"]])
        s = sums[part] or {"launches": 0, "ns": 0.0, "bytes": 0.0, "dram_pct_t": 0.0,
                           "warps_pct_t": 0.0, "registers": 0.0}
        s["launches"] += 1
        s["ns"] += t
        s["bytes"] += v("dram__bytes_read.sum") + v("dram__bytes_write.sum")
        s["dram_pct_t"] += v("dram__throughput.avg.pct_of_peak_sustained_elapsed") * t
        s["warps_pct_t"] += v("sm__warps_active.avg.pct_of_peak_sustained_active") * t
        s["registers"] = max(s["registers"], v("launch__registers_per_thread"))
        sums[part] = s
        total_ns += t
        name = r[col["Kernel Name"]]
        n, ns = kernels.get(name, (0, 0.0))
        kernels[name] = (n + 1, ns + t)
    if total_ns == 0:
        sys.exit(f"{path}: no kernels captured")
    print("| part of the step | launches | share of GPU time | time [us] | DRAM [GB/s] "
          "| DRAM % of peak | warps active % | registers/thread |")
    print("|---|---|---|---|---|---|---|---|")
    for label, s in sums.items():
        if not s:
            continue
        print(f"| {label} | {s['launches']} | {100 * s['ns'] / total_ns:.1f}% | {s['ns'] / 1e3:.0f} "
              f"| {s['bytes'] / s['ns']:.0f} | {s['dram_pct_t'] / s['ns']:.0f} "
              f"| {s['warps_pct_t'] / s['ns']:.0f} | {s['registers']:.0f} |")
    print(f"total GPU time {total_ns / 1e6:.2f} ms")
    if list_kernels:
        print("\nkernels by GPU time (name cut to 150 characters):")
        for name, (n, ns) in sorted(kernels.items(), key=lambda kv: -kv[1][1])[:20]:
            print(f"{100 * ns / total_ns:5.1f}% {n:6d} x {ns / n / 1e3:8.1f} us  {name[:150]}")


if __name__ == "__main__":
    main(sys.argv[1], "--kernels" in sys.argv[2:])
