"""Frames grabbed along a run, saved as a contact sheet: what the robot's camera saw, noisy as
its software sees it, each with its simulated time.

    PYTHONPATH=build/release/python python3 python/examples/contact_sheet.py --out out/contact_sheet.png

A mite.Simulation of scenarios/examples/explore.json stepped --every seconds; at each stop the
latest frame (a NumPy uint8 array) goes into the sheet. The run itself is not changed by
looking: its trace hash, printed at the end, is `mite run`'s."""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import mite  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=pathlib.Path, default=ROOT / "scenarios" / "examples" / "explore.json")
    parser.add_argument("--robot", type=int, default=0)
    parser.add_argument("--every", type=float, default=1.0, help="seconds between frames grabbed")
    parser.add_argument("--columns", type=int, default=4)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out/contact_sheet.png"))
    args = parser.parse_args()

    sim = mite.Simulation(args.scenario)
    robot = sim.robots[args.robot]
    shots = []
    while not sim.done:
        sim.step(args.every)
        if robot.frame is not None:
            shots.append((sim.time, robot.exposures, robot.frame))
    report = sim.finish()

    rows = (len(shots) + args.columns - 1) // args.columns
    figure, axes = plt.subplots(rows, args.columns, figsize=(2.2 * args.columns, 2.4 * rows), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, (t, exposure, frame) in zip(axes.flat, shots):
        ax.imshow(frame, cmap="gray", vmin=0, vmax=255, interpolation="nearest")
        ax.set_title("t = %.1f s (#%d)" % (t, exposure), fontsize=8)
    figure.suptitle("%s: %s's camera" % (report["scenario"]["name"], robot.name))
    figure.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=100)
    print("wrote %s: %d frames; trace hash %s" % (args.out, len(shots), report["trace_hash"]))


if __name__ == "__main__":
    main()
