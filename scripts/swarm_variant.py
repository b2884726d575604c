#!/usr/bin/env python3
"""Writes an N-robot variant of a one-robot scenario: the scenario's first robot copied N times.

Copy k is named NAME_k and follows the template's waypoints shifted by its place on a square
grid (``--spacing`` metres apart, centred on the template's path), so no two copies overlap and
every copy sees the same arena from a slightly different place. Relative file names (weights,
masks, images) are rewritten so the variant finds them from where it is written.

Used for scenarios/examples/explore_swarm.json and for the scaling runs of docs/PERFORMANCE.md:

    scripts/swarm_variant.py scenarios/examples/explore_scripted.json --robots 10 --spacing 0.15 --name explore_swarm \
        --duration 6 --camera-rate 5 --shared-channel --offload classifier --out scenarios/examples/explore_swarm.json
    scripts/swarm_variant.py scenarios/examples/explore_scripted.json --robots 100 --out /tmp/explore_100.json
"""
import argparse
import copy
import json
import math
import os
import sys

PATH_KEYS = {"weights", "slipd_mask", "file"}


def rebase_paths(value, source_dir, out_dir):
    if isinstance(value, dict):
        for key, child in value.items():
            if key in PATH_KEYS and isinstance(child, str) and child and not os.path.isabs(child):
                value[key] = os.path.relpath(os.path.join(source_dir, child), out_dir)
            else:
                rebase_paths(child, source_dir, out_dir)
    elif isinstance(value, list):
        for child in value:
            rebase_paths(child, source_dir, out_dir)


def pretty(value, indent=0, width=110):
    """JSON as a person writes it: anything that fits on a line stays on one line."""
    flat = json.dumps(value)
    if len(flat) + indent <= width or not isinstance(value, (dict, list)) or not value:
        return flat
    pad = " " * (indent + 2)
    if isinstance(value, dict):
        items = ["%s%s: %s" % (pad, json.dumps(k), pretty(v, indent + 2, width)) for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    items = [pad + pretty(v, indent + 2, width) for v in value]
    return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"


def grid_offsets(n, spacing):
    columns = math.ceil(math.sqrt(n))
    rows = math.ceil(n / columns)
    out = []
    for k in range(n):
        row, col = divmod(k, columns)
        out.append(((col - (columns - 1) / 2) * spacing, (row - (rows - 1) / 2) * spacing))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", help="a scenario whose first robot is the template (a rig with waypoints)")
    p.add_argument("--robots", type=int, required=True, help="number of copies, >= 1")
    p.add_argument("--spacing", type=float, default=0.05, help="grid spacing of the copies' paths, m (default 0.05)")
    p.add_argument("--name", help="scenario name (default: NAME_N)")
    p.add_argument("--duration", type=float, help="override duration_s")
    p.add_argument("--camera-rate", type=float, help="set the template's camera rate_hz")
    p.add_argument("--shared-channel", action="store_true", help="set /base_station/channel/shared")
    p.add_argument("--offload", action="append", default=[], metavar="TASK",
                   help="set the placement of the template's task TASK to offload (repeatable)")
    p.add_argument("--out", required=True, help="where to write the variant")
    a = p.parse_args()
    if a.robots < 1:
        sys.exit("--robots must be >= 1")
    with open(a.scenario) as f:
        doc = json.load(f)
    template = doc["robots"][0]
    if template.get("kind") != "rig" or "waypoints" not in template:
        sys.exit("the first robot must be a rig with waypoints")
    rebase_paths(doc, os.path.dirname(os.path.abspath(a.scenario)), os.path.dirname(os.path.abspath(a.out)))
    if a.camera_rate is not None:
        template.setdefault("camera", {})["rate_hz"] = a.camera_rate
    tasks = {t.get("name"): t for t in template.get("tasks", [])}
    for name in a.offload:
        if name not in tasks:
            sys.exit("the template has no task named %r" % name)
        tasks[name]["placement"] = "offload"
        tasks[name].pop("adaptive", None)
    robots = []
    width = len(str(a.robots - 1))
    for k, (dx, dy) in enumerate(grid_offsets(a.robots, a.spacing)):
        r = copy.deepcopy(template)
        r["name"] = "%s_%0*d" % (template.get("name", "robot"), width, k)
        for w in r["waypoints"]:
            w["position_m"] = [round(w["position_m"][0] + dx, 6), round(w["position_m"][1] + dy, 6), w["position_m"][2]]
        robots.append(r)
    doc["robots"] = robots
    doc["name"] = a.name or "%s_%d" % (doc.get("name", "scenario"), a.robots)
    if a.duration is not None:
        doc["duration_s"] = a.duration
    if a.shared_channel:
        doc.setdefault("base_station", {}).setdefault("channel", {})["shared"] = True
    with open(a.out, "w") as f:
        f.write(pretty(doc) + "\n")


if __name__ == "__main__":
    main()
