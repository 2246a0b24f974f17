#!/usr/bin/python3
"""Plots of the evaluation outputs, written as PNGs plus a one-page report.

Reads only files the benchmarks write:
  --paper DIR.. bench_paper's --out folder(s): bench_paper.csv, bench_paper.md,
                <preset>/groundtruth.tum, <preset>/<mode>/{trajectory.tum,errors.csv,scans.csv}
  --basin CSV   bench_basin's CSV: dataset,method,translation_m,rotation_deg,trials,
                successes,success_rate (one row per grid cell)
  --real DIR    bench_real's --out folder: bench_real.md, real_<sequence>/groundtruth.tum,
                real_<sequence>/<grade>_<mode>/{trajectory.tum,errors.csv}
and writes into --out (default: <paper>/plots):
  trajectories_<preset>.png  top view of the configurations over ground truth, height,
                             position error and pitch error over the travelled distance
                             (the paper's z-bend figure; the open straight shaded when
                             the dataset's manifest.yaml is found, see --data)
  timing_<preset>.png        time per scan and cut-map size over the run, with r_max
                             (penalty) and without it (penalty-nocut), when present
  basin_<dataset>.png        robustness basin: success rate per method over the grid
  real_<seq>_<grade>.png     bench_real: top view of the modes over ground truth and the
                             horizontal and vertical position error over the travelled
                             distance (split along the normal of the ground truth's
                             plane, as bench_real's ATE), per grade
  report.md                  the bench_paper table and links to the images

Debian: apt-get install -y python3-matplotlib; run with /usr/bin/python3.
"""

import argparse
import bisect
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MODES = ["prior", "baseline", "penalty-gnss", "penalty"]
COLOURS = {
    "prior": "tab:orange",
    "baseline": "tab:red",
    "penalty-gnss": "tab:purple",
    "penalty": "tab:blue",
    "penalty-nocut": "tab:green",
    "ground truth": "black",
}


def read_tum(path):
    """Returns (stamps, xs, ys, zs) of a TUM trajectory."""
    t, x, y, z = [], [], [], []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            v = [float(s) for s in line.split()]
            if len(v) != 8:
                raise ValueError(f"{path}: expected 8 numbers, got {len(v)}")
            t.append(v[0])
            x.append(v[1])
            y.append(v[2])
            z.append(v[3])
    return t, x, y, z


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name, cast=float):
    return [cast(r[name]) for r in rows]


def travelled(xs, ys, zs):
    d = [0.0]
    for i in range(1, len(xs)):
        d.append(d[-1] + math.dist((xs[i], ys[i], zs[i]), (xs[i - 1], ys[i - 1], zs[i - 1])))
    return d


def open_straight(data_dirs, preset):
    """(start, end) stamps of the preset's open straight from a simulated dataset's
    manifest.yaml (<data>/<preset>_every*/manifest.yaml), or None."""
    for data in data_dirs:
        if not os.path.isdir(data):
            continue
        for name in sorted(os.listdir(data)):
            manifest = os.path.join(data, name, "manifest.yaml")
            if not name.startswith(preset + "_every") or not os.path.exists(manifest):
                continue
            found = {}
            with open(manifest) as f:
                for line in f:
                    key, _, value = line.strip().partition(":")
                    if key in ("open_straight_start_stamp", "open_straight_end_stamp"):
                        found[key] = float(value)
            if len(found) == 2 and found["open_straight_end_stamp"] > found[
                    "open_straight_start_stamp"]:
                return found["open_straight_start_stamp"], found["open_straight_end_stamp"]
    return None


