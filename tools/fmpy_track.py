#!/usr/bin/env python3
"""Runs the track FMU through fmpy with a prescribed coupling force and prints the outputs.

Usage: fmpy_track.py TRACK_FMU STEPS H
F_a at step k is 100.0 * k N (exact in binary); after each doStep it prints u_r, v_r and
F_wheel_1 as hexadecimal floats, so that the caller can compare bit for bit. Then checks that
`simulate_fmu` with an input signal runs, and that a rollback through getFMUstate/setFMUstate
reproduces the outputs exactly; prints `fmpy-track: N passed, M failed`.
"""
import sys
import numpy as np
import fmpy
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave


def slave_for(path, name):
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, vr


def main():
    path, steps, h = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    s, vr = slave_for(path, "prescribed")
    outs = [vr["u_r"], vr["v_r"], vr["F_wheel_1"]]
    rows = []
    saved = None
    for k in range(steps):
        if k == steps // 2:
            saved = s.getFMUstate()
        s.setReal([vr["F_a"]], [100.0 * k])
        s.doStep(k * h, h)
        rows.append(s.getReal(outs))
    for row in rows:
        print("ROW " + " ".join(float(x).hex() for x in row))
    results = []
    # Rollback: replay the second half from the saved state.
    s.setFMUstate(saved)
    replay = []
    for k in range(steps // 2, steps):
        s.setReal([vr["F_a"]], [100.0 * k])
        s.doStep(k * h, h)
        replay.append(s.getReal(outs))
    results.append(("rollback reproduces the second half bit for bit", replay == rows[steps // 2:]))
    s.freeFMUstate(saved)
    s.terminate()
    s.freeInstance()
    # simulate_fmu with an input signal.
    t = np.array([0.0, 0.2])
    signal = np.zeros(2, dtype=[("time", np.float64), ("F_a", np.float64)])
    signal["time"] = t
    signal["F_a"] = [0.0, 2.0e4]
    res = fmpy.simulate_fmu(path, start_time=0.0, stop_time=0.2, output_interval=1e-3, input=signal,
                            output=["u_r", "F_a", "front_axle_position"])
    ok = bool(np.all(np.isfinite(res["u_r"]))) and abs(res["front_axle_position"][-1] - 177.0 / 3.6 * 0.2) < 1e-9
    results.append(("simulate_fmu with an F_a signal runs; train at v t", ok))
    for name, ok in results:
        print(("PASS  " if ok else "FAIL  ") + name)
    failed = sum(1 for _, ok in results if not ok)
    print(f"fmpy-track: {len(results) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
