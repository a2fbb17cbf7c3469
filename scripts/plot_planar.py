#!/usr/bin/env python3
"""Draws the planar study's figures as PNG from idlearn outputs.

  fig1_no_feedback.png   desired figure eight vs the trajectory without feedback terms (planar_fig1 run)
  fig2_learning_rate.png tracking error and mean |w| per learning rate, CONST vs GP+CONST (planar_table1)

usage: plot_planar.py --table1 out/planar_table1 --fig1 out/planar_fig1 --out docs/figures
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


def figure1(fig1_dir, out_dir):
    logs = sorted(glob.glob(os.path.join(fig1_dir, "run*_NONE_*.csv")))
    if not logs:
        raise SystemExit(f"no NONE-variant CSV log in {fig1_dir} (run: idlearn run planar_fig1 --out {fig1_dir})")
    log = read_csv(logs[0])
    plt.figure(figsize=(5, 4))
    plt.plot(log["q_ref[0]"], log["q_ref[1]"], color="green", label="desired")
    plt.plot(log["q[0]"], log["q[1]"], color="orange", label="approximate model, no feedback")
    for other, color, label in (("CONST", "tab:blue", "CONST"), ("GP_CONST", "tab:red", "GP+CONST")):
        found = sorted(glob.glob(os.path.join(fig1_dir, f"run*_{other}_*.csv")))
        if found:
            run = read_csv(found[0])
            plt.plot(run["q[0]"], run["q[1]"], color=color, linewidth=0.8, label=label)
    plt.xlabel("x [m]")
    plt.ylabel("y [m]")
    plt.axis("equal")
    plt.legend(fontsize=8)
    plt.title("Planar point mass: desired vs actual")
    plt.tight_layout()
    path = os.path.join(out_dir, "fig1_no_feedback.png")
    plt.savefig(path, dpi=120)
    print("wrote", path)


def figure2(table1_dir, out_dir):
    with open(os.path.join(table1_dir, "summary.json")) as stream:
        runs = json.load(stream)["runs"]
    error = defaultdict(list)
    offset = defaultdict(list)
    for run in runs:
        if run["noise_std"] > 1e-3 * (1 + 1e-9):
            continue  # Fig. 2 averages over noise 1e-3, 1e-4, 1e-5
        key = (run["variant"], run["learning_rate"])
        error[key].append(run["tracking_error_position"])
        offset[key].append(run["mean_abs_offset"])
    rates = sorted({rate for _, rate in error})
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(5, 6), sharex=True)
    for variant, color in (("CONST", "tab:blue"), ("GP+CONST", "tab:red")):
        top.plot(rates, [sum(error[(variant, r)]) / len(error[(variant, r)]) for r in rates], "o-", color=color, label=variant)
        bottom.plot(rates, [sum(offset[(variant, r)]) / len(offset[(variant, r)]) for r in rates], "o-", color=color,
                    label=variant)
    top.set_ylabel("position tracking error [m]")
    bottom.set_ylabel("mean |w| [N]")
    bottom.set_xlabel("learning rate")
    top.legend()
    top.set_title("Mean over noise 1e-3, 1e-4, 1e-5 and seeds")
    fig.tight_layout()
    path = os.path.join(out_dir, "fig2_learning_rate.png")
    fig.savefig(path, dpi=120)
    print("wrote", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--table1", default="out/planar_table1", help="output directory of planar_table1")
    parser.add_argument("--fig1", default="out/planar_fig1", help="output directory of planar_fig1")
    parser.add_argument("--out", default="docs/figures", help="directory for the PNG files")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    figure1(args.fig1, args.out)
    figure2(args.table1, args.out)


if __name__ == "__main__":
    main()
