"""Writes tests/classify/data/pytorch/: a PyTorch MicroBotNet's state_dict as safetensors, and
fixed inputs with PyTorch's eval-mode logits, for mite's interoperability test
(tests/classify/pytorch_interop_test.cpp).

    /usr/bin/python3 scripts/pytorch/export_fixture.py [--out tests/classify/data/pytorch]

Needs torch (Debian 12: apt-get install python3-torch python3-numpy, PyTorch 1.13.1); nothing
else, the safetensors format is written here by hand. Deterministic: fixed seeds, CPU.

Files:
  microbotnet_x032_1ch.safetensors  state_dict of MicroBotNet x0.32, 1 input channel, 10 classes,
                                    with non-trivial BN statistics, in the authors' layout
                                    (lastBN), saved as the authors' code saves a checkpoint and
                                    converted by convert_authors_checkpoint.py; __metadata__
                                    carries the mite.model / mite.preprocess entries that
                                    classify::load_classifier (mite eval, a scenario's classify
                                    task) needs to rebuild the network
  microbotnet_x032_1ch.json         4 input images [4, 1, 32, 32] (float32 values) and PyTorch's
                                    eval-mode float32 logits (plus a float64 reference)
  state_dicts.json                  state_dict keys/shapes and parameter counts of MicroBotNet
                                    at several widths and input channel counts
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convert_authors_checkpoint import convert  # noqa: E402
from microbotnet import MicroBotNet, parameter_count  # noqa: E402
from safetensors_io import DTYPES  # noqa: E402


def f32_list(t):
    # repr of a float32 is its shortest round-trip decimal; parsed as double and cast to float
    # it gives the same float32 bits.
    return [float(repr(v)) for v in t.detach().numpy().astype(np.float32).reshape(-1)]


def make_nontrivial(model, channels, size, head=None):
    """Non-trivial parameters where the reference initialisation is degenerate: BN gamma/beta
    (1, 0), linears (N(0, 0.01), bias 0); BN running statistics from six training-mode forwards
    on random batches, averaged, then jittered. Leaves the model in eval mode."""
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.weight.uniform_(0.5, 1.5)
                m.bias.normal_(0.0, 0.2)
            elif isinstance(m, torch.nn.Linear):
                m.weight.normal_(0.0, 1.0 / m.in_features ** 0.5)
                if m.bias is not None:
                    m.bias.normal_(0.0, 0.02)
        # A wide head conv with fan-in scaling (fan-out leaves its output tiny and the logits
        # close to the bias, whatever the input).
        if head is not None:
            head.weight.normal_(0.0, (2.0 / head.in_channels) ** 0.5)
        # momentum None averages the batches, so eval-mode BN roughly normalises and activations
        # do not die out through the depth; the jitter keeps them from being exactly the batches'.
        bns = [m for m in model.modules() if isinstance(m, torch.nn.BatchNorm2d)]
        for m in bns:
            m.momentum = None
        model.train()
        for _ in range(6):
            model(torch.randn(32, channels, size, size) * 1.5 + 0.3)
        for m in bns:
            m.momentum = 0.1
            m.running_mean.add_(torch.randn_like(m.running_mean) * 0.05 * m.running_var.sqrt())
            m.running_var.mul_(torch.empty_like(m.running_var).uniform_(0.8, 1.25))
    model.eval()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..", "tests", "classify",
                                                  "data", "pytorch"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.set_num_threads(1)
    torch.manual_seed(20261216)

    width, channels, classes, size = 0.32, 1, 10, 32
    model = MicroBotNet(width, channels, classes)
    make_nontrivial(model, channels, size, head=model.features[13])
    for m in model.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            assert int(m.num_batches_tracked) == 6
            assert not torch.allclose(m.running_var, torch.ones_like(m.running_var))

    # Four fixed inputs in the units mite feeds the network (after (pixel/255 - mean) / std):
    # random noise, a smooth pattern, a padded "garment" blob, and noise as in the statistics batches.
    g = torch.Generator().manual_seed(7)
    inputs = torch.empty(4, channels, size, size)
    inputs[0] = torch.randn(channels, size, size, generator=g)
    yy, xx = torch.meshgrid(torch.arange(size, dtype=torch.float32), torch.arange(size, dtype=torch.float32),
                            indexing="ij")
    inputs[1, 0] = torch.sin(xx / 3.0) * torch.cos(yy / 5.0) * 2.0
    blob = torch.full((size, size), -0.8102)  # black background: (0 - 0.2860) / 0.3530
    blob[6:26, 9:23] = torch.rand(20, 14, generator=g) * 2.8 - 0.8
    inputs[2, 0] = blob
    inputs[3] = torch.randn(channels, size, size, generator=g) * 1.5 + 0.3

    with torch.no_grad():
        logits = model(inputs)
        reference = model.double()(inputs.double())  # float64: PyTorch's own float32 error
        model.float()
    f32_error = float((logits.double() - reference).abs().max())

    # Saved as the authors' training code saves a checkpoint (DataParallel keys, "net"/"acc"/
    # "epoch"), then converted by the shipped converter: the fixture is what a user gets.
    spec = {"family": "microbotnet", "width": width, "input_channels": channels, "input_size": size,
            "classes": classes, "dropout": 0.2}
    preprocess = {"pad_to": size, "mean": 0.2860, "std": 0.3530}
    stem = os.path.join(args.out, "microbotnet_x032_1ch")
    with tempfile.TemporaryDirectory() as tmp:
        pth = os.path.join(tmp, "checkpoint.pth")
        torch.save({"net": {"module." + k: v for k, v in model.state_dict().items()}, "acc": 12.5, "epoch": 0}, pth)
        convert(torch.load(pth, map_location="cpu"), stem + ".safetensors", spec, preprocess, 28)

    fixture = {
        "producer": "scripts/pytorch/export_fixture.py",
        "torch_version": torch.__version__,
        "model": spec,
        "weights": "microbotnet_x032_1ch.safetensors",
        "parameters": parameter_count(model),
        "input_shape": list(inputs.shape),
        "inputs": f32_list(inputs),
        "logits_shape": list(logits.shape),
        "logits": f32_list(logits),
        "logits_float64": [float(v) for v in reference.reshape(-1)],
        "pytorch_float32_vs_float64_max_abs": f32_error,
        "argmax": [int(i) for i in logits.argmax(1)],
    }
    with open(stem + ".json", "w") as f:
        json.dump(fixture, f, separators=(",", ":"))
        f.write("\n")

    shapes = []
    for w, c in [(0.1, 3), (0.25, 3), (0.32, 3), (0.32, 1), (1.0, 3), (1.5, 2)]:
        m = MicroBotNet(w, c, classes)
        shapes.append({"width": w, "input_channels": c, "classes": classes, "parameters": parameter_count(m),
                       "state": [[k, list(v.shape), DTYPES[v.dtype][0]] for k, v in m.state_dict().items()]})
    with open(os.path.join(args.out, "state_dicts.json"), "w") as f:
        json.dump({"producer": "scripts/pytorch/microbotnet.py via export_fixture.py",
                   "torch_version": torch.__version__, "models": shapes}, f, separators=(",", ":"))
        f.write("\n")
    print("logits", logits)
    print("argmax", fixture["argmax"], "float32 vs float64 max abs", f32_error)


if __name__ == "__main__":
    main()
