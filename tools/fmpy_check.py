#!/usr/bin/env python3
"""fmpy cross-checks of the packaged units (run by tests/fmpy_crosscheck.rs).

For every FMU in the folder: `fmpy.validate_fmu` finds no problems. Then, per unit, analytic checks
through `fmpy.simulate_fmu` and a rollback through `FMU2Slave.getFMUstate/setFMUstate`:

- pad: output equals the pad law exactly for a prescribed input signal;
- lumped: static deflection F (1/k_b + 1/k_f); the two undamped natural frequencies from a free
  vibration; a damped step response against the exact solution (matrix exponential via eigen-
  decomposition); rollback reproduces outputs bit for bit.

Prints one line per check and `N passed, M failed` at the end; exit status 1 on any failure.
Usage: fmpy_check.py FMU_DIR
"""

import math
import sys
from pathlib import Path

import numpy as np
import fmpy
from fmpy.validation import validate_fmu
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave

RESULTS = []


def check(name, ok, detail=""):
    RESULTS.append(ok)
    print(f"{'PASS' if ok else 'FAIL'}  {name}  {detail}")


def validate_all(fmu_dir):
    for fmu in sorted(fmu_dir.glob("*.fmu")):
        problems = validate_fmu(str(fmu))
        check(f"validate {fmu.name}", len(problems) == 0, "; ".join(problems))


def pad_algebra(fmu):
    t = np.linspace(0.0, 0.1, 101)
    signal = np.zeros(len(t), dtype=[("time", np.float64), ("u_rail", np.float64), ("v_rail", np.float64),
                                     ("u_tie", np.float64), ("v_tie", np.float64)])
    signal["time"] = t
    signal["u_rail"] = -1e-3 * np.sin(40 * t)
    signal["v_rail"] = -40e-3 * np.cos(40 * t)
    signal["u_tie"] = -0.4e-3 * np.sin(40 * t + 0.3)
    signal["v_tie"] = -16e-3 * np.cos(40 * t + 0.3)
    k_p, c_p = 6.5e7, 7.5e4
    res = fmpy.simulate_fmu(str(fmu), start_time=0.0, stop_time=0.1, output_interval=1e-3, input=signal,
                            output=["F_tie", "F_rail", "u_rail", "v_rail", "u_tie", "v_tie"])
    expected = k_p * (res["u_rail"] - res["u_tie"]) + c_p * (res["v_rail"] - res["v_tie"])
    err = np.max(np.abs(res["F_tie"] - expected))
    check("pad F_tie = k_p du + c_p dv (fmpy)", err == 0.0, f"max |error| = {err:.3e} N")
    check("pad F_rail = -F_tie", np.array_equal(res["F_rail"], -res["F_tie"]))
    check("pad inputs reached the FMU", np.max(np.abs(res["u_rail"])) > 9e-4)


LUMPED = dict(tie_mass=125.5, ballast_mass=531.4, k_b=1.2e8, c_b=5.88e4, k_f=7.75e7, c_f=3.115e4)


def lumped_system(p):
    m = np.diag([p["tie_mass"], p["ballast_mass"]])
    k = np.array([[p["k_b"], -p["k_b"]], [-p["k_b"], p["k_b"] + p["k_f"]]])
    c = np.array([[p["c_b"], -p["c_b"]], [-p["c_b"], p["c_b"] + p["c_f"]]])
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-minv @ k, -minv @ c]])
    return m, k, c, a


def exact_step_response(p, force, times):
    """Exact u_tie(t) for a constant seat force applied at t=0 to the system at rest."""
    m, k, c, a = lumped_system(p)
    x_static = np.concatenate([np.linalg.solve(k, np.array([force, 0.0])), np.zeros(2)])
    w, v = np.linalg.eig(a)
    vinv = np.linalg.inv(v)
    x0 = -x_static
    out = []
    for t in times:
        x = (v @ np.diag(np.exp(w * t)) @ vinv @ x0).real + x_static
        out.append(x[0])
    return np.array(out)


