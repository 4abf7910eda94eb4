#!/usr/bin/env python3
"""An independent co-simulation master in Python on fmpy's FMU2Slave, for cross-checking the
Rust master (master/): it reads the same scene TOML and runs the same Jacobi or Gauss-Seidel
scheme, explicit or iterative with rollback (getFMUstate/setFMUstate) and constant, Aitken or
IQN-ILS acceleration, with zero- or first-order input hold (setRealInputDerivatives),
direct-feedthrough units evaluated as soon as all their inputs are known at the step's end
(docs/master.md, "The algorithm").

Supported scene subset: [experiment], [[unit]] (fmu, parameters of type Real, Integer, Boolean or String, feedthrough),
[[connection]] (Real), [coupling] scheme = "jacobi" | "gauss-seidel", order, iterative, hold,
predictor = "previous", min_iterations, max_iterations, acceleration = { method = "constant",
omega } | { method = "aitken", initial_omega } | { method = "iqn-ils", initial_omega, reuse,
filter }, [[coupling.tolerance]] with absolute/relative (combine "all"/"any"),
[[output.record]] (every = 1 only). Anything else is refused.

    python3 tools/py_master.py SCENE.toml --out results.csv
"""

import argparse
import math
import os
import sys
import tomllib

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def fail(msg):
    sys.exit(f"py_master: {msg}")


class Unit:
    def __init__(self, name, path, parameters, start, stop, feedthrough=None):
        self.name = name
        self.md = read_model_description(path, validate=False)
        self.dir = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        cs = self.md.coSimulation
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=cs.modelIdentifier, instanceName=name)
        self.can_interpolate = bool(cs.canInterpolateInputs)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=start, stopTime=stop)
        for key, value in parameters.items():
            if key not in self.vars:
                fail(f"unit '{name}' has no variable '{key}'")
            v = self.vars[key]
            if v.type == "Integer" or v.type == "Enumeration":
                self.slave.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.slave.setBoolean([v.valueReference], [bool(value)])
            elif v.type == "String":
                self.slave.setString([v.valueReference], [str(value)])
            else:
                self.slave.setReal([v.valueReference], [float(value)])
        has_inputs = any(v.causality == "input" for v in self.md.modelVariables)
        outs = self.md.outputs
        self.feedthrough = has_inputs and len(outs) > 0 and all(
            o.dependencies is None or len(o.dependencies) > 0 for o in outs)
        if feedthrough is not None:  # the scene overrides the ModelStructure
            self.feedthrough = bool(feedthrough)
        self.inputs = []   # link indices
        self.outputs = []  # signal indices
        self.state = None

    def vr(self, name):
        return self.vars[name].valueReference


# IQN-ILS (Degroote, Bathe and Vierendeels 2009, "Performance of a new partitioned procedure versus
# a monolithic procedure in fluid-structure interaction"): with r = x~ - x, the secant pairs
# dr_i = r_{i+1} - r_i and dx~_i = x~_{i+1} - x~_i of successive iterates form V and W; the
# inverse Jacobian of the residual is approximated by least squares, alpha = argmin |V alpha + r|,
# and x_{k+1} = x~_k + W alpha. The least-squares problem is solved by a Householder QR, V = Q R,
# alpha = R^-1 (-Q^T r). Every reduction below is summed in a fixed order (the one of the
# Rust master's linear algebra, nalgebra 0.33: dot products as in `dotx`, the QR as in
# `linalg/qr.rs` and `linalg/householder.rs`, the triangular solve as in `linalg/solve.rs`), so
# that both masters round identically; numpy holds the arrays and does the element-wise steps,
# which round each element on its own whatever the order.

def dot(x, y):
    """x . y summed as nalgebra sums a dynamic-size column: eight interleaved partial sums over
    whole blocks of eight, added into the total as (s0 + s4), (s1 + s5), (s2 + s6), (s3 + s7),
    then the remaining products one at a time."""
    x, y = x.tolist(), y.tolist()
    n, i = len(x), 0
    acc = [0.0] * 8
    while n - i >= 8:
        for j in range(8):
            acc[j] += x[i + j] * y[i + j]
        i += 8
    res = 0.0
    for j in range(4):
        res += acc[j] + acc[j + 4]
    for k in range(i, n):
        res += x[k] * y[k]
    return res


