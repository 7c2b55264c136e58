#!/usr/bin/env python3
"""Plots of skidvio runs (docs/evaluation.md "Plots").

    scripts/plot_run.py RUN_DIR [RUN_DIR ...] [--dataset DIR] [--out DIR]
                        [--labels xi,ordinary] [--align none|posyaw]

Each RUN_DIR holds trajectory.tum (T_G_O per keyframe) and, optionally,
xi.csv (xi and its sigmas per keyframe). The dataset (--dataset, or the
"dataset" entry of RUN_DIR/report.json) gives groundtruth/data.csv and
truth/xi.csv when it has them. Writes into --out (default: the first RUN_DIR):

    trajectory_top.png   top view (x-y) of every run with the ground truth
    xi.png               the five xi components over time with +-3 sigma
                         envelopes and the truth (the paper's convergence figure);
                         grey where the first run's timing.csv flags xi degenerate
    position_error.png   |p_est - p_gt| over time (needs ground truth)
    gps_track.png        with gps0/data.csv: every run fitted (2-D position
                         and yaw, as `skidvio eval`) onto the GPS track
    gps_residual.png     the horizontal distance to each GPS fix over time

Without matplotlib it prints a notice and exits 0: a run never fails for a plot.
"""
import argparse
import json
import math
import os
import sys

XI_NAMES = ["X_v [m]", "Y_l [m]", "Y_r [m]", "alpha_l", "alpha_r"]
# Paper style (Fig. "traj_gps"): truth red solid, with xi black dash-dot, without xi blue dotted.
RUN_STYLES = [("black", "-."), ("tab:blue", ":"), ("tab:green", "--"), ("tab:purple", "-."), ("tab:orange", ":")]


def import_pyplot():
    """matplotlib.pyplot with the file-only backend, or None.

    The python3 first on PATH may not be Debian's (which has python3-matplotlib);
    then this re-runs the script once with /usr/bin/python3.
    """
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        system = "/usr/bin/python3"
        if (os.environ.get("SKIDVIO_PLOT_REEXEC") != "1" and os.path.exists(system)
                and os.path.realpath(sys.executable) != os.path.realpath(system)):
            os.environ["SKIDVIO_PLOT_REEXEC"] = "1"
            try:
                os.execv(system, [system] + sys.argv)
            except OSError:
                pass
        return None


# ------------------------------------------------------------------ readers

def data_rows(path, sep):
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            yield number, (line.split(sep) if sep else line.split())


def read_tum(path):
    """[(t_s, (x, y, z))] of a TUM file."""
    out = []
    for number, v in data_rows(path, None):
        if len(v) != 8:
            raise ValueError("%s:%d: expected 8 fields, got %d" % (path, number, len(v)))
        out.append((float(v[0]), (float(v[1]), float(v[2]), float(v[3]))))
    return out


def read_groundtruth(path):
    """[(t_s, (x, y, z))] of an ASL groundtruth/data.csv."""
    out = []
    for number, v in data_rows(path, ","):
        if len(v) != 8:
            raise ValueError("%s:%d: expected 8 fields, got %d" % (path, number, len(v)))
        out.append((int(v[0]) * 1e-9, (float(v[1]), float(v[2]), float(v[3]))))
    return out


def read_gps(path):
    """[(t_s, (x, y, z))] of an ASL gps0/data.csv."""
    out = []
    for number, v in data_rows(path, ","):
        if len(v) != 4:
            raise ValueError("%s:%d: expected 4 fields, got %d" % (path, number, len(v)))
        out.append((int(v[0]) * 1e-9, (float(v[1]), float(v[2]), float(v[3]))))
    return out


def read_xi(path):
    """[(t_s, [5 values], [5 sigmas] or None)] of an xi.csv."""
    out = []
    for number, v in data_rows(path, ","):
        if len(v) not in (6, 11):
            raise ValueError("%s:%d: expected 6 or 11 fields, got %d" % (path, number, len(v)))
        vals = [float(x) for x in v[1:6]]
        sig = [float(x) for x in v[6:11]] if len(v) == 11 else None
        out.append((int(v[0]) * 1e-9, vals, sig))
    return out


