"""PyTorch's training throughput and batch-1 latency for MicroBotNet x0.32 (1x32x32, 10 classes)
on this machine's CPU: the anchors issue 6 compares mite against.

    /usr/bin/python3 scripts/pytorch/bench_training.py [--threads 2 1] [--steps 300] [--repeats 5]

Training: batch 128 of random 1x32x32 images and labels, cross-entropy, SGD (lr 0.1, momentum
0.9, weight decay 5e-4), train mode (BN batch statistics, dropout); `--warmup` steps first, then
`--repeats` timed runs of `--steps` steps each; images/s per run, and the median. Forward:
eval mode, batch 1, no_grad, 1 thread; median latency over many calls. The load average
(os.getloadavg) is printed before and after each run: other processes share the cores.
Needs torch (Debian 12 python3-torch 1.13.1); not a mite dependency.
"""
import argparse
import json
import os
import statistics
import sys
import time

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from microbotnet import MicroBotNet  # noqa: E402


def load():
    return "%.2f %.2f %.2f" % os.getloadavg()


def train_throughput(threads, steps, warmup, repeats, batch):
    torch.set_num_threads(threads)
    torch.manual_seed(1)
    model = MicroBotNet(0.32, 1, 10).train()
    opt = torch.optim.SGD(model.parameters(), lr=0.1, momentum=0.9, weight_decay=5e-4)
    loss_fn = torch.nn.CrossEntropyLoss()
    # A pool of distinct batches so nothing is cached across steps.
    xs = [torch.randn(batch, 1, 32, 32) for _ in range(8)]
    ys = [torch.randint(0, 10, (batch,)) for _ in range(8)]

    def step(i):
        opt.zero_grad(set_to_none=True)
        loss = loss_fn(model(xs[i % 8]), ys[i % 8])
        loss.backward()
        opt.step()
        return loss

    for i in range(warmup):
        step(i)
    runs = []
    for r in range(repeats):
        before = load()
        t0, c0 = time.perf_counter(), time.process_time()
        for i in range(steps):
            step(i)
        dt, cpu = time.perf_counter() - t0, time.process_time() - c0
        # CPU seconds of this process (all its threads): with 1 thread, images per CPU-second is
        # what the run would reach on an idle core, less cache and frequency effects of sharing.
        runs.append({"images_per_s": steps * batch / dt, "seconds": dt, "cpu_seconds": cpu,
                     "images_per_cpu_s": steps * batch / cpu, "load_before": before, "load_after": load()})
        print("  threads %d run %d: %.0f images/s (%.1f s wall, %.1f s CPU = %.0f images per CPU-s; load %s -> %s)" %
              (threads, r + 1, runs[-1]["images_per_s"], dt, cpu, runs[-1]["images_per_cpu_s"], before,
               runs[-1]["load_after"]), flush=True)
    return runs


def forward_latency(calls, repeats):
    torch.set_num_threads(1)
    torch.manual_seed(1)
    model = MicroBotNet(0.32, 1, 10).eval()
    x = torch.randn(1, 1, 32, 32)
    runs = []
    with torch.no_grad():
        for _ in range(50):
            model(x)
        for r in range(repeats):
            before = load()
            times = []
            c0 = time.process_time()
            for _ in range(calls):
                t0 = time.perf_counter()
                model(x)
                times.append(time.perf_counter() - t0)
            cpu_us = 1e6 * (time.process_time() - c0) / calls
            runs.append({"median_us": 1e6 * statistics.median(times), "min_us": 1e6 * min(times), "cpu_us": cpu_us,
                         "load_before": before, "load_after": load()})
            print("  forward batch 1, 1 thread, run %d: median %.0f us, min %.0f us, CPU %.0f us per call (load %s -> %s)" %
                  (r + 1, runs[-1]["median_us"], runs[-1]["min_us"], cpu_us, before, runs[-1]["load_after"]), flush=True)
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[2, 1])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--batch", type=int, default=128)
    ap.add_argument("--forward-calls", type=int, default=2000)
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args()
    print("torch", torch.__version__, "| cores", os.cpu_count(), "| load", load(), flush=True)
    result = {"torch_version": torch.__version__, "model": "MicroBotNet x0.32, 1x32x32, 10 classes",
              "batch": args.batch, "steps": args.steps, "training": {}}
    for t in args.threads:
        runs = train_throughput(t, args.steps, args.warmup, args.repeats, args.batch)
        med = statistics.median(r["images_per_s"] for r in runs)
        print("training, %d thread(s): median %.0f images/s, best %.0f; median %.0f images per CPU-s" %
              (t, med, max(r["images_per_s"] for r in runs),
               statistics.median(r["images_per_cpu_s"] for r in runs)), flush=True)
        result["training"][str(t)] = {"median_images_per_s": med, "runs": runs}
    fwd = forward_latency(args.forward_calls, args.repeats)
    result["forward_batch1_1thread"] = {"median_us": statistics.median(r["median_us"] for r in fwd), "runs": fwd}
    print("forward batch 1, 1 thread: median of medians %.0f us" % result["forward_batch1_1thread"]["median_us"])
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
