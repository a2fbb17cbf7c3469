#!/usr/bin/env python3
"""Draws the KUKA study's figures as PNG from idlearn outputs.

  kuka_tables.png      acceleration tracking error (Table II) and mean |w| (Table III) per policy and
                       learning rate, CONST vs GP+CONST, mean over the seeds with their min-max range
                       (a kuka_tables run)
  kuka_trajectory.png  one run's joint positions and goals, offsets w and GP term Psi over time
                       (a kuka_trajectory run, or any kuka run with log_csv: true)

usage: plot_kuka.py --tables out/kuka_tables --trajectory out/kuka_trajectory --out docs/figures
"""
import argparse
import glob
import json
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from run_log import read_csv  # noqa: E402

ROMAN = {1: "I", 2: "II", 3: "III", 4: "IV"}
COLORS = {"CONST": "tab:blue", "GP+CONST": "tab:red"}


def tables_figure(tables_dir, out_dir):
    path = os.path.join(tables_dir, "summary.json")
    with open(path) as stream:
        runs = json.load(stream)["runs"]
    cells = defaultdict(lambda: defaultdict(list))  # (quantity) -> (policy, rate, variant) -> values
    for run in runs:
        key = (run["policy"], run["learning_rate"], run["variant"])
        cells["tracking_error_acceleration"][key].append(run["tracking_error_acceleration"])
        cells["mean_abs_offset"][key].append(run["mean_abs_offset"])
    policies = sorted({run["policy"] for run in runs})
    rates = sorted({run["learning_rate"] for run in runs}, reverse=True)
    variants = [v for v in ("CONST", "GP+CONST") if any(run["variant"] == v for run in runs)]
    if not policies or not variants:
        raise SystemExit(f"no CONST or GP+CONST runs in {path}")
    quantities = (
        ("tracking_error_acceleration", "acceleration error |qdd_d - qdd_a| [rad/s^2]"),
        ("mean_abs_offset", "mean |w| [N m]"),
    )
    fig, axes = plt.subplots(2, len(policies), figsize=(3.2 * len(policies), 6), squeeze=False, sharey="row")
    width = 0.8 / len(variants)
    for row, (quantity, label) in enumerate(quantities):
        for col, policy in enumerate(policies):
            ax = axes[row][col]
            for v, variant in enumerate(variants):
                xs, means, low, high = [], [], [], []
                for i, rate in enumerate(rates):
                    values = cells[quantity].get((policy, rate, variant))
                    if not values:
                        continue
                    mean = sum(values) / len(values)
                    xs.append(i + (v - (len(variants) - 1) / 2) * width)
                    means.append(mean)
                    low.append(mean - min(values))
                    high.append(max(values) - mean)
                ax.bar(xs, means, width, yerr=[low, high], capsize=2, color=COLORS[variant], label=variant)
            ax.set_xticks(range(len(rates)))
            ax.set_xticklabels([f"{rate:g}" for rate in rates])
            if row == 0:
                ax.set_title(f"policy {ROMAN.get(policy, policy)}")
            if row == len(quantities) - 1:
                ax.set_xlabel("learning rate eta")
            if col == 0:
                ax.set_ylabel(label, fontsize=8)
    axes[0][0].legend(fontsize=8)
    seeds = len({run["seed"] for run in runs})
    fig.suptitle(f"KUKA LWR 4+ (simulated): Tables II and III, mean over {seeds} seed(s), bars = min-max")
    fig.tight_layout()
    out = os.path.join(out_dir, "kuka_tables.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


def trajectory_figure(trajectory_dir, out_dir):
    logs = sorted(glob.glob(os.path.join(trajectory_dir, "run*.csv")))
    if not logs:
        raise SystemExit(f"no run CSV log in {trajectory_dir} (run: idlearn run kuka_trajectory --out {trajectory_dir})")
    log = read_csv(logs[0])
    joints = sum(1 for key in log if key.startswith("q["))
    t = log["time_sec"]
    panels = [("q", "joint position q [rad] (dashed: goal)")]
    if "w[0]" in log:
        panels.append(("w", "offset w [N m]"))
    if "psi[0]" in log:
        panels.append(("psi", "GP term Psi [N m]"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True, squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (signal, label) in zip(axes[:, 0], panels):
        for j in range(joints):
            color = colors[j % len(colors)]
            ax.plot(t, log[f"{signal}[{j}]"], color=color, linewidth=0.8, label=f"joint {j + 1}")
            if signal == "q":
                ax.plot(t, log[f"goal[{j}]"], color=color, linewidth=0.6, linestyle="--")
        ax.set_ylabel(label, fontsize=8)
    axes[0][0].legend(fontsize=7, ncol=joints, loc="upper center", bbox_to_anchor=(0.5, 1.25))
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle(os.path.basename(logs[0]), fontsize=9, y=0.995)
    fig.tight_layout()
    out = os.path.join(out_dir, "kuka_trajectory.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tables", help="output directory of a kuka_tables run (summary.json)")
    parser.add_argument("--trajectory", help="output directory of a kuka run with log_csv: true")
    parser.add_argument("--out", default="docs/figures", help="where the PNG files go")
    args = parser.parse_args()
    if not args.tables and not args.trajectory:
        parser.error("give --tables DIR and/or --trajectory DIR")
    os.makedirs(args.out, exist_ok=True)
    if args.tables:
        tables_figure(args.tables, args.out)
    if args.trajectory:
        trajectory_figure(args.trajectory, args.out)


if __name__ == "__main__":
    main()