def acceptance(rows, preset):
    """Markdown list: the acceptance figures for one preset, from bench_paper.csv
    rows (None when a configuration is missing)."""
    by = {r["mode"]: r for r in rows if r["preset"] == preset}
    if not all(m in by for m in MODES):
        return None
    f = {m: {k: float(v) for k, v in by[m].items() if k not in ("preset", "mode")}
         for m in MODES}
    pen, pri, base, gnss = f["penalty"], f["prior"], f["baseline"], f["penalty-gnss"]

    def verdict(ok):
        return "met" if ok else "**not met**"

    def ratio(a, b):
        return a / b if b > 0 else float("inf")

    r_prior = ratio(pen["ate_m"], pri["ate_m"])
    r_base = ratio(pen["ate_m"], base["ate_m"])
    r_crisp = ratio(pen["thickness_m"], base["thickness_m"])
    r_pri_crisp = ratio(pen["thickness_m"], pri["thickness_m"])
    r_pitch = ratio(pen["pitch_rms_open_deg"], gnss["pitch_rms_open_deg"])
    return "\n".join([
        f"Acceptance figures ({preset}):",
        "",
        f"- penalty ATE <= 1.5x prior: {pen['ate_m']:.2f} m vs {pri['ate_m']:.2f} m "
        f"(x{r_prior:.2f}): {verdict(r_prior <= 1.5)}",
        f"- penalty ATE <= 0.25x baseline: {pen['ate_m']:.2f} m vs {base['ate_m']:.2f} m "
        f"(x{r_base:.2f}): {verdict(r_base <= 0.25)}",
        f"- penalty plane thickness within 25% of baseline (at most 1.25x): {100 * pen['thickness_m']:.2f} "
        f"vs {100 * base['thickness_m']:.2f} cm (x{r_crisp:.2f}): "
        f"{verdict(r_crisp <= 1.25)}",
        f"- penalty crisper than prior: thickness {100 * pen['thickness_m']:.2f} vs "
        f"{100 * pri['thickness_m']:.2f} cm ({100 * (r_pri_crisp - 1):+.0f}%), entropy "
        f"{pen['entropy']:.2f} vs {pri['entropy']:.2f} (lower is crisper)",
        f"- penalty pitch RMS on the open straight <= 0.3x penalty-gnss: "
        f"{pen['pitch_rms_open_deg']:.2f} vs {gnss['pitch_rms_open_deg']:.2f} deg "
        f"(x{r_pitch:.2f}): {verdict(r_pitch <= 0.3)}",
    ])


