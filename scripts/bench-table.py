#!/usr/bin/env python3
"""Prints the criterion results under target/criterion as a Markdown table of
medians (ns per pose; for the batch group, poses per second).

Run after `cargo bench -p axisym --bench kinematics`:
    python3 scripts/bench-table.py
"""
import json
import pathlib
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
rows = []
for est in sorted(root.glob("**/new/estimates.json")):
    bench = est.parent.parent
    name = str(bench.relative_to(root))
    median = json.loads(est.read_text())["median"]["point_estimate"]  # ns per iteration
    rows.append((name, median))

baseline = {n.split("/")[-1]: t for n, t in rows if "method/numerical" in n}
print("| benchmark | median | vs numerical baseline |")
print("|---|---:|---:|")
for name, ns in rows:
    if name.startswith("batch"):
        print(f"| {name} | {100_000 / (ns * 1e-9):,.0f} poses/s | |")
        continue
    preset = name.split("/")[-1]
    ratio = ""
    if name.startswith("ik") and preset in baseline and "numerical" not in name.split("/")[-2]:
        ratio = f"{baseline[preset] / ns:.1f}× faster"
    unit = f"{ns:,.0f} ns" if ns < 10_000 else f"{ns / 1000:,.1f} µs"
    print(f"| {name} | {unit} | {ratio} |")