def signum(x):
    return math.nan if math.isnan(x) else math.copysign(1.0, x)


def reflect(axis, block, sign):
    """Applies the Householder reflection I - 2 a a^T (times sign) to every column c of block:
    c <- (-2 sign (a . c)) a + sign c."""
    for j in range(block.shape[1]):
        c = block[:, j]
        f = dot(axis, c) * (sign * -2.0)
        c[:] = f * axis + sign * c


def householder_qr(v):
    """Householder QR of v (n x m, m <= n), packed: column i of the returned matrix holds, from
    row i down, the unit axis of the i-th reflection and, above row i, column i of R; the returned
    vector is R's diagonal with its sign (R itself has |diag| on its diagonal, the signs go into
    Q)."""
    a = v.copy()
    m = a.shape[1]
    diag = np.zeros(m)
    for i in range(m):
        axis = a[i:, i]
        sq = dot(axis, axis)
        norm = math.sqrt(sq)
        x0 = float(axis[0])
        modulus, sign = (x0, 1.0) if x0 >= 0.0 else (-x0, -1.0)
        signed = sign * norm
        factor = (sq + modulus * norm) * 2.0
        axis[0] += signed
        if factor != 0.0:
            axis /= math.sqrt(factor)
            axis /= math.sqrt(dot(axis, axis))  # once more, so that the axis is of unit length
            diag[i] = -signed
            reflect(axis, a[i:, i + 1:], signum(diag[i]))
        else:  # a zero column: no reflection
            diag[i] = signed
    return a, diag


def qr_q(a, diag):
    """Q (n x m) of householder_qr's result: the identity's first m columns reflected by the
    axes from the last one to the first."""
    n, m = a.shape
    q = np.eye(n, m)
    for i in reversed(range(m)):
        reflect(a[i:, i], q[i:, i:], signum(diag[i]))
    return q