def lumped_checks(fmu):
    force = -8.0e4
    # Static deflection: constant force held long enough for the damped system to settle.
    signal = np.array([(0.0, force), (5.0, force)], dtype=[("time", np.float64), ("F_seat", np.float64)])
    res = fmpy.simulate_fmu(str(fmu), start_time=0.0, stop_time=3.0, output_interval=1e-3, input=signal,
                            output=["u_tie", "F_ballast"])
    expected = force * (1 / LUMPED["k_b"] + 1 / LUMPED["k_f"])
    rel = abs(res["u_tie"][-1] - expected) / abs(expected)
    check("lumped static deflection F(1/k_b + 1/k_f)", rel < 1e-6,
          f"u = {res['u_tie'][-1]:.6e} m, expected {expected:.6e} m, rel. error {rel:.1e}")
    rel_f = abs(res["F_ballast"][-1] + force) / abs(force)
    check("lumped ballast carries the load at rest", rel_f < 1e-6, f"rel. error {rel_f:.1e}")

    # Free vibration, damping off: the two natural frequencies from the spectrum.
    p = dict(LUMPED, c_b=0.0, c_f=0.0)
    dt, duration = 1e-4, 20.0
    slave_res = free_vibration(fmu, p, force, dt, duration)
    u = slave_res - slave_res.mean()
    n = len(u)
    spectrum = np.abs(np.fft.rfft(u * np.hanning(n)))
    freqs = np.fft.rfftfreq(n, dt)
    peaks = []
    for i in range(2, len(spectrum) - 2):
        if spectrum[i] > spectrum[i - 1] and spectrum[i] >= spectrum[i + 1] and spectrum[i] > 1e-3 * spectrum.max():
            # parabolic interpolation of the log spectrum
            y0, y1, y2 = np.log(spectrum[i - 1:i + 2])
            delta = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
            peaks.append((spectrum[i], freqs[i] + delta * (freqs[1] - freqs[0])))
    peaks = sorted(sorted(peaks, reverse=True)[:2], key=lambda x: x[1])
    m, k, c, a = lumped_system(p)
    omega2 = np.sort(np.linalg.eigvals(np.linalg.solve(m, k)).real)
    f_exact = np.sqrt(omega2) / (2 * math.pi)
    # Trapezoidal rule: discrete frequency (2/h) atan(w h / 2); inner step = max_step = 1e-4 s.
    h = 1e-4
    f_discrete = 2 / h * np.arctan(2 * math.pi * f_exact * h / 2) / (2 * math.pi)
    got = [f for _, f in peaks]
    ok = len(got) == 2 and all(abs(g - e) / e < 3e-4 for g, e in zip(got, f_discrete))
    check("lumped undamped natural frequencies", ok,
          f"measured {', '.join(f'{g:.3f}' for g in got)} Hz; exact {f_exact[0]:.3f}, {f_exact[1]:.3f} Hz "
          f"(trapezoidal {f_discrete[0]:.3f}, {f_discrete[1]:.3f} Hz)")

    # Damped step response against the exact solution.
    signal = np.array([(0.0, force), (1.0, force)], dtype=[("time", np.float64), ("F_seat", np.float64)])
    res = fmpy.simulate_fmu(str(fmu), start_time=0.0, stop_time=0.1, output_interval=1e-4, input=signal,
                            output=["u_tie"])
    exact = exact_step_response(LUMPED, force, res["time"])
    err = np.max(np.abs(res["u_tie"] - exact)) / abs(expected)
    check("lumped damped step response vs exact (h = 1e-4 s)", err < 2e-3,
          f"max error {err:.2e} of the static deflection")


def free_vibration(fmu, p, force, dt, duration):
    """Releases the tie from rest at the static deflection under `force`; returns u_tie samples."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="free")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.setReal([vr[k] for k in ("c_b", "c_f")], [p["c_b"], p["c_f"]])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    # Damping is off, so reach the static deflection by a slow (quasi-static) cosine ramp of the
    # load over 2 s, much longer than the natural periods, then release it.
    t = 0.0
    steps = int(round(2.0 / dt))
    for i in range(steps):  # 2 s quasi-static ramp with a smooth (cosine) profile
        s = 0.5 * (1 - math.cos(math.pi * (i + 1) / steps))
        slave.setReal([vr["F_seat"]], [force * s])
        slave.doStep(t, dt)
        t += dt
    slave.setReal([vr["F_seat"]], [0.0])
    samples = []
    for _ in range(int(round(duration / dt))):
        slave.doStep(t, dt)
        t += dt
        samples.append(slave.getReal([vr["u_tie"]])[0])
    slave.terminate()
    slave.freeInstance()
    return np.array(samples)


def rollback(fmu, drive):
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="rollback")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    h = 1e-3
    drive(slave, vr, 0, 30, h)
    state = slave.getFMUstate()
    first = drive(slave, vr, 30, 80, h)
    slave.setFMUstate(state)
    second = drive(slave, vr, 30, 80, h)
    serialized = slave.serializeFMUstate(state)
    restored = slave.deSerializeFMUstate(serialized)
    slave.setFMUstate(restored)
    third = drive(slave, vr, 30, 80, h)
    slave.freeFMUstate(state)
    slave.freeFMUstate(restored)
    slave.terminate()
    slave.freeInstance()
    return first, second, third


def drive_lumped(slave, vr, i0, i1, h):
    out = []
    for i in range(i0, i1):
        t = i * h
        slave.setReal([vr["F_seat"]], [-8e4 * abs(math.sin(31 * t))])
        slave.doStep(t, h)
        out.extend(slave.getReal([vr["u_tie"], vr["v_tie"], vr["a_tie"]]))
    return out


def drive_pad(slave, vr, i0, i1, h):
    out = []
    for i in range(i0, i1):
        t = i * h
        slave.setReal([vr["u_rail"], vr["v_rail"]], [-1e-3 * math.sin(50 * t), -5e-2 * math.cos(50 * t)])
        slave.doStep(t, h)
        out.extend(slave.getReal([vr["F_tie"]]))
    return out


def main():
    fmu_dir = Path(sys.argv[1])
    print(f"fmpy {fmpy.__version__}, FMUs in {fmu_dir}")
    validate_all(fmu_dir)
    pad = fmu_dir / "pad.fmu"
    lumped = fmu_dir / "lumped.fmu"
    pad_algebra(pad)
    lumped_checks(lumped)
    for fmu, drive in ((lumped, drive_lumped), (pad, drive_pad)):
        first, second, third = rollback(fmu, drive)
        same = [np.float64(a).tobytes() == np.float64(b).tobytes() for a, b in zip(first, second)]
        same3 = [np.float64(a).tobytes() == np.float64(b).tobytes() for a, b in zip(first, third)]
        check(f"{fmu.stem} rollback via getFMUstate/setFMUstate bit for bit", all(same) and len(same) > 0)
        check(f"{fmu.stem} rollback via serialized state bit for bit", all(same3) and len(same3) > 0)
    passed = sum(RESULTS)
    failed = len(RESULTS) - passed
    print(f"fmpy: {passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