def read_degenerate(path):
    """[(t_s, flag)] from the xi_degenerate column of a timing.csv; [] without that column."""
    with open(path) as f:
        header = f.readline().lstrip("#").strip().split(",")
    if "xi_degenerate" not in header:
        return []
    col = header.index("xi_degenerate")
    out = []
    for number, v in data_rows(path, ","):
        if len(v) != len(header):
            raise ValueError("%s:%d: expected %d fields, got %d" % (path, number, len(header), len(v)))
        out.append((int(v[0]) * 1e-9, v[col].strip() == "1"))
    return out


def flagged_spans(flags):
    """[(t_begin, t_end)] of consecutive flagged keyframes (each span ends at the next keyframe)."""
    spans, begin = [], None
    for k, (t, flag) in enumerate(flags):
        if flag and begin is None:
            begin = t
        if begin is not None and (not flag or k == len(flags) - 1):
            spans.append((begin, t))
            begin = None
    return spans


# ------------------------------------------------------------------ helpers

def nearest_index(times, t, start):
    """Index of the element of sorted `times` nearest to t, searching from start."""
    k = start
    while k + 1 < len(times) and times[k + 1] <= t:
        k += 1
    if k + 1 < len(times) and abs(times[k + 1] - t) < abs(times[k] - t):
        return k + 1, k
    return k, k


def fit_posyaw(est_xy, target_xy):
    """(cos yaw, sin yaw, tx, ty) of the least-squares 2-D rotation + translation
    moving est_xy onto target_xy (equal-length lists of (x, y))."""
    n = float(len(est_xy))
    me = [sum(e[i] for e in est_xy) / n for i in range(2)]
    mg = [sum(g[i] for g in target_xy) / n for i in range(2)]
    a = b = 0.0
    for e, g in zip(est_xy, target_xy):
        ex, ey, gx, gy = e[0] - me[0], e[1] - me[1], g[0] - mg[0], g[1] - mg[1]
        a += ex * gx + ey * gy
        b += ex * gy - ey * gx
    yaw = math.atan2(b, a)
    c, s = math.cos(yaw), math.sin(yaw)
    return c, s, mg[0] - (c * me[0] - s * me[1]), mg[1] - (s * me[0] + c * me[1])


def position_errors(est, gt, align, max_diff_s=0.01):
    """[(t_s, |p_gt - T p_est|)] at the estimate stamps with a truth pose within max_diff_s."""
    gt_t = [t for t, _ in gt]
    pairs, k = [], 0
    for t, p in est:
        j, k = nearest_index(gt_t, t, k)
        if abs(gt_t[j] - t) <= max_diff_s:
            pairs.append((t, p, gt[j][1]))
    if not pairs:
        return []
    c, s, tx, ty = 1.0, 0.0, 0.0, 0.0
    if align == "posyaw" and len(pairs) >= 2:
        c, s, tx, ty = fit_posyaw([q[1] for q in pairs], [q[2] for q in pairs])
        tz = sum(q[2][2] - q[1][2] for q in pairs) / len(pairs)
    else:
        tz = 0.0
    out = []
    for t, e, g in pairs:
        x, y, z = c * e[0] - s * e[1] + tx, s * e[0] + c * e[1] + ty, e[2] + tz
        out.append((t, math.sqrt((g[0] - x) ** 2 + (g[1] - y) ** 2 + (g[2] - z) ** 2)))
    return out


def interpolate(est, t):
    """The estimate's position linearly interpolated at t, None outside its span."""
    lo, hi = 0, len(est) - 1
    if not est or t < est[0][0] or t > est[-1][0]:
        return None
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if est[mid][0] <= t:
            lo = mid
        else:
            hi = mid
    (t0, p0), (t1, p1) = est[lo], est[hi]
    a = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
    return tuple(p0[i] + a * (p1[i] - p0[i]) for i in range(3))


def fit_to_gps(est, gps):
    """[(t_s, (x, y) fitted, (x, y) gps)]: the estimate at each GPS stamp, moved
    by the 2-D position + yaw fit (least squares) onto the fixes."""
    pairs = [(t, q, g) for t, g in gps for q in [interpolate(est, t)] if q is not None]
    if len(pairs) < 2:
        return []
    c, s, tx, ty = fit_posyaw([q[1] for q in pairs], [q[2] for q in pairs])
    return [(t, (c * e[0] - s * e[1] + tx, s * e[0] + c * e[1] + ty), (g[0], g[1])) for t, e, g in pairs]


