#!/usr/bin/env python3
"""Turns bsr_core_bench's JSON (--benchmark_out) into the README's Markdown table of medians."""
import json
import re
import sys

TARGETS = {
    "BM_SurfaceDetermination": "<= 500 ms (512x512x200)",
    "BM_SurfaceDeterminationLabels": "365 labels <= 1.5x 3; 2 threads >= 1.6x one",
    "BM_NewView": "<= 5 ms per M surface voxels (512 out)",
    "BM_Recomposite": "<= 3 ms",
    "BM_ClipMove": "<= 4 ms",
}

# Labels read "DATASET out SIDE threads N" (SIDE 0: no output size); the dataset may hold spaces.
LABEL = re.compile(r"^(?P<dataset>.*?)(?: out (?P<out>\d+))? threads (?P<threads>\d+)$")


def main(path):
    with open(path) as f:
        data = json.load(f)
    rows = [b for b in data["benchmarks"] if b.get("aggregate_name") == "median"]
    print("| benchmark | dataset | output | threads | median ms | ms per M surface voxels | "
          "stages, ms | minor faults per frame | target |")
    print("|---|---|---|---|---|---|---|---|---|")
    for b in rows:
        name = b["run_name"].split("/")[0]
        label = b.get("label", "")
        m = LABEL.match(label)
        dataset = m.group("dataset") if m else label
        out = m.group("out") if m and m.group("out") not in (None, "0") else "-"
        threads = m.group("threads") if m else ""
        ms = b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6
        per_mvox = f'{b["ms_per_Mvox"]:.1f}' if "ms_per_Mvox" in b else ""
        stages = ""
        if "splat_ms" in b:
            stages = "projection / splat / shade / composite " + " / ".join(
                f'{b[k]:.1f}' for k in ("project_ms", "splat_ms", "shade_ms", "composite_ms"))
        elif "behind_cut_ms" in b:
            stages = f'behind the cut {b["behind_cut_ms"]:.1f}, compositing {b["composite_ms"]:.1f}'
        faults = f'{b["minor_faults_per_frame"]:.1f}' if "minor_faults_per_frame" in b else ""
        print(f"| {name[3:]} | {dataset} | {out} | {threads} | {ms:.1f} | {per_mvox} | {stages} | "
              f"{faults} | {TARGETS.get(name, '')} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench.json")
