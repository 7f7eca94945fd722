#!/usr/bin/env python3
"""Compares the estimator's metrics.json of a LAN run with a loopback run of the same scenario.

  compare_metrics.py [--tol F] LOOPBACK.json LOOPBACK2.json LAN.json

Exact: the number of episodes and the steps of every episode (same seed and scenario: the
episode schedule does not depend on the network). Within tolerance: the means over the episodes. The
distributed system runs on the wall clock, so two loopback runs of the same seed already differ
(which packet makes it into which step); the allowed difference of a metric is
    tol * (2 * |loopback - loopback2| + floor + rel * |loopback|)
i.e. twice the run-to-run spread measured on this machine, plus a floor for the case where the
two loopback runs happen to agree. Exit status 0 when everything is within bounds.
"""
import argparse
import json
import sys

# metric: (absolute floor, relative part)
BOUNDS = {
    "rmse_m": (0.15, 0.25),
    "tri_valid_pct": (8.0, 0.0),
    "visibility_pct": (8.0, 0.0),
    "convergence_steps": (15.0, 0.3),
    "collisions_pct": (2.0, 0.0),
    "track_loss": (2.0, 0.5),
}


def episode_mean(run, m):
    """Mean of a metric over the run's episodes (RMSE over the episodes that have one)."""
    vals = [e[m] for e in run["episodes"] if m != "rmse_m" or e.get("has_rmse", True)]
    return sum(vals) / len(vals) if vals else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tol", type=float, default=1.0)
    ap.add_argument("loopback")
    ap.add_argument("loopback2")
    ap.add_argument("lan")
    a = ap.parse_args()
    ref, ref2, lan = (json.load(open(f)) for f in (a.loopback, a.loopback2, a.lan))
    ok = True
    steps = [[e["steps"] for e in r["episodes"]] for r in (ref, ref2, lan)]
    same = steps[0] == steps[1] == steps[2]
    print(f"episodes/steps  loopback {steps[0]}  loopback2 {steps[1]}  lan {steps[2]}  "
          f"{'OK' if same else 'DIFFERENT'}")
    ok &= same
    print(f"{'metric':<18}{'loopback':>10}{'loopback2':>11}{'lan':>10}{'|lan-lo|':>10}{'allowed':>10}")
    for m, (floor, rel) in BOUNDS.items():
        r, r2, l = (episode_mean(x, m) for x in (ref, ref2, lan))
        if r is None or l is None:
            print(f"{m:<18} missing")
            continue
        allowed = a.tol * (2 * abs(r - r2) + floor + rel * abs(r))
        diff = abs(l - r)
        good = diff <= allowed
        ok &= good
        print(f"{m:<18}{r:>10.3f}{r2:>11.3f}{l:>10.3f}{diff:>10.3f}{allowed:>10.3f}  "
              f"{'OK' if good else 'OUT OF BOUNDS'}")
    print("RESULT", "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
