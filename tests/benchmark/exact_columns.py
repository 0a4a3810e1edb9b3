#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Prints a results.csv without its wall-clock columns, rows sorted by replanner and episode, so that two runs of the
same episodes compare with diff: the episode's identity and every outcome measured on the simulated clock stay;
the replanning times and the wall time are wall-clock measurements and differ run to run. Columns go by name, so
the comparison survives new columns."""
import csv
import sys

WALL = ('replan_time', 'obstructed_replan_time', 'obstruction_to_path_time', 'wall_time', 'replan_wall_share')

with open(sys.argv[1]) as f:
    rows = list(csv.DictReader(f))
keep = [k for k in rows[0] if not k.startswith(WALL)]
for row in sorted(rows, key=lambda r: (r['replanner'], int(r['episode']))):
    print(','.join(row[k] for k in keep))
