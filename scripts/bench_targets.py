#!/usr/bin/env python3
"""The speed targets of the filter and the simulator, measured against the machine's FLOP rate.

    python3 scripts/bench_targets.py [BUILD_DIR] [--repetitions N] [--min-time S] [--json FILE]

Runs build/release/bench/aerosens_bench (or BUILD_DIR's) on the benchmarks the targets are stated
with, the repetitions of all of them randomly interleaved so that each sees the same conditions, and
prints for each target two figures: from the medians of the repetitions, and from the best
repetition of each benchmark (interference from other processes only ever slows a repetition down,
so on a shared or noisy machine the best repetitions are the ones closest to the idle machine). The
FLOP rate is BM_ScalarDoubleFlopRate of the same run (docs/performance.md):

    EKF step:     BM_EkfFullStep steps/s per GFLOP/s              target >= 77,000
    offsets step: BM_EkfOffsetsFullStep time / BM_EkfFullStep      target <= 1.3
    simulator:    BM_Simulate90s ms x GFLOP/s                      target <= 325

Exit status 0 when the run completed (whether or not the targets are met), 2 for bad arguments or a
missing benchmark program, 1 when the benchmark program failed.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

BENCHMARKS = {
    "flops": "BM_ScalarDoubleFlopRate",
    "ekf": "BM_EkfFullStep",
    "ekf_generic": "BM_EkfFullStepGeneric",
    "offsets": "BM_EkfOffsetsFullStep",
    "sim": "BM_Simulate90s",
}
EKF_TARGET = 77000.0  # steps/s per GFLOP/s
OFFSETS_TARGET = 1.3  # offsets step / plain step
SIM_TARGET = 325.0  # ms x GFLOP/s


def parse_args():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("build_dir", nargs="?", default=os.path.join(root, "build", "release"))
    p.add_argument("--repetitions", type=int, default=10, help="repetitions of each (default 10)")
    p.add_argument("--min-time", type=float, default=0.2,
                   help="seconds per repetition (Google Benchmark's --benchmark_min_time)")
    p.add_argument("--json", help="also keep Google Benchmark's JSON output in this file")
    a = p.parse_args()
    if a.repetitions < 1 or a.min_time <= 0:
        p.error("--repetitions must be >= 1 and --min-time > 0")
    return a


def run(bench, repetitions, min_time):
    names = "|".join(n + "$" for n in BENCHMARKS.values())
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    try:
        cmd = [bench, f"--benchmark_filter={names}", f"--benchmark_repetitions={repetitions}",
               f"--benchmark_min_time={min_time}", "--benchmark_enable_random_interleaving=true",
               "--benchmark_display_aggregates_only=true", "--benchmark_format=console",
               "--benchmark_out_format=json", f"--benchmark_out={out}"]
        print("bench_targets: " + " ".join(cmd), file=sys.stderr)
        if subprocess.run(cmd, stdout=sys.stderr).returncode != 0:
            print("bench_targets: the benchmark program failed", file=sys.stderr)
            sys.exit(1)
        with open(out) as f:
            return json.load(f)
    finally:
        os.unlink(out)


def repetitions_of(report):
    """name -> list of (cpu time in ns, items per second) of the individual repetitions."""
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    runs = {}
    for b in report["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        ns = b["cpu_time"] * scale[b.get("time_unit", "ns")]
        runs.setdefault(b["run_name"], []).append((ns, b.get("items_per_second", 0.0)))
    return runs


def main():
    a = parse_args()
    bench = os.path.join(a.build_dir, "bench", "aerosens_bench")
    if not os.access(bench, os.X_OK):
        print(f"bench_targets: {bench} not found; build it first (make bench)", file=sys.stderr)
        return 2
    report = run(bench, a.repetitions, a.min_time)
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(report, f, indent=1)
        os.replace(tmp, a.json)
    runs = repetitions_of(report)
    # BM_EkfFullStepGeneric is optional (builds before the dispatched kernels do not have it).
    missing = [n for k, n in BENCHMARKS.items() if n not in runs and k != "ekf_generic"]
    if missing:
        print("bench_targets: no result for " + ", ".join(missing), file=sys.stderr)
        return 1

    def time_ns(key, best):
        t = [ns for ns, _ in runs[BENCHMARKS[key]]]
        return min(t) if best else statistics.median(t)

    def gflops(best):
        r = [ips for _, ips in runs[BENCHMARKS["flops"]]]
        return (max(r) if best else statistics.median(r)) / 1e9

    ctx = report.get("context", {})
    print(f"host {ctx.get('host_name', '?')}, {ctx.get('date', '?')}, "
          f"covariance_isa {ctx.get('covariance_isa', '?')}, load average "
          + " ".join(f"{x:.2f}" for x in ctx.get("load_avg", [])))
    print(f"{a.repetitions} repetitions of {a.min_time} s each, interleaved\n")
    rows = []
    for label, best in (("median", False), ("best", True)):
        g = gflops(best)
        ekf = time_ns("ekf", best)
        generic = time_ns("ekf_generic", best) if BENCHMARKS["ekf_generic"] in runs else float("nan")
        offsets = time_ns("offsets", best)
        sim = time_ns("sim", best)
        rows.append((label, g, ekf, 1e9 / ekf / g, generic, 1e9 / generic / g, offsets / ekf,
                     sim / 1e6, sim / 1e6 * g))
    print("figure   GFLOP/s  EKF step ns  steps/s/GFLOP/s  generic ns  steps/s/GFLOP/s  "
          "offsets/plain  sim ms  ms x GFLOP/s")
    for r in rows:
        print(f"{r[0]:<8} {r[1]:7.2f}  {r[2]:11.0f}  {r[3]:15,.0f}  {r[4]:10.0f}  {r[5]:15,.0f}  "
              f"{r[6]:13.2f}  {r[7]:6.1f}  {r[8]:12.0f}")
    print(f"\ntargets: EKF >= {EKF_TARGET:,.0f} steps/s per GFLOP/s, offsets/plain <= "
          f"{OFFSETS_TARGET}, simulator <= {SIM_TARGET:.0f} ms x GFLOP/s")
    for r in rows:
        verdict = lambda ok: "met" if ok else "not met"
        print(f"  {r[0]:<6}: EKF {verdict(r[3] >= EKF_TARGET)}, offsets "
              f"{verdict(r[6] <= OFFSETS_TARGET)}, simulator {verdict(r[8] <= SIM_TARGET)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
