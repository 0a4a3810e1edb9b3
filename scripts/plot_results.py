#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Plots ompl_replan_benchmark results (Debian's python3-matplotlib).

    scripts/plot_results.py results/panda_spawn_on_path/results.json [more results.json ...] [--out DIR]
    scripts/plot_results.py --replay results/point3d_simple/replays/FromScratch_0.csv [--out DIR]

The first form writes, per results file, <scenario>_success.png, <scenario>_replan_time.png and
<scenario>_length_time.png; the second a 3-D picture of an episode (docs/replay.md), as in the OpenMORE paper's
figure: for a point robot its initial and executed path, for an arm the tool path (initial path, executed path,
collision onsets) with the obstacles' tracks and their final shapes. With --table, the first form also prints a
Markdown table per results file (the one docs/benchmarks.md shows). For watching an episode, see
scripts/ompl_replan_view.
"""
import argparse
import bisect
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def finite(values):
    return [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]


def by_replanner(records):
    groups = {}
    for r in records:
        groups.setdefault(r["replanner"], []).append(r)
    return groups


def plot_results(path, out):
    with open(path) as f:
        records = json.load(f)
    if not records:
        print(f"{path}: no records", file=sys.stderr)
        return []
    scenario = records[0]["scenario"]
    groups = by_replanner(records)
    names = list(groups)
    written = []

    # Success rate per replanner.
    fig, ax = plt.subplots(figsize=(1.4 * len(names) + 2, 3.5))
    rates = [100.0 * sum(r["success"] for r in groups[n]) / len(groups[n]) for n in names]
    bars = ax.bar(range(len(names)), rates, color="tab:green")
    for bar, rate, n in zip(bars, rates, names):
        ax.text(bar.get_x() + bar.get_width() / 2, rate + 1, f"{rate:.0f}%\n(n={len(groups[n])})", ha="center",
                fontsize=8)
    ax.set_xticks(range(len(names)), names, rotation=20, ha="right", fontsize=8)
    ax.set_ylim(0, 115)
    ax.set_ylabel("success rate [%]")
    ax.set_title(f"{scenario}: success (goal reached, no collision)")
    fig.tight_layout()
    written.append(os.path.join(out, f"{scenario}_success.png"))
    fig.savefig(written[-1], dpi=120)
    plt.close(fig)

    # Replanning time distributions: per-episode mean and p95, and p95 of obstructed calls.
    fig, axes = plt.subplots(1, 2, figsize=(2.2 * len(names) + 3, 3.8), sharey=True)
    for ax, key, title in ((axes[0], "replan_time_mean", "mean per episode"),
                           (axes[1], "obstructed_replan_time_p95", "p95 of obstructed calls per episode")):
        data = [[1e3 * v for v in finite(r[key] for r in groups[n] if r["replan_calls"] > 0)] or [float("nan")]
                for n in names]
        ax.boxplot(data, labels=names, showfliers=True)
        ax.set_title(title, fontsize=9)
        ax.tick_params(axis="x", labelrotation=20, labelsize=8)
        ax.set_yscale("log")
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("replanning time [ms]")
    fig.suptitle(f"{scenario}: replanning time")
    fig.tight_layout()
    written.append(os.path.join(out, f"{scenario}_replan_time.png"))
    fig.savefig(written[-1], dpi=120)
    plt.close(fig)

    # Traversed length relative to the initial path, and execution time (successful episodes).
    fig, axes = plt.subplots(1, 2, figsize=(2.2 * len(names) + 3, 3.8))
    for ax, key, label in ((axes[0], "relative_length", "traversed / initial path length"),
                           (axes[1], "execution_time", "execution time [s]")):
        data = [finite(r[key] for r in groups[n] if r["success"]) or [float("nan")] for n in names]
        ax.boxplot(data, labels=names)
        ax.set_ylabel(label)
        ax.tick_params(axis="x", labelrotation=20, labelsize=8)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{scenario}: path length and execution time (successful episodes)")
    fig.tight_layout()
    written.append(os.path.join(out, f"{scenario}_length_time.png"))
    fig.savefig(written[-1], dpi=120)
    plt.close(fig)
    return written


def percentile(values, q):
    values = sorted(finite(values))
    if not values:
        return float("nan")
    position = q * (len(values) - 1)
    low = math.floor(position)
    high = min(low + 1, len(values) - 1)
    return values[low] + (values[high] - values[low]) * (position - low)


def longest_call(group):
    """The longest replan() call of the episodes, with the CPU time its thread had in it: a call much longer than
    its CPU time waited for a core."""
    calls = [r for r in group if finite([r["replan_time_max"]])]
    if not calls:
        return "nan"
    longest = max(calls, key=lambda r: r["replan_time_max"])
    cpu = longest.get("replan_time_max_cpu")
    return f"{1e3 * longest['replan_time_max']:.1f} ms" + (f" ({1e3 * cpu:.1f})" if cpu is not None else "")


def checks_per_call(group):
    """The median of the episodes' median collision checks per call, and the most any call made (the work budget's
    unit; results of versions before it lack the columns)."""
    if not any(r.get("replan_checks_p50") is not None for r in group):
        return "n/a"
    most = max((r.get("replan_checks_max") or 0) for r in group)
    return f"{percentile([r.get('replan_checks_p50') for r in group], 0.5):.0f} ({most})"


def table(path):
    """A Markdown table: per replanner, over the episodes of one results file."""
    with open(path) as f:
        records = json.load(f)
    if not records:
        return ""
    # Results of versions without the separation columns read as "no person".
    people = any(r.get("min_separation") is not None for r in records)
    header = ("| replanner | episodes | success | collisions | collisions stopped | escapes | obstructed replan p50 "
              "| obstructed replan p95 | longest call (its CPU time) | all calls mean | all calls p95 "
              "| checks per call p50 (max) | reported paths "
              "| obstruction to new path, max p50 | traversed / initial | execution p50 | replanner share of wall time |")
    columns = 17
    if people:
        header += " min separation | SSM violation, worst episode (episodes) | max speed near a person |"
        columns += 3
    lines = [f"**{records[0]['scenario']}**", "", header, "|" + "---|" * columns]
    for name, group in by_replanner(records).items():
        obstructed = [r for r in group if r["obstructed_replan_calls"] > 0]
        success = 100.0 * sum(r["success"] for r in group) / len(group)
        cells = [
            name, str(len(group)), f"{success:.0f} %", str(sum(r["collisions"] for r in group)),
            str(sum(r.get("collisions_stopped") or 0 for r in group)), str(sum(r.get("escapes") or 0 for r in group)),
            f"{1e3 * percentile([r['obstructed_replan_time_p50'] for r in obstructed], 0.5):.1f} ms",
            f"{1e3 * percentile([r['obstructed_replan_time_p95'] for r in obstructed], 0.95):.1f} ms",
            longest_call(group),
            f"{1e3 * percentile([r['replan_time_mean'] for r in group], 0.5):.1f} ms",
            f"{1e3 * percentile([r['replan_time_p95'] for r in group], 0.95):.1f} ms",
            checks_per_call(group),
            str(sum(r.get("reported_paths") or 0 for r in group)),
            f"{1e3 * percentile([r['obstruction_to_path_time_max'] for r in obstructed], 0.5):.0f} ms",
            f"{percentile([r['relative_length'] for r in group if r['success']], 0.5):.3f}",
            f"{percentile([r['execution_time'] for r in group if r['success']], 0.5):.2f} s",
            f"{100.0 * percentile([r['replan_wall_share'] for r in group], 0.5):.0f} %",
        ]
        if people:
            separations = finite(r.get("min_separation") for r in group)
            violations = finite(r.get("ssm_violation_time") for r in group)
            speeds = finite(r.get("max_speed_near_human") for r in group)
            cells += [
                f"{min(separations):.3f} m" if separations else "no person",
                f"{max(violations, default=0.0):.2f} s ({sum(v > 0 for v in violations)})",
                f"{max(speeds, default=0.0):.2f} m/s",
            ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def read_replay(path):
    """The rows of a replay that the picture needs. Replays of format version 2 (docs/replay.md) and of before it
    (no format row, point robots only) are read; a later version is refused."""
    replay = {"version": 1, "robot": None, "times": [], "executed": [], "tool": [], "paths": [], "path_tools": [], "obstacles": {},
              "people": set(), "shapes": {}, "collisions": []}
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            cells = line.rstrip("\n").split(",")
            kind = cells[0]
            if kind == "format":
                if cells[1:2] != ["ompl_replan_replay"] or cells[2:3] != ["2"]:
                    raise ValueError(f"{path}: replay format {','.join(cells[1:])} is not supported (this script reads "
                                     "version 2 and the unversioned replays before it)")
                replay["version"] = 2
            elif kind == "robot":
                replay["robot"] = cells[1]
            elif kind == "q":
                replay["times"].append(float(cells[1]))
                replay["executed"].append([float(c) for c in cells[2:]])
            elif kind == "tool":
                replay["tool"].append([float(c) for c in cells[2:5]])
            elif kind == "path":
                t, k = float(cells[1]), int(cells[2])
                if k == 0:
                    replay["paths"].append((t, []))
                replay["paths"][-1][1].append([float(c) for c in cells[3:]])
            elif kind == "path_tool":
                if int(cells[2]) == 0:
                    replay["path_tools"].append([])
                replay["path_tools"][-1].append([float(c) for c in cells[3:6]])
            elif kind == "shape" and cells[2] == "true":
                replay["shapes"][cells[3]] = (cells[4], float(cells[5]), float(cells[6]),
                                              [float(c) for c in cells[7:10]])
            elif kind == "obstacle" and cells[2] == "true":
                # x, y, z at 4..6; replays since the velocities were added go on with the quaternion, the linear and
                # angular velocity, the stamp and the person flag (cells[18]).
                replay["obstacles"].setdefault(cells[3], []).append([float(c) for c in cells[4:7]])
                if len(cells) > 18 and cells[18] == "1":
                    replay["people"].add(cells[3])
            elif kind == "collision":
                replay["collisions"].append((float(cells[1]), cells[2], cells[5].split(";") if cells[5:] else []))
    return replay


def draw_shape(ax, shape, centre, colour):
    """A wireframe of an obstacle's shape at its last position (spheres and capsules as spheres or a vertical
    capsule outline, boxes as their edges; orientation is not drawn)."""
    import numpy as np
    kind, radius, length, size = shape
    if kind == "box" or kind == "mesh":
        half = [s / 2 for s in size]
        corners = [[centre[i] + (half[i] if (c >> i) & 1 else -half[i]) for i in range(3)] for c in range(8)]
        for a in range(8):
            for i in range(3):
                b = a | (1 << i)
                if b != a:
                    ax.plot(*zip(corners[a], corners[b]), color=colour, linewidth=0.6)
        return
    u, v = np.mgrid[0:2 * np.pi:16j, 0:np.pi:9j]
    x, y, z = np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)
    stretch = length / 2 if kind in ("capsule", "cylinder") else 0.0
    z = radius * z + np.sign(z) * stretch
    ax.plot_wireframe(centre[0] + radius * x, centre[1] + radius * y, centre[2] + z, color=colour, linewidth=0.4)


def plot_replay(path, out):
    replay = read_replay(path)
    executed = replay["executed"]
    arm = replay["version"] >= 2 and replay["robot"] != "point"
    if arm and not replay["tool"]:
        print(f"{path}: an arm replay without tool positions", file=sys.stderr)
        return []
    if not arm and (not executed or len(executed[0]) not in (2, 3)):
        print(f"{path}: not a 2-D or 3-D point-robot replay, and no arm replay (format version 2)", file=sys.stderr)
        return []
    three = arm or len(executed[0]) == 3
    fig = plt.figure(figsize=(6.5, 5.5))
    ax = fig.add_subplot(111, projection="3d" if three else None)

    def draw(points, **kw):
        cols = list(zip(*points))
        ax.plot(*cols, **kw)

    if arm:
        trace = replay["tool"]
        if replay["path_tools"]:
            draw(replay["path_tools"][0], color="tab:blue", linestyle="--", label="initial path (tool)")
        for later in replay["path_tools"][1:]:
            draw(later, color="tab:blue", linewidth=0.5, alpha=0.35)
        draw(trace, color="tab:red", linewidth=2, label="executed path (tool)")
        for k, (t, obstacle, links) in enumerate(replay["collisions"]):
            # The tool at the last frame at or before the onset.
            index = max(0, bisect.bisect_right(replay["times"], t) - 1)
            ax.scatter(*[[c] for c in trace[index]], color="black", marker="x", s=60,
                       label="collision onset" if k == 0 else None)
        points = trace
    else:
        if replay["paths"]:
            draw(replay["paths"][0][1], color="tab:blue", linestyle="--", label="initial path")
        draw(executed, color="tab:red", linewidth=2, label="executed path")
        points = executed
    for name, track in replay["obstacles"].items():
        cols = list(zip(*track))
        if not three:
            cols = cols[:2]
        colour = ("tab:orange", "tab:orange") if name in replay["people"] else ("0.4", "0.3")
        ax.plot(*cols, color=colour[0], linewidth=0.8)
        if arm and name in replay["shapes"]:
            draw_shape(ax, replay["shapes"][name], track[-1], colour[1])
        else:
            ax.scatter(*[[c[-1]] for c in cols], color=colour[1], s=60, marker="s")
    ax.scatter(*[[c] for c in points[0]], color="tab:green", s=40, label="start")
    ax.scatter(*[[c] for c in points[-1]], color="black", s=40, marker="*", label="end")
    ax.set_xlabel("x [m]" if arm else "x")
    ax.set_ylabel("y [m]" if arm else "y")
    if three:
        ax.set_zlabel("z [m]" if arm else "z")
    if arm:
        # Equal scales, so that the workspace is not distorted.
        everything = points + [p for track in replay["obstacles"].values() for p in track[-1:]]
        lows = [min(p[i] for p in everything) for i in range(3)]
        highs = [max(p[i] for p in everything) for i in range(3)]
        half = max(h - lo for lo, h in zip(lows, highs)) / 2 + 0.1
        for setter, lo, h in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lows, highs):
            setter((lo + h) / 2 - half, (lo + h) / 2 + half)
    ax.legend(loc="upper left", fontsize=8)
    what = "obstacle tracks and final shapes" if arm else "obstacle tracks, squares: final positions"
    ax.set_title(f"{os.path.basename(path)} (grey: {what}, orange: people)", fontsize=9)
    fig.tight_layout()
    name = os.path.splitext(os.path.basename(path))[0]
    target = os.path.join(out, f"replay_{name}.png")
    fig.savefig(target, dpi=120)
    plt.close(fig)
    return [target]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="*", help="results.json files")
    parser.add_argument("--replay", action="append", default=[], help="a replay CSV of an episode (docs/replay.md)")
    parser.add_argument("--out", help="folder for the PNG files (default: next to each input)")
    parser.add_argument("--table", action="store_true", help="also print a Markdown table per results file")
    args = parser.parse_args()
    if not args.results and not args.replay:
        parser.error("give results.json files or --replay FILE")
    for path in args.results:
        out = args.out or os.path.dirname(os.path.abspath(path))
        os.makedirs(out, exist_ok=True)
        for p in plot_results(path, out):
            print(p)
        if args.table:
            print(table(path))
    for path in args.replay:
        out = args.out or os.path.dirname(os.path.abspath(path))
        os.makedirs(out, exist_ok=True)
        try:
            written = plot_replay(path, out)
        except (OSError, ValueError) as e:
            sys.exit(f"plot_results.py: {e}")
        for p in written:
            print(p)


if __name__ == "__main__":
    main()
