#!/usr/bin/env python3
"""Draws an ablation of planar Table I grids as one PNG: each setting's CONST error and GP+CONST / CONST
ratio per noise level, side by side, from the summary.json of one `idlearn run` per setting.

Each setting is LABEL=DIR (split at the last "="), DIR an output directory of a planar grid (e.g. `idlearn run planar_table1
--set estimator.kind=kalman --out DIR`). Per noise level the script averages the position tracking error
over learning rates and seeds for each variant, as table.md does; a setting with a missing or non-ok run
is refused (the mean would be over fewer runs than the table claims).

usage: plot_ablation.py --setting "paper=out/t1" --setting "Kalman=out/t1_kalman" --title TITLE --out FILE.png
"""
import argparse
import json
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def noise_means(directory):
    """{noise: {variant: mean position error}} over learning rates and seeds."""
    path = os.path.join(directory, "summary.json")
    try:
        with open(path) as stream:
            runs = json.load(stream)["runs"]
    except (OSError, ValueError, KeyError) as error:
        raise SystemExit(f"cannot read the runs of {path}: {error}")
    errors = defaultdict(list)
    for run in runs:
        if run.get("status") != "ok":
            raise SystemExit(f"{path}: run {run.get('run')} has status {run.get('status')!r}, not 'ok'")
        errors[(run["noise_std"], run["variant"])].append(run["tracking_error_position"])
    means = defaultdict(dict)
    for (noise, variant), values in errors.items():
        means[noise][variant] = sum(values) / len(values)
    for noise, variants in means.items():
        if "CONST" not in variants or "GP+CONST" not in variants:
            raise SystemExit(f"{path}: noise {noise:g} lacks a CONST or a GP+CONST run")
    return means


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--setting", action="append", required=True, metavar="LABEL=DIR",
                        help="a setting's label and its output directory (repeat, in plotting order)")
    parser.add_argument("--title", default="Planar Table I grid", help="the figure's title")
    parser.add_argument("--out", required=True, help="the PNG file to write")
    args = parser.parse_args()
    settings = []
    for item in args.setting:
        label, separator, directory = item.rpartition("=")  # the label may contain "="
        if not separator or not label or not directory:
            raise SystemExit(f"--setting needs LABEL=DIR, got {item!r}")
        settings.append((label, noise_means(directory)))
    noises = sorted({noise for _, means in settings for noise in means}, reverse=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    width = 0.8 / len(settings)
    for index, (label, means) in enumerate(settings):
        xs = [n + (index - (len(settings) - 1) / 2) * width for n in range(len(noises))]
        const = [means[noise]["CONST"] if noise in means else float("nan") for noise in noises]
        ratio = [means[noise]["GP+CONST"] / means[noise]["CONST"] if noise in means else float("nan")
                 for noise in noises]
        left.bar(xs, const, width, label=label)
        right.bar(xs, ratio, width, label=label)
    for axis in (left, right):
        axis.set_xticks(range(len(noises)))
        axis.set_xticklabels([f"{noise:g}" for noise in noises])
        axis.set_xlabel("sensor noise std [m]")
    left.set_yscale("log")
    left.set_ylabel("CONST position error [m] (log)")
    right.set_ylabel("GP+CONST / CONST")
    right.axhline(1.0, color="black", linewidth=0.8)
    right.set_yscale("log")
    left.legend(fontsize=7)
    fig.suptitle(args.title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
