"""Cost of stepping the JSBSim truth plant, in microseconds per loop step.

Trims the project's 747 (``ftac747``) at 7000 m, 230 m/s and flies it for ``--seconds`` of
simulated time at the loop rate with fixed (trim) commands and healthy actuators, two ways:

* ``bare``: ``FGFDMExec.run()`` called ``k`` times per loop step, nothing else (what JSBSim
  itself costs; ``k`` JSBSim frames per loop step, see :func:`cosim.jsbsim_plant.jsbsim_substeps`);
* ``plant``: :meth:`cosim.jsbsim_plant.JSBSimPlant.step` (commands and fault stage written
  through cached property nodes, the ``k`` frames, and the :class:`cosim.plant.PlantOutput`
  read back).

The difference is the plant's Python overhead. Prints one line per case and, last, one JSON
object with the figures. The closed-loop half (controller in the loop) is measured elsewhere.

Usage: ``python benchmarks/cosim_overhead.py [--rate-hz 100] [--seconds 30] [--repeat 3]
[--actuator-model ideal|realistic]``
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from cosim.jsbsim_plant import JSBSimPlant
from cosim.plant import FaultState, FlightCondition

__all__ = ["main", "time_bare", "time_plant"]

CRUISE = FlightCondition(altitude_m=7000.0, airspeed_mps=230.0)


def _trimmed(rate_hz: float, actuator_model: str) -> tuple[JSBSimPlant, np.ndarray]:
    plant = JSBSimPlant(dt_s=1.0 / rate_hz, actuator_model=actuator_model)
    tp = plant.reset(CRUISE)
    commands = np.r_[tp.controls[:3], np.full(4, tp.thrust_n_per_engine)]
    return plant, commands


def time_bare(rate_hz: float, seconds: float, actuator_model: str) -> float:
    """Microseconds per loop step of ``FGFDMExec.run()`` alone (``k`` frames per step)."""
    plant, _ = _trimmed(rate_hz, actuator_model)
    try:
        fdm = plant.jsbsim_exec
        run = fdm.run
        k = plant.substeps_
        steps = round(seconds * rate_hz)
        start = time.perf_counter_ns()
        for _ in range(steps):
            for _ in range(k):
                run()
        return (time.perf_counter_ns() - start) / steps / 1e3
    finally:
        plant.close()


def time_plant(rate_hz: float, seconds: float, actuator_model: str) -> float:
    """Microseconds per :meth:`JSBSimPlant.step` with fixed commands and healthy actuators."""
    plant, commands = _trimmed(rate_hz, actuator_model)
    try:
        faults = FaultState.healthy()
        step = plant.step
        steps = round(seconds * rate_hz)
        start = time.perf_counter_ns()
        for _ in range(steps):
            step(commands, faults)
        return (time.perf_counter_ns() - start) / steps / 1e3
    finally:
        plant.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate-hz", type=float, default=100.0, help="loop rate (Hz)")
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated time per run")
    parser.add_argument("--repeat", type=int, default=3, help="runs per case (best is kept)")
    parser.add_argument("--actuator-model", choices=("ideal", "realistic"), default="ideal")
    args = parser.parse_args(argv)

    probe = JSBSimPlant(dt_s=1.0 / args.rate_hz)
    k, jsb_dt = probe.substeps_, probe.jsbsim_dt_s_
    probe.close()
    bare = min(
        time_bare(args.rate_hz, args.seconds, args.actuator_model) for _ in range(args.repeat)
    )
    plant = min(
        time_plant(args.rate_hz, args.seconds, args.actuator_model) for _ in range(args.repeat)
    )
    print(
        f"loop {args.rate_hz:g} Hz, JSBSim {1.0 / jsb_dt:g} Hz ({k} frame(s) per step), "
        f"{args.seconds:g} s simulated, best of {args.repeat}"
    )
    print(
        f"  bare  FGFDMExec.run() x {k}: {bare:8.2f} us per loop step ({bare / k:.2f} us per frame)"
    )
    print(
        f"  plant JSBSimPlant.step():  {plant:8.2f} us per loop step "
        f"(Python overhead {plant - bare:.2f} us)"
    )
    print(
        json.dumps(
            {
                "rate_hz": args.rate_hz,
                "jsbsim_frames_per_step": k,
                "seconds": args.seconds,
                "actuator_model": args.actuator_model,
                "bare_us_per_step": round(bare, 3),
                "plant_us_per_step": round(plant, 3),
                "overhead_us_per_step": round(plant - bare, 3),
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
