"""Benchmark: diagnose records against the tip-in scenario's candidates.

Two records (``--record``):

* ``10s`` (default): a 10 s record at 200 Hz with all four channels.  Prints JSON
  lines: the time of the baseline calibration, of each candidate refit (serial,
  one process), and of the whole parallel diagnosis (the sweep API's local
  process pool, 2 workers), with the ratio serial/parallel.
* ``issue13``: the speed point of the missing-physics issue: a 6 s record at
  500 Hz, three channels (the scenario without its powertrain accelerometer),
  four free parameters, the scenario's candidates (7; the issue asks for 6),
  diagnosed on 2 processes and then serially; budget 60 s.
  Prints the time of the diagnosis and the machine's load average, since the
  machine is shared.

Run: ``python benchmarks/diagnosis_speed.py [--record 10s|issue13]``.
"""

import argparse
import json
import os
import time
from dataclasses import replace

from nvhlib.identification.diagnosis import diagnose
from nvhlib.identification.refit import refit
from nvhlib.identification.scenarios import get_scenario
from nvhlib.identification.synthetic import make_record
from nvhlib.sweep import single_thread_blas


def ten_seconds():
    """The 10 s record: serial refits one by one, then the parallel diagnosis."""
    sc = get_scenario("tipin_shuffle")
    rec = make_record(sc, [("gear_lash", "driveshaft")], time=10.0, seed=1)
    t0 = time.perf_counter()
    base = refit(sc, rec)
    t_base = time.perf_counter() - t0
    print(json.dumps({"step": "baseline calibration", "seconds": round(t_base, 2)}))
    serial = t_base
    for cand in [c for c in sc.candidates if c[0] != "none"]:
        t0 = time.perf_counter()
        refit(sc, rec, cand, start=base.values)
        dt = time.perf_counter() - t0
        serial += dt
        print(json.dumps({"candidate": cand[0], "site": cand[1], "seconds": round(dt, 2)}))
    t0 = time.perf_counter()
    d = diagnose(sc, rec, processes=2, progress=False)
    par = time.perf_counter() - t0
    print(
        json.dumps(
            {
                "diagnosis": f"10 s record, {len(sc.candidates) - 1} candidates",
                "serial_s": round(serial, 2),
                "parallel_2_processes_s": round(par, 2),
                "ratio": round(serial / par, 2),
                "budget_s": 60,
                "verdict": d.verdict,
            }
        )
    )


def issue13():
    """The issue's speed point: 6 s at 500 Hz, 3 channels, 4 free parameters, the candidates.

    The tip-in scenario has 7 candidates since the smooth cubic stiffness joined
    (the issue asks for 6).  The diagnosis runs on 2 processes and then serially.
    """
    sc = replace(get_scenario("tipin_shuffle").without("a_pt"), sample_rate=500.0)
    rec = make_record(sc, [("gear_lash", "driveshaft")], time=6.0, seed=1)
    cands = [c for c in sc.candidates if c[0] != "none"]
    load = os.getloadavg()
    t0 = time.perf_counter()
    d = diagnose(sc, rec, processes=2, progress=False)
    seconds = time.perf_counter() - t0
    t0 = time.perf_counter()
    serial = diagnose(sc, rec, processes=1, progress=False)
    serial_s = time.perf_counter() - t0
    print(
        json.dumps(
            {
                "diagnosis": "6 s record at 500 Hz",
                "record": rec.metadata["synthetic"]["engine"],
                "samples": len(rec.time),
                "channels": len(sc.outputs),
                "free_parameters": len(sc.free),
                "candidates": len(cands),
                "processes": 2,
                "seconds": round(seconds, 1),
                "serial_s": round(serial_s, 1),
                "ratio": round(serial_s / seconds, 2),
                "budget_s": 60,
                "load_average_1_5_15min": [round(x, 2) for x in load],
                "load_average_after": [round(x, 2) for x in os.getloadavg()],
                "verdict": d.verdict,
                "same_verdict_serial": serial.verdict == d.verdict,
            }
        )
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", choices=("10s", "issue13"), default="10s")
    args = parser.parse_args()
    single_thread_blas()
    (issue13 if args.record == "issue13" else ten_seconds)()


if __name__ == "__main__":
    main()
