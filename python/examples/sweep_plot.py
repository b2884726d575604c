"""A sweep driven from Python and plotted with matplotlib: the offloading robot's energy and
result latency against its radio's packet loss, for each placement policy.

    PYTHONPATH=build/release/python python3 python/examples/sweep_plot.py --out out/sweep_plot

It runs scenarios/examples/sweeps/offload_lossy_radio.json (4 loss rates x 2 policies x 3 seeds,
each run a `mite run` process, as `mite sweep` runs it) and writes OUT/energy_vs_loss.png.
--duration shortens every run (a one-value axis on /duration_s) and --seeds sets the seeds per
cell, for a quick look."""
import argparse
import collections
import json
import os
import pathlib
import shutil
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import mite  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
LOSS = "/robots/1/radio/loss_probability"
POLICY = "/robots/1/tasks/0/placement"
ENERGY = "/robots/1/energy/total_j"
LATENCY = "/robots/1/tasks/0/latency_s/mean"


def sweep_file(out, duration, seeds):
    """The example sweep, its scenario path made absolute, with a /duration_s axis and another
    number of seeds if asked."""
    source = ROOT / "scenarios" / "examples" / "sweeps" / "offload_lossy_radio.json"
    spec = json.loads(source.read_text())
    spec["scenario"] = str((source.parent / spec["scenario"]).resolve())
    if seeds is not None:
        spec["seeds"] = seeds
    if duration is not None:
        spec["axes"].append({"pointer": "/duration_s", "values": [duration]})
    path = out / "sweep.json"
    path.write_text(json.dumps(spec, indent=2))
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out/sweep_plot"))
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--duration", type=float, help="seconds each run lasts (default: the scenario's)")
    parser.add_argument("--seeds", type=int, help="seeds per cell (default: the sweep file's, 3)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(args.out / "sweep", ignore_errors=True)  # this example's own sweep, run afresh each time
    results = mite.sweep(sweep_file(args.out, args.duration, args.seeds), out=args.out / "sweep", jobs=args.jobs, resume=False)

    cells = collections.defaultdict(list)  # (policy, loss) -> [(energy, latency) per seed]
    for r in results:
        if r["status"] == "ok":
            m = r["metrics"]
            cells[(r["overrides"][POLICY], r["overrides"][LOSS])].append((m[ENERGY], m[LATENCY]))
    figure, (energy_axes, latency_axes) = plt.subplots(1, 2, figsize=(10, 4))
    for policy in sorted({p for p, _ in cells}):
        losses = sorted(loss for p, loss in cells if p == policy)
        energy = [statistics.mean(e for e, _ in cells[(policy, loss)]) * 1e3 for loss in losses]
        latency = [statistics.mean(t for _, t in cells[(policy, loss)]) * 1e3 for loss in losses]
        # Dashed and hollow for the second policy: where adaptive chose offloading every time, the
        # two lines coincide and both stay visible.
        style = dict(marker="o", label=policy, linestyle="--" if policy == "adaptive" else "-",
                     fillstyle="none" if policy == "adaptive" else "full", zorder=3 if policy == "adaptive" else 2)
        energy_axes.plot(losses, energy, **style)
        latency_axes.plot(losses, latency, **style)
        for loss, e, t in zip(losses, energy, latency):
            print("%-8s loss %.1f: %.4f mJ, latency %.2f ms (mean of %d seeds)" % (policy, loss, e, t, len(cells[(policy, loss)])))
    energy_axes.set(xlabel="packet loss probability", ylabel="robot energy (mJ)", title="What it cost")
    latency_axes.set(xlabel="packet loss probability", ylabel="mean result latency (ms)", title="How long results took")
    energy_axes.legend()
    figure.tight_layout()
    figure.savefig(args.out / "energy_vs_loss.png", dpi=100)
    print("wrote", args.out / "energy_vs_loss.png", "from", len(results), "runs")


if __name__ == "__main__":
    main()
