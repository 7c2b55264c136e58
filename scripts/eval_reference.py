#!/usr/bin/env python3
"""Independent check of `skidvio eval` (docs/evaluation.md "Verification").

Generates a ground-truth / estimate / GPS file triple with a seeded random
drift and a global transform, computes ATE, final drift, RPE and GPS RMSE
here in plain Python (no numpy: its own quaternion algebra, Horn's
quaternion method for the SE(3) alignment instead of Umeyama's SVD, a
numerical 1-D search for the pos-yaw alignment instead of the closed form),
runs `skidvio eval --json` on the same files and compares every number.

    scripts/eval_reference.py --skidvio build/bin/skidvio [--keep DIR] [--seed N]

Exit 0 when every number agrees to a relative 1e-6 (absolute 1e-9), 1 otherwise.
"""
import argparse
import json
import math
import os
import random
import shlex
import shutil
import subprocess
import sys
import tempfile

# ------------------------------------------------------------------ algebra
# Quaternions as (w, x, y, z), Hamilton; vectors as 3-tuples.


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def qnormalize(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def qrot(q, v):
    w = qmul(qmul(q, (0.0, v[0], v[1], v[2])), qconj(q))
    return (w[1], w[2], w[3])


def qangle_deg(q):
    """Rotation angle of a unit quaternion, in [0, 180] deg."""
    s = math.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    return math.degrees(2.0 * math.atan2(s, abs(q[0])))


def qaxis(axis, angle):
    n = math.sqrt(sum(c * c for c in axis))
    s = math.sin(0.5 * angle) / n
    return (math.cos(0.5 * angle), axis[0] * s, axis[1] * s, axis[2] * s)


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def norm(a):
    return math.sqrt(sum(x * x for x in a))


class Pose:
    """T = (q, p): x_A = R(q) x_B + p."""

    def __init__(self, q, p):
        self.q = qnormalize(q)
        self.p = tuple(p)

    def __mul__(self, o):
        return Pose(qmul(self.q, o.q), add(qrot(self.q, o.p), self.p))

    def inverse(self):
        qi = qconj(self.q)
        return Pose(qi, scale(qrot(qi, self.p), -1.0))


# ------------------------------------------------------------ the test data

def truth_pose(t):
    """A smooth 3D drive of about 330 m in 300 s, with turns, hills, roll and pitch."""
    yaw = 0.6 * math.sin(0.021 * t) + 0.012 * t
    speed = 1.0 + 0.2 * math.sin(0.05 * t)
    return yaw, speed


def make_truth(duration_s, rate_hz):
    """Integrates truth_pose; returns [(t_ns, Pose)] at rate_hz."""
    out = []
    dt = 1.0 / rate_hz
    p = (0.0, 0.0, 0.0)
    n = int(round(duration_s * rate_hz))
    for k in range(n + 1):
        t = k * dt
        yaw, speed = truth_pose(t)
        pitch = 0.03 * math.sin(0.07 * t)
        roll = 0.02 * math.cos(0.05 * t)
        q = qmul(qaxis((0, 0, 1), yaw), qmul(qaxis((0, 1, 0), pitch), qaxis((1, 0, 0), roll)))
        out.append((k * 1000000000 // int(rate_hz), Pose(q, p)))
        fwd = qrot(q, (1.0, 0.0, 0.0))
        p = add(p, scale(fwd, speed * dt))
    return out


def write_files(folder, seed):
    rng = random.Random(seed)
    gt = make_truth(300.0, 50.0)
    gt_path = os.path.join(folder, "groundtruth.csv")
    with open(gt_path, "w") as f:
        f.write("#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z\n")
        for t, T in gt:
            f.write("%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n" % ((t,) + T.p + T.q))
    # The same truth as TUM, for evo (`evo_ape tum groundtruth.tum estimate.tum -a`).
    with open(os.path.join(folder, "groundtruth.tum"), "w") as f:
        f.write("# timestamp[s] x y z qx qy qz qw\n")
        for t, T in gt:
            f.write("%d.%09d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n" %
                    ((t // 1000000000, t % 1000000000) + T.p + (T.q[1], T.q[2], T.q[3], T.q[0])))
    # Estimate: every 5th truth pose (10 Hz) with a few ms of stamp jitter, a
    # drifting error (random-walk position, yaw drift growing with time, small
    # rotation noise), seen through a global transform.
    T_global = Pose(qmul(qaxis((0, 0, 1), 0.8), qaxis((1, 1, 0), 0.05)), (3.0, -2.0, 0.5))
    est_path = os.path.join(folder, "estimate.tum")
    drift = (0.0, 0.0, 0.0)
    yaw_drift = 0.0
    with open(est_path, "w") as f:
        f.write("# timestamp[s] x y z qx qy qz qw\n")
        for k in range(0, len(gt), 5):
            t_ns, T = gt[k]
            t_ns += rng.randint(-4000000, 4000000) if 0 < k < len(gt) - 1 else 0
            drift = add(drift, (rng.gauss(0, 0.004), rng.gauss(0, 0.004), rng.gauss(0, 0.001)))
            yaw_drift += 2e-5 + rng.gauss(0, 2e-5)
            D = Pose(qmul(qaxis((0, 0, 1), yaw_drift),
                          qaxis((rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)), 0.002)), drift)
            E = T_global * D * T
            f.write("%d.%09d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n" %
                    ((t_ns // 1000000000, t_ns % 1000000000) + E.p + (E.q[1], E.q[2], E.q[3], E.q[0])))
    gps_path = os.path.join(folder, "gps.csv")
    with open(gps_path, "w") as f:
        f.write("#timestamp [ns],p_x [m],p_y [m],p_z [m]\n")
        for k in range(0, len(gt), 50):  # 1 Hz
            t, T = gt[k]
            p = add(T.p, (rng.gauss(0, 0.02), rng.gauss(0, 0.02), rng.gauss(0, 0.02)))
            f.write("%d,%.17g,%.17g,%.17g\n" % ((t,) + p))
    return gt_path, est_path, gps_path


# ----------------------------------------------------------------- readers

def read_asl(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        v = line.strip().split(",")
        out.append((int(v[0]), Pose(tuple(map(float, v[4:8])), tuple(map(float, v[1:4])))))
    return out


def read_tum(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        v = line.split()
        s, frac = v[0].split(".")
        t_ns = int(s) * 1000000000 + int((frac + "000000000")[:9])
        x, y, z, qx, qy, qz, qw = map(float, v[1:8])
        out.append((t_ns, Pose((qw, qx, qy, qz), (x, y, z))))
    return out


def read_gps(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        v = line.strip().split(",")
        out.append((int(v[0]), tuple(map(float, v[1:4]))))
    return out


# ----------------------------------------------------------------- metrics

def associate(est, gt, max_diff_s):
    """Nearest truth stamp for each estimate stamp (ties: the earlier), within max_diff."""
    pairs = []
    gt_t = [t for t, _ in gt]
    tol = int(round(max_diff_s * 1e9))
    lo = 0
    for t, T in est:
        while lo + 1 < len(gt_t) and gt_t[lo + 1] <= t:
            lo += 1
        best = lo
        if lo + 1 < len(gt_t) and abs(gt_t[lo + 1] - t) < abs(gt_t[lo] - t):
            best = lo + 1
        if abs(gt_t[best] - t) <= tol:
            pairs.append((t, T, gt[best][1]))
    return pairs


def jacobi_max_eigenvector(A):
    """Eigenvector of the largest eigenvalue of a symmetric matrix (cyclic Jacobi)."""
    n = len(A)
    A = [row[:] for row in A]
    V = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    for _ in range(100):
        off = sum(A[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-30 * (1.0 + sum(A[i][i] ** 2 for i in range(n))):
            break
        for p in range(n):
            for q in range(p + 1, n):
                if A[p][q] == 0.0:
                    continue
                theta = (A[q][q] - A[p][p]) / (2.0 * A[p][q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(n):
                    akp, akq = A[k][p], A[k][q]
                    A[k][p] = c * akp - s * akq
                    A[k][q] = s * akp + c * akq
                for k in range(n):
                    apk, aqk = A[p][k], A[q][k]
                    A[p][k] = c * apk - s * aqk
                    A[q][k] = s * apk + c * aqk
                for k in range(n):
                    vkp, vkq = V[k][p], V[k][q]
                    V[k][p] = c * vkp - s * vkq
                    V[k][q] = s * vkp + c * vkq
    i = max(range(n), key=lambda k: A[k][k])
    return [V[k][i] for k in range(n)]


def centroid(points):
    n = float(len(points))
    return tuple(sum(p[k] for p in points) / n for k in range(3))


def align_se3_horn(a_pts, b_pts):
    """Rotation and translation with b ~ R a + t (Horn 1987, unit quaternions)."""
    ca, cb = centroid(a_pts), centroid(b_pts)
    S = [[0.0] * 3 for _ in range(3)]
    for a, b in zip(a_pts, b_pts):
        a, b = sub(a, ca), sub(b, cb)
        for i in range(3):
            for j in range(3):
                S[i][j] += a[i] * b[j]
    (xx, xy, xz), (yx, yy, yz), (zx, zy, zz) = S
    N = [[xx + yy + zz, yz - zy, zx - xz, xy - yx],
         [yz - zy, xx - yy - zz, xy + yx, zx + xz],
         [zx - xz, xy + yx, -xx + yy - zz, yz + zy],
         [xy - yx, zx + xz, yz + zy, -xx - yy + zz]]
    q = qnormalize(tuple(jacobi_max_eigenvector(N)))
    return Pose(q, sub(cb, qrot(q, ca)))


def align_posyaw_search(a_pts, b_pts):
    """Yaw by a dense scan and golden-section refinement of the squared error."""
    ca, cb = centroid(a_pts), centroid(b_pts)
    A = [sub(a, ca) for a in a_pts]
    B = [sub(b, cb) for b in b_pts]

    def cost(th):
        c, s = math.cos(th), math.sin(th)
        return sum((b[0] - (c * a[0] - s * a[1])) ** 2 + (b[1] - (s * a[0] + c * a[1])) ** 2 for a, b in zip(A, B))

    grid = [-math.pi + 2.0 * math.pi * k / 720 for k in range(720)]
    k0 = min(range(720), key=lambda k: cost(grid[k]))
    lo, hi = grid[k0] - 2.0 * math.pi / 720, grid[k0] + 2.0 * math.pi / 720
    g = (math.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = cost(x1), cost(x2)
    for _ in range(80):
        if f1 < f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = cost(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = cost(x2)
    q = qaxis((0, 0, 1), 0.5 * (lo + hi))
    return Pose(q, sub(cb, qrot(q, ca)))


def stats(values):
    n = len(values)
    if n == 0:
        return {"rmse": 0.0, "mean": 0.0, "median": 0.0, "max": 0.0, "count": 0}
    s = sorted(values)
    med = s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])
    return {"rmse": math.sqrt(sum(v * v for v in values) / n), "mean": sum(values) / n, "median": med,
            "max": max(values), "count": n}


def alignment(kind, a_pts, b_pts):
    if kind == "se3":
        return align_se3_horn(a_pts, b_pts)
    if kind == "posyaw":
        return align_posyaw_search(a_pts, b_pts)
    return Pose((1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def ate(pairs, kind):
    T = alignment(kind, [e.p for _, e, _ in pairs], [g.p for _, _, g in pairs])
    trans, rot = [], []
    for _, e, g in pairs:
        a = T * e
        trans.append(norm(sub(g.p, a.p)))
        rot.append(qangle_deg(qmul(qconj(g.q), a.q)))
    return stats(trans), stats(rot)


def rpe(pairs, lengths):
    dist = [0.0]
    for k in range(1, len(pairs)):
        dist.append(dist[-1] + norm(sub(pairs[k][2].p, pairs[k - 1][2].p)))
    out = []
    for L in lengths:
        tp, rd = [], []
        for i in range(len(pairs)):
            j = next((j for j in range(i + 1, len(pairs)) if dist[j] - dist[i] >= L), None)
            if j is None:
                break
            d_est = pairs[i][1].inverse() * pairs[j][1]
            d_gt = pairs[i][2].inverse() * pairs[j][2]
            E = d_est.inverse() * d_gt
            tp.append(100.0 * norm(E.p) / L)
            rd.append(qangle_deg(E.q) / L)
        out.append((L, stats(tp), stats(rd)))
    return out


def gps_rmse(est, gps, kind):
    a_pts, b_pts = [], []
    for t, p in gps:
        if t < est[0][0] or t > est[-1][0]:
            continue
        k = max(i for i in range(len(est)) if est[i][0] <= t)
        if est[k][0] == t or k + 1 == len(est):
            a = est[k][1].p
        else:
            s = (t - est[k][0]) / float(est[k + 1][0] - est[k][0])
            a = add(est[k][1].p, scale(sub(est[k + 1][1].p, est[k][1].p), s))
        a_pts.append(a)
        b_pts.append(p)
    T = alignment(kind, a_pts, b_pts)
    sq = [0.0, 0.0, 0.0]
    for a, b in zip(a_pts, b_pts):
        e = sub(b, add(qrot(T.q, a), T.p))
        for k in range(3):
            sq[k] += e[k] * e[k]
    r = [math.sqrt(v / len(a_pts)) for v in sq]
    return {"x": r[0], "y": r[1], "z": r[2], "horizontal": math.hypot(r[0], r[1]), "count": len(a_pts)}


# ----------------------------------------------------------------- compare

class Checker:
    def __init__(self):
        self.failures = 0
        self.checked = 0

    def check(self, name, ours, ref):
        self.checked += 1
        ok = abs(ours - ref) <= max(1e-9, 1e-6 * abs(ref))
        if not ok:
            self.failures += 1
        print("  %-44s skidvio %-22.12g reference %-22.12g %s" % (name, ours, ref, "ok" if ok else "MISMATCH"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skidvio", default="build/bin/skidvio", help="the skidvio executable")
    ap.add_argument("--keep", help="write the files into this folder and keep them")
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()

    folder = args.keep or tempfile.mkdtemp(prefix="skidvio_eval_ref_")
    os.makedirs(folder, exist_ok=True)
    gt_path, est_path, gps_path = write_files(folder, args.seed)
    gt, est, gps = read_asl(gt_path), read_tum(est_path), read_gps(gps_path)
    lengths = [10.0, 20.0, 50.0, 100.0]
    pairs = associate(est, gt, 0.01)
    checker = Checker()
    print("files in %s: %d truth poses, %d estimate poses, %d associated, %d GPS" %
          (folder, len(gt), len(est), len(pairs), len(gps)))

    ref_rpe = rpe(pairs, lengths)
    for kind in ("se3", "posyaw", "none"):
        # A cross build's skidvio runs through its emulator (test/CMakeLists.txt).
        cmd = shlex.split(os.environ.get("SKIDVIO_EMULATOR", "")) + [args.skidvio, "eval", "--est", est_path, "--gt", gt_path, "--gps", gps_path, "--align", kind, "--json"]
        run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        if run.returncode != 0:
            print("skidvio eval failed (%d): %s" % (run.returncode, run.stderr))
            print("0 passed, 1 failed")
            return 1
        j = json.loads(run.stdout)
        print("alignment %s" % kind)
        checker.check("associated", j["ate"]["associated"], len(pairs))
        t_ref, r_ref = ate(pairs, kind)
        for key in ("rmse", "mean", "median", "max"):
            checker.check("ATE translation %s (m)" % key, j["ate"]["translation_m"][key], t_ref[key])
            checker.check("ATE rotation %s (deg)" % key, j["ate"]["rotation_deg"][key], r_ref[key])
        drift = sub(sub(pairs[-1][1].p, pairs[0][1].p), sub(pairs[-1][2].p, pairs[0][2].p))
        for k, axis in enumerate("xyz"):
            checker.check("final drift %s (m)" % axis, j["final_drift_m"][axis], drift[k])
        for seg, (L, tp, rd) in zip(j["rpe"]["segments"], ref_rpe):
            checker.check("RPE %g m count" % L, seg["count"], tp["count"])
            for key in ("mean", "rmse", "max"):
                checker.check("RPE %g m translation %s (%%)" % (L, key), seg["translation_percent"][key], tp[key])
                checker.check("RPE %g m rotation %s (deg/m)" % (L, key), seg["rotation_deg_per_m"][key], rd[key])
        g = gps_rmse(est, gps, kind)
        checker.check("GPS count", j["gps"]["count"], g["count"])
        for key in ("x", "y", "z", "horizontal"):
            checker.check("GPS RMSE %s (m)" % key, j["gps"]["rmse_m"][key], g[key])
    print("%d passed, %d failed" % (checker.checked - checker.failures, checker.failures))
    if not args.keep:
        shutil.rmtree(folder, ignore_errors=True)
    return 1 if checker.failures else 0


if __name__ == "__main__":
    sys.exit(main())