def plot_gps(plt, runs, gps, t0, track_path, residual_path):
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot([p[0] for _, p in gps], [p[1] for _, p in gps], ".", color="red", ms=2.5, label="GPS fixes")
    fitted = []
    for k, (label, est, _) in enumerate(runs):
        pairs = fit_to_gps(est, gps)
        fitted.append((label, pairs))
        if not pairs:
            print("plot_run: %s: no keyframes inside the GPS span" % label)
            continue
        color, style = RUN_STYLES[k % len(RUN_STYLES)]
        rmse = math.sqrt(sum((q[0] - g[0]) ** 2 + (q[1] - g[1]) ** 2 for _, q, g in pairs) / len(pairs))
        ax.plot([q[0] for _, q, _ in pairs], [q[1] for _, q, _ in pairs], color=color, ls=style, lw=1.3,
                label="%s (RMSE %.2f m)" % (label, rmse))
    finish_map(fig, ax, "east [m]", "north [m]", "Runs fitted onto the GPS track (2-D position + yaw)", track_path)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (label, pairs) in enumerate(fitted):
        if not pairs:
            continue
        color, style = RUN_STYLES[k % len(RUN_STYLES)]
        ax.plot([t - t0 for t, _, _ in pairs], [math.hypot(q[0] - g[0], q[1] - g[1]) for _, q, g in pairs],
                color=color, ls=style, lw=1.2, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("horizontal distance to GPS [m]")
    ax.set_title("GPS residual after the fit")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(residual_path, dpi=120)
    plt.close(fig)


def dataset_of(run_dir):
    """The dataset folder named in RUN_DIR/report.json, if any."""
    path = os.path.join(run_dir, "report.json")
    try:
        with open(path) as f:
            report = json.load(f)
    except (OSError, ValueError):
        return None
    for key in ("dataset", "dataset_dir"):
        value = report.get(key) if isinstance(report, dict) else None
        if isinstance(value, str):
            return value
        if isinstance(value, dict) and isinstance(value.get("path"), str):
            return value["path"]
    return None


# ------------------------------------------------------------------- plots

def finish_map(fig, ax, xlabel, ylabel, title, out_path):
    """Equal-scale map axes with grid and legend, saved and closed."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out_path, dpi=120)


def plot_top_view(plt, runs, gt, out_path):
    fig, ax = plt.subplots(figsize=(7, 6))
    if gt:
        ax.plot([p[0] for _, p in gt], [p[1] for _, p in gt], color="red", lw=1.6, label="ground truth")
    for k, (label, est, _) in enumerate(runs):
        color, style = RUN_STYLES[k % len(RUN_STYLES)]
        ax.plot([p[0] for _, p in est], [p[1] for _, p in est], color=color, ls=style, lw=1.3, label=label)
    first = runs[0][1][0][1] if runs and runs[0][1] else (gt[0][1] if gt else None)
    if first:
        ax.plot([first[0]], [first[1]], marker="o", color="green", ls="none", label="start")
    finish_map(fig, ax, "x [m]", "y [m]", "Top view (T_G_O)", out_path)
    plt.close(fig)


def plot_xi(plt, runs, xi_truth, t0, out_path, degenerate=()):
    fig, axes = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    for i, ax in enumerate(axes):
        for k, (begin, end) in enumerate(flagged_spans(degenerate)):
            ax.axvspan(begin - t0, end - t0, color="tab:orange", alpha=0.12, lw=0, zorder=0,
                       label="%s: xi degenerate" % runs[0][0] if i == 0 and k == 0 else None)
        for k, (label, _, xi) in enumerate(runs):
            if not xi:
                continue
            color, _ = RUN_STYLES[k % len(RUN_STYLES)]
            t = [r[0] - t0 for r in xi]
            v = [r[1][i] for r in xi]
            ax.plot(t, v, color=color, lw=1.2, label=label)
            if all(r[2] is not None for r in xi):
                lo = [r[1][i] - 3.0 * r[2][i] for r in xi]
                hi = [r[1][i] + 3.0 * r[2][i] for r in xi]
                ax.fill_between(t, lo, hi, color=color, alpha=0.15, lw=0,
                                label="%s +-3 sigma" % label if i == 0 else None)
        if xi_truth:
            ax.plot([r[0] - t0 for r in xi_truth], [r[1][i] for r in xi_truth], color="red", ls="--", lw=1.2, zorder=5,
                    label="truth")
        ax.set_ylabel(XI_NAMES[i])
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize="small")
    axes[0].set_title("Kinematic parameters xi with +-3 sigma envelopes")
    axes[-1].set_xlabel("time [s]")
    # Zoom on the estimates: an early, wide envelope would flatten the rest.
    for i, ax in enumerate(axes):
        values = [r[1][i] for _, _, xi in runs if xi for r in xi]
        values += [r[1][i] for r in xi_truth] if xi_truth else []
        if values:
            lo, hi = min(values), max(values)
            pad = max(0.25 * (hi - lo), 1e-3)
            ax.set_ylim(lo - pad, hi + pad)
    fig.tight_layout()
    fig.savefig(out_path, dpi=120)
    plt.close(fig)


def plot_position_error(plt, runs, gt, align, t0, out_path):
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (label, est, _) in enumerate(runs):
        err = position_errors(est, gt, align)
        if not err:
            print("plot_run: %s: no estimate pose within 0.01 s of a ground-truth pose" % label)
            continue
        color, style = RUN_STYLES[k % len(RUN_STYLES)]
        ax.plot([t - t0 for t, _ in err], [e for _, e in err], color=color, ls=style, lw=1.3, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position error [m]")
    ax.set_title("Position error over time (alignment: %s)" % align)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(out_path, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run folders with trajectory.tum [and xi.csv]")
    ap.add_argument("--dataset", help="dataset folder (groundtruth/data.csv, truth/xi.csv, gps0/data.csv)")
    ap.add_argument("--out", help="folder for the PNGs (default: the first RUN_DIR)")
    ap.add_argument("--labels", help="comma-separated legend labels, one per RUN_DIR (default: folder names)")
    ap.add_argument("--align", choices=["none", "posyaw"], default="none",
                    help="alignment for the position-error plot (default none: G is the start pose)")
    args = ap.parse_args()

    plt = import_pyplot()
    if plt is None:
        print("plot_run: matplotlib is not installed (Debian: apt-get install python3-matplotlib); no plots written")
        return 0

    labels = args.labels.split(",") if args.labels else [os.path.basename(os.path.normpath(r)) for r in args.runs]
    if len(labels) != len(args.runs):
        print("plot_run: error: %d labels for %d run folders" % (len(labels), len(args.runs)), file=sys.stderr)
        return 1
    runs = []
    try:
        for label, run_dir in zip(labels, args.runs):
            traj = os.path.join(run_dir, "trajectory.tum")
            if not os.path.isfile(traj):
                print("plot_run: error: %s not found" % traj, file=sys.stderr)
                return 1
            xi_path = os.path.join(run_dir, "xi.csv")
            runs.append((label, read_tum(traj), read_xi(xi_path) if os.path.isfile(xi_path) else []))
        timing_path = os.path.join(args.runs[0], "timing.csv")
        degenerate = read_degenerate(timing_path) if os.path.isfile(timing_path) else []
        dataset = args.dataset or dataset_of(args.runs[0])
        gt, xi_truth, gps = [], [], []
        if dataset:
            gps_path = os.path.join(dataset, "gps0", "data.csv")
            gps = read_gps(gps_path) if os.path.isfile(gps_path) else []
            gt_path = os.path.join(dataset, "groundtruth", "data.csv")
            xi_path = os.path.join(dataset, "truth", "xi.csv")
            gt = read_groundtruth(gt_path) if os.path.isfile(gt_path) else []
            xi_truth = read_xi(xi_path) if os.path.isfile(xi_path) else []
    except (OSError, ValueError) as e:
        print("plot_run: error: %s" % e, file=sys.stderr)
        return 1

    out = args.out or args.runs[0]
    os.makedirs(out, exist_ok=True)
    starts = [r[1][0][0] for r in runs if r[1]] + ([gt[0][0]] if gt else [])
    t0 = min(starts) if starts else 0.0
    written = []
    path = os.path.join(out, "trajectory_top.png")
    plot_top_view(plt, runs, gt, path)
    written.append(path)
    if any(xi for _, _, xi in runs) or xi_truth:
        path = os.path.join(out, "xi.png")
        plot_xi(plt, runs, xi_truth, t0, path, degenerate)
        written.append(path)
    if gt:
        path = os.path.join(out, "position_error.png")
        plot_position_error(plt, runs, gt, args.align, t0, path)
        written.append(path)
    if gps:
        track, residual = os.path.join(out, "gps_track.png"), os.path.join(out, "gps_residual.png")
        plot_gps(plt, runs, gps, t0, track, residual)
        written += [track, residual]
    for path in written:
        print("plot_run: wrote %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
