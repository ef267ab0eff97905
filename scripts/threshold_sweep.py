#!/usr/bin/env python3
"""Which adaptive-precision threshold T is best (issue 4), measured two ways
for each model, with Qm = Q. Prints two Markdown tables.

1. The final level: encodes with --adaptive --threshold T, measures the RMS
   surface distance to the original with `pwmesh distance`, and compares the
   size with what uniform quantization needs for the same RMS. The uniform
   curve is pwmesh lossless at Q-4 .. Q; an adaptive point's saving is
   1 - its bpv over the uniform bpv at its RMS, interpolated linearly in
   log(RMS). Positive: adaptive precision pays for itself at that T.
2. The whole progressive curve, from `pwmesh compare --threshold T`: the
   adaptive levels' rate against the uniform levels' at equal RMS (the mean
   of log(adaptive bpv / uniform bpv) over the RMS range both reach,
   piecewise linear in log RMS; negative: adaptive needs fewer bits), and
   compare's BD-rate of each against Draco cl10's qp sweep. BD-rate only
   compares over the overlap, which shrinks as T drops, so read the first
   column first.

Usage: scripts/threshold_sweep.py [--models DIR] [--pwmesh BIN] [--quant Q]
                                  [--thresholds 50,100,...] [MODEL ...]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

DEFAULT_MODELS = ["fandisk.obj", "cow.obj", "horse.off", "feline.off", "armadillo.obj", "venus_body.off"]


def run(args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def point(pwmesh, model, tmp, extra, tag):
    """bpv and RMS/diag of the final level of one encoding."""
    stream = os.path.join(tmp, tag + ".pwm")
    mesh = os.path.join(tmp, tag + ".ply")
    enc = json.loads(run([pwmesh, "encode", model, stream, "--json"] + extra))
    run([pwmesh, "decode", stream, mesh])
    dist = json.loads(run([pwmesh, "distance", model, mesh, "--json"]))
    return enc["bpv"], dist["rmsDiag"]


def log_rate_at(curve, log_rms):
    """log bpv of a (bpv, rms) curve at this log RMS, piecewise linear."""
    pts = sorted((math.log(r), math.log(b)) for b, r in curve if b > 0 and r > 0)
    for (r0, b0), (r1, b1) in zip(pts, pts[1:]):
        if r0 <= log_rms <= r1 and r1 > r0:
            return b0 + (log_rms - r0) / (r1 - r0) * (b1 - b0)
    return None


def rate_difference(a, b, steps=200):
    """Mean of log(bpv_a / bpv_b) at equal RMS over the range both curves reach, as a percentage."""
    la = [math.log(r) for _, r in a if r > 0]
    lb = [math.log(r) for _, r in b if r > 0]
    lo, hi = max(min(la), min(lb)), min(max(la), max(lb))
    if hi <= lo:
        return None
    diffs = []
    for i in range(steps + 1):
        x = lo + (hi - lo) * i / steps
        ya, yb = log_rate_at(a, x), log_rate_at(b, x)
        if ya is not None and yb is not None:
            diffs.append(ya - yb)
    return 100 * (math.exp(sum(diffs) / len(diffs)) - 1) if diffs else None


def bd_rates(pwmesh, model, q, t):
    """Adaptive against uniform pwmesh at equal RMS, and the BD-rate of each against Draco cl10."""
    j = json.loads(run([pwmesh, "compare", model, "--quant", str(q), "--threshold", str(t), "--runs", "1", "--json"]))
    curve = lambda k: [(l["bpv"], l["rmsDiag"]) for l in j[k]["levels"]]
    return j.get("bdRateVsDraco"), j.get("bdRateAdaptiveVsDraco"), rate_difference(curve("oursAdaptive"), curve("ours"))


def uniform_bpv_at(curve, rms):
    """bpv of the uniform curve at this RMS (log-linear), or None outside it."""
    pts = sorted(curve, key=lambda p: p[1])
    for (b0, r0), (b1, r1) in zip(pts, pts[1:]):
        if r0 <= rms <= r1 and r1 > r0 > 0:
            t = (math.log(rms) - math.log(r0)) / (math.log(r1) - math.log(r0))
            return b0 + t * (b1 - b0)
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="../shared/models")
    ap.add_argument("--pwmesh", default="build/release/converter/pwmesh")
    ap.add_argument("--quant", type=int, default=12)
    ap.add_argument("--thresholds", default="50,100,200,400,600,1000")
    ap.add_argument("model", nargs="*")
    a = ap.parse_args()
    thresholds = [int(t) for t in a.thresholds.split(",")]
    names = a.model or DEFAULT_MODELS
    models = [os.path.join(a.models, n) for n in names if os.path.exists(os.path.join(a.models, n))]
    if not models:
        sys.exit("threshold_sweep.py: no models found in " + a.models)
    q = a.quant
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=2) as pool:
        jobs = {}
        for m in models:
            base = os.path.splitext(os.path.basename(m))[0]
            for u in range(q - 4, q + 1):
                jobs[(m, "u", u)] = pool.submit(point, a.pwmesh, m, tmp, ["--quant", str(u)], "%s_u%d" % (base, u))
            for t in thresholds:
                jobs[(m, "a", t)] = pool.submit(point, a.pwmesh, m, tmp, ["--quant", str(q), "--adaptive", "--threshold", str(t)],
                                                "%s_a%d" % (base, t))
            for t in thresholds:
                jobs[(m, "bd", t)] = pool.submit(bd_rates, a.pwmesh, m, q, t)
        results = {k: f.result() for k, f in jobs.items()}

    print("Adaptive precision at Qm = %d against uniform quantization at equal RMS (saving: 1 - adaptive bpv / uniform bpv)." % q)
    print()
    print("| model | uniform Q%d bpv, RMS/diag | " % q + " | ".join("T = %d: bpv, RMS/diag, saving" % t for t in thresholds) + " |")
    print("|---|---|" + "---|" * len(thresholds))
    savings = {t: [] for t in thresholds}
    for m in models:
        curve = [results[(m, "u", u)] for u in range(q - 4, q + 1)]
        ub, ur = results[(m, "u", q)]
        cells = []
        for t in thresholds:
            b, r = results[(m, "a", t)]
            ref = uniform_bpv_at(curve, r)
            if ref:
                s = 1 - b / ref
                savings[t].append(s)
                cells.append("%.2f, %.2e, %+.1f%%" % (b, r, 100 * s))
            else:
                cells.append("%.2f, %.2e, —" % (b, r))
        print("| %s | %.2f, %.2e | " % (os.path.splitext(os.path.basename(m))[0], ub, ur) + " | ".join(cells) + " |")
    print("| mean saving | | " + " | ".join(("%+.1f%%" % (100 * sum(v) / len(v))) if v else "—" for v in savings.values()) + " |")
    print()
    print("Over all levels (`pwmesh compare`): adaptive against uniform at equal RMS; then BD-rate against Draco cl10, uniform and adaptive at each T.")
    print()
    print("| model | adaptive vs uniform: " + " | ".join("T = %d" % t for t in thresholds) + " | BD-rate vs Draco: uniform | " +
          " | ".join("T = %d" % t for t in thresholds) + " |")
    print("|---|" + "---|" * (2 * len(thresholds) + 1))
    fmt = lambda v: "%+.1f%%" % v if v is not None else "n/a"
    means = {t: [] for t in thresholds}
    versus = {t: [] for t in thresholds}
    uniforms = []
    for m in models:
        uniform = results[(m, "bd", thresholds[0])][0]
        if uniform is not None:
            uniforms.append(uniform)
        cells, vs = [], []
        for t in thresholds:
            _, v, d = results[(m, "bd", t)]
            if v is not None:
                means[t].append(v)
            if d is not None:
                versus[t].append(d)
            cells.append(fmt(v))
            vs.append(fmt(d))
        print("| %s | " % os.path.splitext(os.path.basename(m))[0] + " | ".join(vs) + " | %s | " % fmt(uniform) + " | ".join(cells) + " |")
    mean = lambda v: sum(v) / len(v) if v else None
    print("| mean | " + " | ".join(fmt(mean(v)) for v in versus.values()) + " | %s | " % fmt(mean(uniforms)) +
          " | ".join(fmt(mean(v)) for v in means.values()) + " |")


if __name__ == "__main__":
    main()
