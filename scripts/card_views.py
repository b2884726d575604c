#!/usr/bin/env python3
"""What a mission's classifier answers for each card, from the camera views the simulator renders.

Two measurements (docs/RESULTS.md, "Closed loop"):

``mission``: the confusion per card summed over runs of a mission scenario (report.json files, or
sweep folders whose runs/*/report.json are read), with the runs grouped by the mission's state source.
The classify task's confusion matrix is per true class; each card's row is its class's row, so
the cards of the scenario must have distinct classes (the script refuses otherwise).

``arc``: one card of a mission scenario seen from every angle. The scenario's robot is replaced by
a scripted one that circles the card at a fixed distance, facing it, from -80 to +80 degrees off
the card's normal (0.5 s per 2 degrees, so 5 camera frames per step at 10 Hz), with every other
card removed and the obstacles inside the circle other than walls taken away; the classify task keeps its weights
and its camera (noise included) and classifies every frame showing the card (min_pixels 1). The
answers are binned by the angle off the normal. ``--index`` shows another Fashion-MNIST test image
on the card. Used to choose explore.json's targets and cards:

    scripts/card_views.py mission out/before              # a sweep folder, or report.json files
    scripts/card_views.py arc scenarios/examples/explore.json --card dress --radius 0.6
    scripts/card_views.py arc scenarios/examples/explore.json --card dress --radius 0.6 --index 2
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_MITE = os.path.join(HERE, "..", "build", "release", "mite")


def short(name):
    return name.split("/")[0][:7]


def print_table(title, rows, classes):
    """rows: list of (label, counts per class). Only the classes some row answered get a column."""
    used = [k for k in range(len(classes)) if any(counts[k] for _, counts in rows)]
    width = max([len(label) for label, _ in rows] + [len(title)])
    print(title.ljust(width) + "".join(short(classes[k]).rjust(9) for k in used) + "  answers")
    for label, counts in rows:
        print(label.ljust(width) + "".join(str(counts[k]).rjust(9) for k in used) + str(sum(counts)).rjust(9))


def report_files(paths):
    files = []
    for path in paths:
        if os.path.isdir(path):
            found = sorted(glob.glob(os.path.join(path, "runs", "*", "report.json")))
            found += [os.path.join(path, "report.json")] if os.path.isfile(os.path.join(path, "report.json")) else []
            if not found:
                sys.exit(f"card_views: {path} holds no report.json and no runs/*/report.json")
            files += found
        else:
            files.append(path)
    return files


def mission(args):
    groups = {}  # state source -> (classes, cards, summed confusion, runs, successes)
    for path in report_files(args.reports):
        with open(path) as f:
            report = json.load(f)
        robot = report["robots"][0]
        row = robot["mission"][0]
        source = row["state_source"]
        classification = robot["classification"][0]
        classes = classification["classes"]
        cards = row["top_down"]["cards"]
        card_classes = [c["class"] for c in cards]
        if len(set(card_classes)) != len(card_classes):
            sys.exit(f"card_views: {path}: two cards share a class, the confusion cannot tell them apart")
        entry = groups.setdefault(source, [classes, cards, [[0] * len(classes) for _ in cards], 0, 0])
        for i, card in enumerate(cards):
            counts = classification["confusion"][classes.index(card["class"])]
            entry[2][i] = [a + b for a, b in zip(entry[2][i], counts)]
        entry[3] += 1
        entry[4] += 1 if row["success"] else 0
    for source, (classes, cards, confusion, runs, successes) in sorted(groups.items()):
        print(f"{source}: {runs} runs, {successes} successful")
        rows = [(f"{c['name']} ({c['class']}{', target' if c['target'] else ''})", confusion[i]) for i, c in enumerate(cards)]
        print_table("card (true class)", rows, classes)
        print()


def arc_scenario(scenario, card_name, radius, index, step_deg):
    robot = scenario["robots"][0]
    cards = scenario["world"]["cards"]
    card = next((c for c in cards if c.get("name") == card_name), None)
    if card is None:
        sys.exit(f"card_views: no card named {card_name!r} in /world/cards")
    if index is not None:
        card["image"] = {"index": index}
        card.pop("label", None)
    scenario["world"]["cards"] = [card]
    cx, cy = card["position_m"][0], card["position_m"][1]
    normal = math.radians(card.get("rpy_deg", [0, 0, 0])[2])
    height = robot.get("position_m", [0, 0, 0.06])[2]
    waypoints = []
    for k, angle in enumerate(range(-80, 81, step_deg)):
        a = normal + math.radians(angle)
        x, y = cx + radius * math.cos(a), cy + radius * math.sin(a)
        waypoints.append({"t_s": 0.5 * k, "position_m": [x, y, height], "yaw_deg": math.degrees(math.atan2(cy - y, cx - x))})
    for key in ("control", "position_m", "yaw_deg"):
        robot.pop(key, None)
    robot["waypoints"] = waypoints
    robot["tasks"] = [t for t in robot["tasks"] if t["kind"] == "classify"]
    robot["tasks"][0]["min_pixels"] = 1
    scenario["duration_s"] = waypoints[-1]["t_s"]

    # Obstacles between the circle and the card would hide it; walls stay (the card's background).
    def in_the_way(o):
        px, py = o["position_m"][0], o["position_m"][1]
        return "wall" not in o.get("name", "") and math.hypot(px - cx, py - cy) < radius + 0.3
    scenario["world"]["obstacles"] = [o for o in scenario["world"].get("obstacles", []) if not in_the_way(o)]
    return scenario


def arc(args):
    with open(args.scenario) as f:
        scenario = json.load(f)
    base = os.path.dirname(os.path.abspath(args.scenario))
    for task in scenario["robots"][0]["tasks"]:
        if "weights" in task and args.weights:
            task["weights"] = os.path.abspath(args.weights)
        elif "weights" in task and not os.path.isabs(task["weights"]):
            task["weights"] = os.path.normpath(os.path.join(base, task["weights"]))
    scenario = arc_scenario(scenario, args.card, args.radius, args.index, args.step)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "arc.json")
        with open(path, "w") as f:
            json.dump(scenario, f)
        command = [args.mite, "run", path, "--out", os.path.join(tmp, "out"), "--quiet", "--trace"]
        if args.seed is not None:
            command += ["--seed", str(args.seed)]
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(tmp, "out", "report.json")) as f:
            classes = json.load(f)["robots"][0]["classification"][0]["classes"]
        bins = {}
        with open(os.path.join(tmp, "out", "trace.jsonl")) as f:
            for line in f:
                if '"class"' not in line:
                    continue
                record = json.loads(line)
                if record["kind"] != "class":
                    continue
                angle = -80 + 2 * args.step * record["t_ns"] / 1e9  # 0.5 s per step
                low = int((angle + 80) // args.bin) * args.bin - 80
                counts = bins.setdefault(min(low, 80 - args.bin), [0] * len(classes))
                counts[int(record["values"][2])] += 1
    label = f"{args.card}" + (f" (image {args.index})" if args.index is not None else "") + f", {args.radius} m"
    rows = [(f"{low:+d}..{low + args.bin:+d} deg", bins[low]) for low in sorted(bins)]
    print_table(label, rows, classes)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    m = sub.add_parser("mission", help="confusion per card over mission runs")
    m.add_argument("reports", nargs="+", help="report.json files or folders (a run's or a sweep's)")
    m.set_defaults(run=mission)
    a = sub.add_parser("arc", help="one card seen from -80 to +80 degrees off its normal")
    a.add_argument("scenario")
    a.add_argument("--card", required=True, help="the card's /world/cards/*/name")
    a.add_argument("--radius", type=float, default=0.6, help="distance from the card, m")
    a.add_argument("--index", type=int, help="show this Fashion-MNIST test image instead")
    a.add_argument("--seed", type=int)
    a.add_argument("--weights", help="the classifier's weights instead of the scenario's (for a scenario copied elsewhere)")
    a.add_argument("--step", type=int, default=2, help="degrees per 0.5 s")
    a.add_argument("--bin", type=int, default=20, help="degrees per table row")
    a.add_argument("--mite", default=DEFAULT_MITE)
    a.set_defaults(run=arc)
    args = parser.parse_args()
    args.run(args)


if __name__ == "__main__":
    main()
