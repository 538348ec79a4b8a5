#!/usr/bin/env python3
"""deploy/grafana/vts-dashboard.json is a Grafana dashboard an on-call engineer can rely on: valid
JSON with panels, the four views it promises (latency percentiles, decisions/s, queue depth, error
rate), and every vts_* series it queries is one the server registers (server/metrics.cc), so a
renamed metric cannot leave an empty panel behind."""
import argparse
import json
import re
import sys

from check_report import report

REQUIRED_VIEWS = {
    "latency percentiles": "histogram_quantile",
    "decisions per second": "vts_requests_total",
    "queue depth": "vts_queue_depth",
    "error rate": 'code!="OK"',
}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--dashboard", required=True)
    parser.add_argument("--metrics_source", required=True)
    args = parser.parse_args()
    try:
        dashboard = json.load(open(args.dashboard))
    except ValueError as e:
        print(f"FAIL: {args.dashboard} is not JSON: {e}")
        return 1
    registered = set(re.findall(r"\"(vts_[a-z_]+)\"", open(args.metrics_source).read()))
    # Histograms are also queried by their _bucket/_count/_sum series.
    exported = registered | {n + s for n in registered for s in ("_bucket", "_count", "_sum")}
    failures = []
    panels = dashboard.get("panels", [])
    if not panels:
        failures.append("no panels")
    for panel in panels:
        exprs = [t.get("expr", "") for t in panel.get("targets", [])]
        if not exprs:
            failures.append(f"panel '{panel.get('title')}' has no query")
        for name in {n for e in exprs for n in re.findall(r"\bvts_[a-z_]+", e)}:
            if name not in exported:
                failures.append(f"panel '{panel.get('title')}' queries {name}, which the server "
                                "does not export")
    for view, needle in REQUIRED_VIEWS.items():
        if not any(view in p.get("title", "").lower() and
                   any(needle in t.get("expr", "") for t in p.get("targets", []))
                   for p in panels):
            failures.append(f"no '{view}' panel querying {needle}")
    return report(failures, f"{len(panels)} panels over {len(registered)} registered metrics")


if __name__ == "__main__":
    sys.exit(main())
