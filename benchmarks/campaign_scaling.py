"""Campaign throughput: runs per second with 1 and 2 local workers, and the speed-up.

Usage::

    python benchmarks/campaign_scaling.py [--runs N] [--duration-s T] [--workers 1 2 ...]
                                          [--repeat R]

Runs an outer-elevator-jam campaign (scenarios/elevator_jam.yaml on the reduced plant, fixed_smc
and pid, random plant mass and sensor seed) once per worker count, each into a fresh temporary
directory, timing the whole ``run_campaign`` call: pool start-up, the runs and writing results.
1 worker runs in the calling process; more use the spawn process pool. The last line printed is
one JSON object.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["main", "measure"]

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # runnable from a checkout without installing

from cosim.campaign import Campaign, parse_campaign  # noqa: E402
from cosim.campaign_runner import run_campaign  # noqa: E402


def _campaign(n_runs: int, duration_s: float) -> Campaign:
    count = max(1, n_runs // 2)
    raw = {
        "name": "campaign_scaling",
        "scenarios": [str(ROOT / "scenarios" / "elevator_jam.yaml")],
        "set": {"duration_s": duration_s},
        "grid": {"controller": ["fixed_smc", "pid"]},
        "samples": {
            "count": count,
            "seed": 1,
            "axes": {
                "uncertainty.mass_pct": {"uniform": [-10, 10]},
                "seed": {"integers": [0, 1_000_000]},
            },
        },
        "success": {"within_s": min(10.0, duration_s - 7.0)},
    }
    return parse_campaign(raw, "<benchmark>")


def measure(campaign: Campaign, workers: int) -> float:
    """Wall time (s) of running every run of ``campaign`` with ``workers`` local workers."""
    with tempfile.TemporaryDirectory(prefix="ftac-scaling-") as tmp:
        started = time.perf_counter()
        report = run_campaign(campaign, Path(tmp) / "out", workers=workers, progress=False)
        wall = time.perf_counter() - started
    if report.ran != len(campaign.runs) or report.crashed:
        raise SystemExit(f"workers={workers}: only {report.ran} of {len(campaign.runs)} runs ran")
    return wall


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=40, help="runs in the campaign (even)")
    parser.add_argument("--duration-s", type=float, default=30.0, help="simulated s per run")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument(
        "--repeat", type=int, default=1, help="runs of each configuration; the fastest counts"
    )
    args = parser.parse_args(argv)
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    campaign = _campaign(args.runs, args.duration_s)
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    # Other work on the machine caps the speed-up: say how busy it was.
    load_before = os.getloadavg()[0]
    n = len(campaign.runs)
    rates: dict[int, float] = {}
    for w in args.workers:
        # The fastest of the repeats: the least disturbed by other work on the machine.
        wall = min(measure(campaign, w) for _ in range(max(1, args.repeat)))
        rates[w] = n / wall
        print(f"workers={w}: {n} runs in {wall:.2f} s = {rates[w]:.2f} runs/s")
    base = rates.get(1, rates[args.workers[0]])
    out = {
        "benchmark": "campaign_scaling",
        "runs": n,
        "duration_s": args.duration_s,
        "repeat": max(1, args.repeat),
        "cpus": cpus,
        "load_average_1min_before": round(load_before, 2),
        **{f"runs_per_s_{w}": round(r, 3) for w, r in rates.items()},
        **{f"speedup_{w}": round(r / base, 3) for w, r in rates.items() if w != 1},
    }
    for w, r in rates.items():
        if w != 1:
            print(f"speed-up with {w} workers: {r / base:.2f}x")
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