def plot_trajectories(paper, preset, out_dir, data_dirs=(), tag=""):
    pdir = os.path.join(paper, preset)
    gt_path = os.path.join(pdir, "groundtruth.tum")
    if not os.path.exists(gt_path):
        return None
    gt = read_tum(gt_path)
    gt_d = travelled(gt[1], gt[2], gt[3])
    fig = plt.figure(figsize=(14, 10))
    top = fig.add_subplot(1, 2, 1)
    height = fig.add_subplot(3, 2, 2)
    perr = fig.add_subplot(3, 2, 4, sharex=height)
    pitch = fig.add_subplot(3, 2, 6, sharex=height)
    top.plot(gt[1], gt[2], color="black", lw=2.5, label="ground truth", zorder=1)
    height.plot(gt_d, gt[3], color="black", lw=2.5, label="ground truth")
    plotted = False
    straight = open_straight(list(data_dirs) + [os.path.join(paper, "datasets")], preset)
    straight_d = None
    for mode in MODES:
        traj = os.path.join(pdir, mode, "trajectory.tum")
        if not os.path.exists(traj):
            continue
        t, x, y, z = read_tum(traj)
        c = COLOURS[mode]
        top.plot(x, y, color=c, lw=1.2, label=mode, zorder=2)
        top.plot(x[-1:], y[-1:], "o", color=c, ms=5)
        err_path = os.path.join(pdir, mode, "errors.csv")
        if os.path.exists(err_path):
            err = read_csv(err_path)
            d = column(err, "distance")
            if straight and straight_d is None:
                inside = [di for di, st in zip(d, column(err, "stamp"))
                          if straight[0] <= st <= straight[1]]
                if inside:
                    straight_d = (min(inside), max(inside))
            pitch.plot(d, column(err, "pitch_error_deg"), color=c, lw=1.0, label=mode)
            perr.plot(d, column(err, "position_error"), color=c, lw=1.0, label=mode)
            # Height of the estimate against ground-truth distance (same association).
            if "z" in err[0]:
                height.plot(d, column(err, "z"), color=c, lw=1.0, label=mode)
            else:
                # Older errors.csv without z: nearest trajectory stamp (within 0.05 s).
                pts = []
                for di, s in zip(d, column(err, "stamp")):
                    k = bisect.bisect_left(t, s)
                    best = min((j for j in (k - 1, k) if 0 <= j < len(t)),
                               key=lambda j: abs(t[j] - s), default=None)
                    if best is not None and abs(t[best] - s) < 0.05:
                        pts.append((di, z[best]))
                if pts:
                    height.plot([p[0] for p in pts], [p[1] for p in pts], color=c, lw=1.0,
                                label=mode)
        plotted = True
    if not plotted:
        plt.close(fig)
        return None
    top.plot(gt[1][:1], gt[2][:1], "k*", ms=12, label="start")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("east x (m)")
    top.set_ylabel("north y (m)")
    top.set_title(f"{preset}: top view")
    top.legend(loc="best", fontsize=8)
    top.grid(alpha=0.3)
    height.set_ylabel("height z (m)")
    perr.set_ylabel("position error (m)")
    perr.set_yscale("log")
    perr.set_title("position error over distance (log scale)")
    perr.grid(alpha=0.3, which="both")
    perr.legend(fontsize=7, loc="best")
    height.set_title("height over distance (bend shows as drift)")
    height.grid(alpha=0.3)
    height.legend(fontsize=7, loc="best")
    pitch.axhline(0.0, color="black", lw=0.8)
    if straight_d:
        pitch.axvspan(straight_d[0], straight_d[1], color="gold", alpha=0.3,
                      label="open straight (pitch RMS open)")
    pitch.set_xlabel("distance along ground truth (m)")
    pitch.set_ylabel("pitch error (deg, nose up +)")
    pitch.set_title("pitch error over distance")
    pitch.grid(alpha=0.3)
    pitch.legend(fontsize=7, loc="best")
    fig.tight_layout()
    path = os.path.join(out_dir, f"trajectories_{preset}{tag}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_timing(paper, preset, out_dir, tag=""):
    pdir = os.path.join(paper, preset)
    runs = [m for m in ["penalty", "penalty-nocut", "baseline"]
            if os.path.exists(os.path.join(pdir, m, "scans.csv"))]
    if not runs:
        return None
    fig, (ax_t, ax_n) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for mode in runs:
        rows = [r for r in read_csv(os.path.join(pdir, mode, "scans.csv"))
                if r.get("skipped", "0") == "0"]
        if not rows:
            continue
        idx = list(range(len(rows)))
        label = {"penalty": "with r_max (penalty)", "penalty-nocut": "without r_max",
                 "baseline": "with r_max (baseline)"}[mode]
        ax_t.plot(idx, column(rows, "time_total_ms"), color=COLOURS[mode], lw=0.9,
                  label=label)
        ax_n.plot(idx, column(rows, "points_in_cut_map"), color=COLOURS[mode], lw=1.2,
                  label=f"cut map, {label}")
        if mode == runs[0]:
            ax_n.plot(idx, column(rows, "map_size"), color="gray", lw=1.0, ls="--",
                      label=f"whole map ({mode})")
    ax_t.set_ylabel("time per scan (ms)")
    ax_t.set_title(f"{preset}: mapper time per scan and reference cloud size")
    ax_t.grid(alpha=0.3)
    ax_t.legend(fontsize=8)
    ax_n.set_xlabel("mapped scan")
    ax_n.set_ylabel("points (log scale)")
    ax_n.set_yscale("log")
    ax_n.grid(alpha=0.3)
    ax_n.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, f"timing_{preset}{tag}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_basin(basin_csv, out_dir):
    rows = read_csv(basin_csv)
    paths = []
    for dataset in sorted({r["dataset"] for r in rows}):
        drows = [r for r in rows if r["dataset"] == dataset]
        methods = list(dict.fromkeys(r["method"] for r in drows))
        trans = sorted({float(r["translation_m"]) for r in drows})
        rots = sorted({float(r["rotation_deg"]) for r in drows})
        ncol = min(3, len(methods))
        nrow = math.ceil(len(methods) / ncol)
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.6 * nrow), squeeze=False)
        im = None
        for k, method in enumerate(methods):
            ax = axes[k // ncol][k % ncol]
            grid = [[float("nan")] * len(rots) for _ in trans]
            for r in drows:
                if r["method"] == method:
                    grid[trans.index(float(r["translation_m"]))][
                        rots.index(float(r["rotation_deg"]))] = float(r["success_rate"])
            im = ax.imshow(grid, origin="lower", cmap="RdYlGn", vmin=0.0, vmax=1.0,
                           aspect="auto")
            for i in range(len(trans)):
                for j in range(len(rots)):
                    if not math.isnan(grid[i][j]):
                        ax.text(j, i, f"{100 * grid[i][j]:.0f}", ha="center", va="center",
                                fontsize=7)
            ax.set_xticks(range(len(rots)))
            ax.set_xticklabels([f"{v:g}" for v in rots], fontsize=7)
            ax.set_yticks(range(len(trans)))
            ax.set_yticklabels([f"{v:g}" for v in trans], fontsize=7)
            ax.set_title(method, fontsize=9)
            ax.set_xlabel("rotation offset (deg)", fontsize=8)
            ax.set_ylabel("translation offset (m)", fontsize=8)
        for k in range(len(methods), nrow * ncol):
            axes[k // ncol][k % ncol].axis("off")
        fig.suptitle(f"robustness basin, {dataset}: success rate (%)")
        fig.tight_layout()
        if im is not None:
            fig.colorbar(im, ax=axes, shrink=0.6, label="success rate")
        path = os.path.join(out_dir, f"basin_{dataset}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def plot_real(real_dir, out_dir):
    """One figure per sequence with ground truth and grade: top view, then the position
    error over distance split as bench_real's ATE (horizontal: across the ground
    truth's plane normal; vertical: along it, which a 2D ground truth such as
    nuScenes' does not measure), or the whole error for older errors.csv files."""
    images = []
    for seq in sorted(os.listdir(real_dir)):
        seq_dir = os.path.join(real_dir, seq)
        gt_path = os.path.join(seq_dir, "groundtruth.tum")
        if not seq.startswith("real_") or not os.path.exists(gt_path):
            continue
        _, gx, gy, _ = read_tum(gt_path)
        runs = sorted(d for d in os.listdir(seq_dir)
                      if os.path.exists(os.path.join(seq_dir, d, "trajectory.tum")))
        grades = list(dict.fromkeys(r.split("_", 1)[0] for r in runs))
        for grade in grades:
            fig, (top, err, vert) = plt.subplots(1, 3, figsize=(18, 5.5))
            split = False
            top.plot(gx, gy, color=COLOURS["ground truth"], lw=2, label="ground truth")
            for run in runs:
                g, mode = run.split("_", 1)
                if g != grade:
                    continue
                _, x, y, _ = read_tum(os.path.join(seq_dir, run, "trajectory.tum"))
                top.plot(x, y, color=COLOURS.get(mode), lw=1.2, label=mode)
                errors = os.path.join(seq_dir, run, "errors.csv")
                if os.path.exists(errors):
                    rows = read_csv(errors)
                    split = bool(rows) and "horizontal_error" in rows[0]
                    d = column(rows, "distance")
                    err.plot(d, column(rows, "horizontal_error" if split
                                       else "position_error"),
                             color=COLOURS.get(mode), label=mode)
                    if split:
                        vert.plot(d, column(rows, "vertical_error"),
                                  color=COLOURS.get(mode), label=mode)
            top.set_aspect("equal", adjustable="datalim")
            top.set_xlabel("x (m)")
            top.set_ylabel("y (m)")
            top.set_title(f"{seq[5:]}, {grade}: top view")
            top.legend(fontsize=8)
            for ax in (err, vert):
                ax.set_xlabel("distance along the ground truth (m)")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=8)
            if split:
                err.set_ylabel("horizontal position error (m)")
                err.set_title("horizontal error (across the ground truth's plane normal)")
                vert.set_ylabel("vertical position error (m)")
                vert.set_title("vertical error (a 2D ground truth has no height)")
            else:
                err.set_ylabel("position error (m)")
                err.set_title("position error over distance")
                vert.set_visible(False)
            fig.tight_layout()
            path = os.path.join(out_dir, f"{seq}_{grade}.png")
            fig.savefig(path, dpi=110)
            plt.close(fig)
            images.append(path)
    return images


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--paper", nargs="+", default=[],
                    help="bench_paper output folder(s); their tables and plots are concatenated")
    ap.add_argument("--data", nargs="+", default=[],
                    help="simulated dataset folder(s) (bench_paper --data), for the open "
                         "straight; default <paper>/datasets")
    ap.add_argument("--basin", help="bench_basin CSV")
    ap.add_argument("--real", help="bench_real output folder")
    ap.add_argument("--out", help="folder for the PNGs and report.md")
    args = ap.parse_args()
    if not args.paper and not args.basin and not args.real:
        ap.error("give --paper, --basin and/or --real")
    if args.out:
        out_dir = args.out
    elif args.paper:
        out_dir = os.path.join(args.paper[0], "plots")
    elif args.basin:
        out_dir = os.path.join(os.path.dirname(args.basin), "plots")
    else:  # a real_* name: bench_real's OutputFolder keeps it on the next run
        out_dir = os.path.join(args.real, "real_plots")
    os.makedirs(out_dir, exist_ok=True)

    sections = []
    seen = {}
    for paper in args.paper:
        table = os.path.join(paper, "bench_paper.md")
        presets, rows = [], []
        if os.path.exists(os.path.join(paper, "bench_paper.csv")):
            rows = read_csv(os.path.join(paper, "bench_paper.csv"))
            presets = list(dict.fromkeys(r["preset"] for r in rows))
        if os.path.exists(table):
            with open(table) as f:
                body = f.read().split("\n", 2)[-1]  # drop the file's own title
            sections.append("## The paper's comparison (bench_paper, "
                            f"{', '.join(presets)})\n\n" + body.strip())
        for preset in presets:
            text = acceptance(rows, preset)
            if text:
                sections.append(text)
        for preset in presets:
            # A preset in several folders: one set of images per folder.
            tag = f"_{seen[preset]}" if seen.get(preset) else ""
            seen[preset] = seen.get(preset, 0) + 1
            imgs = [p for p in (plot_trajectories(paper, preset, out_dir, args.data, tag),
                                plot_timing(paper, preset, out_dir, tag)) if p]
            if imgs:
                sections.append(f"### {preset}\n\n" + "\n\n".join(
                    f"![{os.path.basename(p)}]({os.path.relpath(p, out_dir)})" for p in imgs))
    if args.basin:
        imgs = plot_basin(args.basin, out_dir)
        sections.append(
            "## Robustness basin (bench_basin)\n\nSuccess rate of each method from initial "
            "guesses offset on a grid of translation x rotation; success = final error "
            "below the thresholds stated in the CSV's source run.\n\n" + "\n\n".join(
                f"![{os.path.basename(p)}]({os.path.relpath(p, out_dir)})" for p in imgs))

    if args.real:
        table = os.path.join(args.real, "bench_real.md")
        body = ""
        if os.path.exists(table):
            with open(table) as f:
                body = f.read().split("\n", 2)[-1].strip()
        imgs = plot_real(args.real, out_dir)
        sections.append("## Real sequences (bench_real)\n\n" + body + "\n\n" + "\n\n".join(
            f"![{os.path.basename(p)}]({os.path.relpath(p, out_dir)})" for p in imgs))

    report = os.path.join(out_dir, "report.md")
    with open(report, "w") as f:
        f.write("# pcl_penalty_icp: evaluation report\n\n"
                "Generated by scripts/plot_results.py from bench_paper / bench_basin / bench_real "
                "outputs.\n\n" + "\n\n".join(sections) + "\n")
    print(f"wrote {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
