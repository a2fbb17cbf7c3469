#!/usr/bin/env python3
"""Draws an ablation as one PNG from the summary.json of one `idlearn run` per setting, side by side.

Planar Table I grids: each setting's CONST error and GP+CONST / CONST ratio per noise level.
KUKA Tables II/III grids (`kuka_tables`, `kuka_robust`): each setting's GP+CONST acceleration tracking
error per learning rate (mean over policies and seeds; CONST's as a black tick) and per policy at the
lowest learning rate (mean over seeds).

Each setting is LABEL=DIR (split at the last "="), DIR an output directory of a planar grid (e.g. `idlearn run planar_table1
--set estimator.kind=kalman --out DIR`). Per noise level the script averages the position tracking error
over learning rates and seeds for each variant, as table.md does; a setting with a missing or non-ok run
is refused (the mean would be over fewer runs than the table claims), and so are settings of different kinds.

usage: plot_ablation.py --setting "paper=out/t1" --setting "Kalman=out/t1_kalman" --title TITLE --out FILE.png
"""
import argparse
import json
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


PLANAR_TITLE = "Planar Table I grid"


def read_runs(directory):
    """(kind, runs) of an output directory; every run must be ok."""
    path = os.path.join(directory, "summary.json")
    try:
        with open(path) as stream:
            summary = json.load(stream)
        runs, kind = summary["runs"], summary.get("kind", "planar")
    except (OSError, ValueError, KeyError) as error:
        raise SystemExit(f"cannot read the runs of {path}: {error}")
    for run in runs:
        if run.get("status") != "ok":
            raise SystemExit(f"{path}: run {run.get('run')} has status {run.get('status')!r}, not 'ok'")
    return kind, runs


def noise_means(directory):
    """{noise: {variant: mean position error}} over learning rates and seeds."""
    path = os.path.join(directory, "summary.json")
    _, runs = read_runs(directory)
    errors = defaultdict(list)
    for run in runs:
        errors[(run["noise_std"], run["variant"])].append(run["tracking_error_position"])
    means = defaultdict(dict)
    for (noise, variant), values in errors.items():
        means[noise][variant] = sum(values) / len(values)
    for noise, variants in means.items():
        if "CONST" not in variants or "GP+CONST" not in variants:
            raise SystemExit(f"{path}: noise {noise:g} lacks a CONST or a GP+CONST run")
    return means


def kuka_means(directory):
    """{(learning rate, policy, variant): mean acceleration tracking error over seeds}."""
    _, runs = read_runs(directory)
    errors = defaultdict(list)
    for run in runs:
        errors[(run["learning_rate"], run["policy"], run["variant"])].append(run["tracking_error_acceleration"])
    means = {key: sum(values) / len(values) for key, values in errors.items()}
    if not any(variant == "GP+CONST" for _, _, variant in means):
        raise SystemExit(f"{directory}: no GP+CONST run")
    return means


def kuka_figure(settings, title, out):
    """GP+CONST's acceleration error per learning rate and, at the lowest rate, per policy."""
    rates = sorted({rate for _, means in settings for rate, _, _ in means}, reverse=True)
    policies = sorted({policy for _, means in settings for _, policy, _ in means})
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    width = 0.8 / len(settings)

    def mean_over_policies(means, rate, variant):
        values = [means[(rate, p, variant)] for p in policies if (rate, p, variant) in means]
        return sum(values) / len(values) if len(values) == len(policies) else float("nan")

    for index, (label, means) in enumerate(settings):
        offset = (index - (len(settings) - 1) / 2) * width
        left.bar([n + offset for n in range(len(rates))],
                 [mean_over_policies(means, rate, "GP+CONST") for rate in rates], width, label=label)
        right.bar([n + offset for n in range(len(policies))],
                  [means.get((rates[-1], p, "GP+CONST"), float("nan")) for p in policies], width, label=label)
    _, first = settings[0]
    const_rates = [mean_over_policies(first, rate, "CONST") for rate in rates]
    left.plot(range(len(rates)), const_rates, "k_", markersize=30, label=f"CONST ({settings[0][0]})")
    right.plot(range(len(policies)), [first.get((rates[-1], p, "CONST"), float("nan")) for p in policies], "k_",
               markersize=30, label=f"CONST ({settings[0][0]})")
    left.set_xticks(range(len(rates)))
    left.set_xticklabels([f"{rate:g}" for rate in rates])
    left.set_xlabel("learning rate eta")
    left.set_ylabel("GP+CONST acceleration error [rad/s^2]\n(mean over policies and seeds)")
    right.set_xticks(range(len(policies)))
    right.set_xticklabels([["I", "II", "III", "IV"][p - 1] if 1 <= p <= 4 else str(p) for p in policies])
    right.set_xlabel(f"policy (learning rate {rates[-1]:g})")
    right.set_ylabel("acceleration error [rad/s^2] (mean over seeds)")
    left.legend(fontsize=7, loc="lower left")
    fig.suptitle(title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print("wrote", out)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--setting", action="append", required=True, metavar="LABEL=DIR",
                        help="a setting's label and its output directory (repeat, in plotting order)")
    parser.add_argument("--title", default=PLANAR_TITLE, help="the figure's title")
    parser.add_argument("--out", required=True, help="the PNG file to write")
    args = parser.parse_args()
    settings = []
    for item in args.setting:
        label, separator, directory = item.rpartition("=")  # the label may contain "="
        if not separator or not label or not directory:
            raise SystemExit(f"--setting needs LABEL=DIR, got {item!r}")
        settings.append((label, directory))
    kinds = {read_runs(directory)[0] for _, directory in settings}
    if len(kinds) != 1:
        raise SystemExit(f"the settings are grids of different kinds: {', '.join(sorted(kinds))}")
    if kinds == {"kuka"}:
        kuka_figure([(label, kuka_means(directory)) for label, directory in settings],
                    args.title if args.title != PLANAR_TITLE else "KUKA Tables II/III grid", args.out)
        return
    settings = [(label, noise_means(directory)) for label, directory in settings]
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
