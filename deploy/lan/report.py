#!/usr/bin/env python3
"""Report of `lan.sh compare`: network:direct with kernel loss vs network:emulated with the same
loss in datri-channel. Reads DIR/probe.json (datri_lan_probe at the estimator's host),
DIR/metrics.json (estimator) and, for the emulated run, DIR/channel.json. Markdown on stdout.
"""
import argparse
import json
import os


def pct(xs, q):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    k = (len(xs) - 1) * q
    i = int(k)
    j = min(i + 1, len(xs) - 1)
    return xs[i] + (xs[j] - xs[i]) * (k - i)


def load(d, name):
    p = os.path.join(d, name)
    return json.load(open(p)) if os.path.exists(p) else None


def summary(d):
    pr = load(d, "probe.json")
    me = load(d, "metrics.json")
    out = {"steps": pr["steps_per_agent"], "agents": {}, "metrics": me}
    for aid, a in sorted(pr["agents"].items(), key=lambda kv: int(kv[0])):
        aoi = [x for x in a["aoi_s"] if x >= 0]
        n = max(1, pr["steps_per_agent"])
        out["agents"][aid] = {
            "states": a["states"] / n, "dets": a["detections"] / n, "both": a["both"] / n,
            "aoi_mean": sum(aoi) / len(aoi) if aoi else float("nan"),
            "aoi_p50": pct(aoi, 0.5), "aoi_p90": pct(aoi, 0.9), "aoi_p99": pct(aoi, 0.99),
            "aoi_n": len(aoi),
            "delay_p50_ms": 1e3 * pct(a["det_delay_s"], 0.5),
            "delay_p99_ms": 1e3 * pct(a["det_delay_s"], 0.99),
        }
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--loss", type=float, required=True)
    ap.add_argument("--vendor", default="fastdds")
    ap.add_argument("--discovery", default="multicast")
    ap.add_argument("--config", default="", help="the scenario file (its name heads the report)")
    ap.add_argument("direct")
    ap.add_argument("emulated")
    a = ap.parse_args()
    runs = {"direct": summary(a.direct), "emulated": summary(a.emulated)}
    p = a.loss
    print("# datri: real network (direct) vs emulated channel\n")
    print(f"Scenario `{os.path.basename(a.config)}`, DDS {a.vendor} ({a.discovery} discovery), "
          f"network namespaces on one bridge. direct: `iptables -m statistic --probability {p}` "
          f"DROP on every UDP datagram leaving an agent's host; emulated: datri-channel with "
          f"Bernoulli drop {p} per link and record, fixed 0 s interval (every step sent) and "
          f"0 s latency. AoI in simulated seconds, at the estimator, every step.\n")
    print("## Delivered fraction at the estimator (distinct steps received / steps generated)\n")
    print("| run | agent | steps | AgentState | Detection | both (a usable record) |")
    print("|---|---|---|---|---|---|")
    for name, r in runs.items():
        for aid, s in r["agents"].items():
            print(f"| {name} | {aid} | {r['steps']} | {s['states']:.3f} | {s['dets']:.3f} | "
                  f"{s['both']:.3f} |")
    print(f"\nExpected: direct, each message its own datagram: {1 - p:.3f} per message, "
          f"{(1 - p) ** 2:.3f} for both of a step; emulated: {1 - p:.3f} (a record is one "
          f"unit).\n")
    print("## AoI at the estimator [simulated s] and one-way delay of detections [simulated ms]\n")
    print("| run | agent | mean | p50 | p90 | p99 | samples | delay p50 | delay p99 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, r in runs.items():
        for aid, s in r["agents"].items():
            print(f"| {name} | {aid} | {s['aoi_mean']:.4f} | {s['aoi_p50']:.4f} | "
                  f"{s['aoi_p90']:.4f} | {s['aoi_p99']:.4f} | {s['aoi_n']} | "
                  f"{s['delay_p50_ms']:.2f} | {s['delay_p99_ms']:.2f} |")
    ch = load(a.emulated, "channel.json")
    if ch is not None:
        print("\n## datri-channel's own counters (emulated run)\n")
        print("```\n" + json.dumps(ch, indent=1)[:3000] + "\n```")
    print("\n## Estimator metrics\n")
    print("| run | RMSE (m) | tri valid % | visibility % | conv. steps | coll. % | track loss |")
    print("|---|---|---|---|---|---|---|")
    for name, r in runs.items():
        eps = r["metrics"]["episodes"]

        def f(k):
            v = [e[k] for e in eps if k != "rmse_m" or e.get("has_rmse", True)]
            return sum(v) / len(v) if v else float("nan")
        print(f"| {name} | {f('rmse_m'):.3f} | {f('tri_valid_pct'):.1f} | "
              f"{f('visibility_pct'):.1f} | {f('convergence_steps'):.1f} | "
              f"{f('collisions_pct'):.2f} | {f('track_loss'):.1f} |")


if __name__ == "__main__":
    main()