class IqnIls:
    """IQN-ILS with the Rust master's options: initial_omega relaxes the update while no usable
    secant pair is known (the first iteration of a step without reused pairs); the pairs of the
    last `reuse` steps that made any follow the current step's (newest first, at most as many
    columns as tear variables); a column whose |R_ii| is not above filter * |v_i| (the QR1
    filter) is dropped, the first such column at a time, and the QR redone."""

    def __init__(self, initial_omega, reuse, filter_):
        self.initial_omega, self.reuse, self.filter = initial_omega, reuse, filter_
        self.current = []   # (dr, dx~) of this step, newest first
        self.previous = []  # lists of pairs of earlier steps, newest step first
        self.last = None    # (r, x~) of the previous iteration of this step
        self.filtered = 0

    def begin_step(self):
        self.current = []
        self.last = None

    def end_step(self):
        if self.reuse > 0:
            if self.current:
                self.previous.insert(0, self.current)
            del self.previous[self.reuse:]
            self.current = []

    def quasi_newton(self, r, xt):
        n = len(r)
        cols = [c for c in self.current + [c for s in self.previous for c in s]
                if len(c[0]) == n][:n]
        while cols:
            v = np.column_stack([c[0] for c in cols])
            a, diag = householder_qr(v)
            m = len(cols)
            norms = [math.sqrt(dot(v[:, i], v[:, i])) for i in range(m)]
            bad = [i for i in range(m)
                   if not abs(diag[i]) > self.filter * norms[i] or norms[i] == 0.0]
            if bad:
                del cols[bad[0]]
                self.filtered += 1
                continue
            q = qr_q(a, diag)
            # b = -(Q^T r), each component summed over r's components in order
            b = np.empty(m)
            for i in range(m):
                s = q[0, i] * r[0]
                for j in range(1, n):
                    s = q[j, i] * r[j] + s
                b[i] = -s
            # back substitution with R (|diag| on its diagonal, a's upper part above it)
            for i in reversed(range(m)):
                d = abs(diag[i])
                if d == 0.0:
                    return None
                coeff = b[i] / d
                b[i] = coeff
                b[:i] = -coeff * a[:i, i] + b[:i]
            nxt = np.array(xt)
            for j, c in enumerate(cols):
                nxt = nxt + b[j] * c[1]
            return nxt.tolist()
        return None

    def update(self, x, xt):
        """x_{k+1} from x_k = x and x~_k = xt."""
        r = np.array(xt) - np.array(x)
        xt_a = np.array(xt)
        if self.last is not None:
            self.current.insert(0, (r - self.last[0], xt_a - self.last[1]))
        self.last = (r, xt_a)
        nxt = self.quasi_newton(r, xt_a)
        if nxt is None:
            return (np.array(x) + self.initial_omega * r).tolist()
        return nxt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--out", required=True, help="CSV file to write")
    args = ap.parse_args()
    with open(args.scene, "rb") as f:
        scene = tomllib.load(f)
    scene_dir = os.path.dirname(os.path.abspath(args.scene))
    exp = scene["experiment"]
    t0, stop, h = float(exp.get("start", 0.0)), float(exp["stop"]), float(exp["step"])
    cp = scene.get("coupling", {})
    scheme = cp.get("scheme", "jacobi")
    if scheme not in ("jacobi", "gauss-seidel"):
        fail(f"scheme = \"{scheme}\" is not implemented (only \"jacobi\" and \"gauss-seidel\")")
    iterative = bool(cp.get("iterative", False))
    hold = cp.get("hold", "zero")
    acc = cp.get("acceleration", {"method": "constant", "omega": 1.0})
    method = acc.get("method")
    iqn = None
    if method == "constant":
        omega = float(acc["omega"])
    elif method == "aitken":
        omega = float(acc.get("initial_omega", 0.5))
    elif method == "iqn-ils":
        iqn = IqnIls(float(acc.get("initial_omega", 0.5)), int(acc.get("reuse", 8)),
                     float(acc.get("filter", 1e-8)))
        omega = math.nan
    else:
        fail(f"acceleration method \"{method}\" is not implemented (only \"constant\", "
             "\"aitken\" and \"iqn-ils\")")
    initial_omega = omega
    min_it, max_it = int(cp.get("min_iterations", 1)), int(cp.get("max_iterations", 50))
    if cp.get("predictor", "previous") != "previous":
        fail("only predictor = \"previous\" is implemented")

    units, by_name = [], {}
    for u in scene["unit"]:
        path = u["fmu"]
        if not os.path.isabs(path):
            path = os.path.join(scene_dir, path)
        unit = Unit(u["name"], path, u.get("parameters", {}), t0, stop, u.get("feedthrough"))
        by_name[unit.name] = len(units)
        units.append(unit)

    def resolve(full):
        uname, var = full.split(".", 1)
        if uname not in by_name:
            fail(f"no unit '{uname}'")
        unit = units[by_name[uname]]
        if var not in unit.vars:
            fail(f"unit '{uname}' has no variable '{var}'")
        return by_name[uname], unit.vr(var)

    signals, links = [], []  # signal: [unit, vr, value]; link: (signal, unit, vr, name)
    signal_of = {}
    for c in scene.get("connection", []):
        src = resolve(c["from"])
        if src not in signal_of:
            signal_of[src] = len(signals)
            signals.append([src[0], src[1], 0.0, c["from"]])
            units[src[0]].outputs.append(signal_of[src])
        tos = c["to"] if isinstance(c["to"], list) else [c["to"]]
        for to in tos:
            dst = resolve(to)
            links.append((signal_of[src], dst[0], dst[1], to))
            units[dst[0]].inputs.append(len(links) - 1)

    stepped = [i for i, u in enumerate(units) if not u.feedthrough]
    feed = [i for i, u in enumerate(units) if u.feedthrough]
    # Feedthrough units in dependency order.
    order, placed = [], set()
    while len(order) < len(feed):
        progress = False
        for i in feed:
            if i in placed:
                continue
            if all(not units[signals[links[l][0]][0]].feedthrough or signals[links[l][0]][0] in placed
                   for l in units[i].inputs):
                order.append(i)
                placed.add(i)
                progress = True
        if not progress:
            fail("algebraic loop among feedthrough units")

    def upstream(s):
        """The stepped units whose outputs reach signal s, through feedthrough units."""
        found, seen, todo = set(), set(), [signals[s][0]]
        while todo:
            u = todo.pop()
            if u in seen:
                continue
            seen.add(u)
            if units[u].feedthrough:
                todo.extend(signals[links[l][0]][0] for l in units[u].inputs)
            else:
                found.add(u)
        return found

    # Sweep order of the stepped units: the scene's, else repeatedly the unit (scene order on
    # ties) with the fewest inputs fed by other stepped units not yet placed.
    if "order" in cp:
        if any(n not in by_name for n in cp["order"]):
            fail(f"coupling.order names a unit that is not in the scene: {cp['order']}")
        sweep = [by_name[n] for n in cp["order"]]
        if sorted(sweep) != stepped:
            fail("coupling.order must list every stepped unit once")
    else:
        sweep = []
        while len(sweep) < len(stepped):
            sweep.append(min((u for u in stepped if u not in sweep), key=lambda u: sum(
                1 for l in units[u].inputs
                if any(s != u and s not in sweep for s in upstream(links[l][0])))))
    groups = [sweep] if scheme == "jacobi" else [[u] for u in sweep]
    group_of = {u: g for g, us in enumerate(groups) for u in us}
    # Tear links: inputs of stepped units fed (through feedthrough units) by a unit of the same
    # or a later group.
    tear = [l for l, link in enumerate(links) if link[1] in group_of
            and any(group_of[u] >= group_of[link[1]] for u in upstream(link[0]))]
    # Explicit Gauss-Seidel passes the units still to step the latest values, feedthrough units
    # evaluated with some inputs already at t + h.
    latest = scheme == "gauss-seidel" and not iterative

    tolerances = cp.get("tolerance", [])

    def criterion(name):
        specific = [t for t in tolerances if t["variable"] == name]
        return specific or [t for t in tolerances if t["variable"] == "*"]

    criteria = [criterion(links[l][3]) for l in tear]
    if iterative and any(not c for c in criteria):
        fail("a tear variable has no tolerance")

    def holds(crit, xt, r):
        for t in crit:
            ms = []
            if "absolute" in t:
                ms.append(abs(r) <= t["absolute"])
            if "relative" in t:
                ms.append(abs(r) <= t["relative"] * abs(xt))
            ok = any(ms) if t.get("combine", "all") == "any" else all(ms)
            if not ok:
                return False
        return True

    def read(i):
        u = units[i]
        if u.outputs:
            vals = u.slave.getReal([signals[s][1] for s in u.outputs])
            for s, v in zip(u.outputs, vals):
                if not math.isfinite(v):
                    fail(f"non-finite value from {signals[s][3]}")
                signals[s][2] = v

    def evaluate(i):
        u = units[i]
        if u.inputs:
            u.slave.setReal([links[l][2] for l in u.inputs], [signals[links[l][0]][2] for l in u.inputs])
        read(i)

    for u in units:
        u.slave.enterInitializationMode()
        u.slave.exitInitializationMode()
    for i in stepped:
        read(i)
    for i in order:
        evaluate(i)
    start_values = [signals[link[0]][2] for link in links]

    def step_unit(i, t, hn, end):
        u = units[i]
        if u.inputs:
            vrs = [links[l][2] for l in u.inputs]
            if hold == "first" and u.can_interpolate:
                u.slave.setReal(vrs, [start_values[l] for l in u.inputs])
                u.slave.setRealInputDerivatives(
                    vrs, [1] * len(vrs), [(end[l] - start_values[l]) / hn for l in u.inputs])
            else:
                u.slave.setReal(vrs, [end[l] for l in u.inputs])
        u.slave.doStep(currentCommunicationPoint=t, communicationStepSize=hn)

    def sweep_once(t, hn, guess):
        """One sweep t -> t + hn: each group steps with the inputs known by then (the latest
        values) and the guesses for the rest; feedthrough units as soon as their inputs are."""
        for i in order:
            units[i].slave.doStep(currentCommunicationPoint=t, communicationStepSize=hn)
        fresh, partial, evaluated = set(), set(), set()
        end = list(guess)
        for g, group in enumerate(groups):
            for i in group:
                for l in units[i].inputs:
                    s = links[l][0]
                    end[l] = signals[s][2] if s in fresh or s in partial else guess[l]
            for i in group:
                step_unit(i, t, hn, end)
            for i in group:
                read(i)
                fresh.update(units[i].outputs)
            for i in order:
                if i not in evaluated and all(links[l][0] in fresh for l in units[i].inputs):
                    evaluate(i)
                    evaluated.add(i)
                    fresh.update(units[i].outputs)
            if latest and g + 1 < len(groups):
                for i in order:
                    if i not in evaluated and any(
                            links[l][0] in fresh or links[l][0] in partial for l in units[i].inputs):
                        evaluate(i)
                        partial.update(units[i].outputs)
        for i in order:
            if i not in evaluated:
                evaluate(i)

    records = [r["variable"] for r in scene.get("output", {}).get("record", [])]
    rec = [resolve(r) for r in records]
    rec_signal = [signal_of.get(r) for r in rec]
    out = open(args.out, "w")
    out.write(",".join(["time"] + records) + "\n")

    def record(t):
        row = [repr(t)]
        for r, s in zip(rec, rec_signal):
            row.append(repr(signals[s][2] if s is not None else units[r[0]].slave.getReal([r[1]])[0]))
        out.write(",".join(row) + "\n")

    record(t0)
    n_steps = round((stop - t0) / h)
    total_iterations = 0
    for n in range(n_steps):
        t = t0 + n * h
        hn = (stop if n + 1 == n_steps else t0 + (n + 1) * h) - t
        if iterative:
            for u in units:
                u.state = u.slave.getFMUstate()
        guess = list(start_values)
        for l in tear:
            guess[l] = 0.0 + start_values[l]  # the "previous" predictor's sum (-0.0 -> 0.0)
        if iqn:
            iqn.begin_step()
        for k in range(1, (max_it if iterative else 1) + 1):
            if k > 1:
                for u in units:
                    u.slave.setFMUstate(u.state)
            sweep_once(t, hn, guess)
            x_tilde = [signals[links[l][0]][2] for l in tear]
            if not iterative:
                break
            converged = all(holds(c, xt, xt - guess[l]) for c, xt, l in zip(criteria, x_tilde, tear))
            if converged and k >= min_it:
                break
            if k == max_it:
                fail(f"no convergence at t = {t} after {k} iterations")
            residual = [xt - guess[l] for xt, l in zip(x_tilde, tear)]
            if method == "aitken":
                # Aitken: each step's first update uses the initial omega, later ones
                # omega <- -omega r_prev.(r - r_prev) / |r - r_prev|^2 (kept when the
                # denominator is zero); no bounds.
                if k == 1:
                    omega = initial_omega
                else:
                    num = den = 0.0
                    for r, p in zip(residual, previous):
                        d = r - p
                        num += p * d
                        den += d * d
                    if den > 0.0:
                        omega = -omega * num / den
                previous = residual
            if iqn:
                nxt = iqn.update([guess[l] for l in tear], x_tilde)
                for v, l in zip(nxt, tear):
                    guess[l] = v
            else:
                for r, l in zip(residual, tear):
                    guess[l] += omega * r
            for l in tear:
                if not math.isfinite(guess[l]):
                    fail(f"the {method} update gave a non-finite iterate {guess[l]} for "
                         f"{links[l][3]} at t = {t}")
        if iqn:
            iqn.end_step()
        total_iterations += k
        if iterative:
            for u in units:
                u.slave.freeFMUstate(u.state)
        start_values = [signals[link[0]][2] for link in links]
        record(stop if n + 1 == n_steps else t0 + (n + 1) * h)
    out.close()
    filtered = f", {iqn.filtered} IQN-ILS columns filtered" if iqn else ""
    print(f"py_master: {n_steps} steps, {total_iterations / max(n_steps, 1):.3f} iterations per "
          f"step{filtered}")
    for u in units:
        u.slave.terminate()
        u.slave.freeInstance()


if __name__ == "__main__":
    main()
