#!/usr/bin/env python3
"""The tables of docs/ba.md "Study" from the folders benchmark/ba_study.sh wrote.

    benchmark/ba_study_tables.py OUT
"""
import csv
import math
import re
import statistics
import sys
from pathlib import Path


def rows(csv_path):
    with open(csv_path) as f:
        return [r for r in csv.DictReader(f) if r["status"] == "ok"]


def mean(values):
    v = [float(x) for x in values if x not in ("", None) and math.isfinite(float(x))]
    return statistics.mean(v) if v else float("nan")


def median(values):
    v = [float(x) for x in values if x not in ("", None) and math.isfinite(float(x))]
    return statistics.median(v) if v else float("nan")


def main():
    out = Path(sys.argv[1])
    print("| scenario | estimator | runs | final drift % | ATE pos-yaw (m) | xi RMSE X_v, Y_l, Y_r (m) | xi RMSE alpha_l, alpha_r "
          "| xi inside 3 sigma after 30 s (worst component) | ms per keyframe median | p99 |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for scenario in ["short", "hills", "terrain-tour", "paper-loop"]:
        path = out / scenario / "montecarlo.csv"
        if not path.exists():
            continue
        runs = rows(path)
        for variant, label in [("xi", "filter"), ("ba-xi", "BA")]:
            r = [x for x in runs if x["variant"] == variant]
            if not r:
                continue
            col = lambda c: [x[c] for x in r]
            print("| %s | %s | %d | %.3f | %.3f | %.3f, %.3f, %.3f | %.4f, %.4f | %.2f | %.2f | %.1f |" % (
                scenario, label, len(r), mean(col("drift_percent")), mean(col("ate_posyaw_rmse_m")),
                mean(col("xi_rmse_X_v_m")), mean(col("xi_rmse_Y_l_m")), mean(col("xi_rmse_Y_r_m")),
                mean(col("xi_rmse_alpha_l")), mean(col("xi_rmse_alpha_r")), mean(col("xi_settled_inside_worst")),
                median(col("keyframe_ms_median")), median(col("keyframe_ms_p99"))))
    print()
    print("Filter-and-BA rows (montecarlo.md of each scenario):")
    print()
    print("| scenario | ATE pos-yaw (m) filter / BA | ratio | drift % filter / BA | ratio | xi alpha RMSE filter / BA | xi worst "
          "inside 3 sigma after 30 s filter / BA | ms per keyframe filter (median, p99) | BA (median, p99) | BA / filter "
          "time | filter within 1.2x at >= 5x less time |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for scenario in ["short", "hills", "terrain-tour", "paper-loop"]:
        md = out / scenario / "montecarlo.md"
        if md.exists():
            for line in md.read_text().splitlines():
                if line.startswith("| xi / ba-xi"):
                    print(line.replace("| xi / ba-xi", "| " + scenario, 1))
    images = out / "paper-loop-1-images"
    for estimator in ["filter", "ba"]:
        report = images / estimator / "report.md"
        if not report.exists():
            continue
        text = report.read_text()
        pick = lambda key: (re.search(r"\| " + re.escape(key) + r" \| ([^|]*) \|", text) or [None, "-"])[1].strip()
        print("\npaper-loop seed 1 from images, %s: drift %s; ATE %s; xi RMSE %s; inside after 30 s %s; per keyframe %s" % (
            estimator, pick("final drift (x, y, z; norm)"), pick("ATE (pos-yaw aligned)"),
            pick("xi RMSE [X_v, Y_l, Y_r, a_l, a_r]"),
            pick("xi inside 3 sigma after 30 s (fraction; nan: no keyframe after it)"), pick("estimator per keyframe")))


if __name__ == "__main__":
    main()
