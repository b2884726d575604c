"""Turns a checkpoint saved by the paper's training code into a safetensors file mite loads.

The authors' checkpoints are `torch.save({"net": model.state_dict(), "acc": ..., "epoch": ...})`
of a model wrapped in DataParallel, so every key starts with `module.`. This strips the prefix,
loads the state strictly into the reference module of the given family (microbotnet.py /
reference_models.py: the names mite uses), and writes it in that module's key order with the
`__metadata__` mite needs (mite.model, mite.preprocess).

    /usr/bin/python3 scripts/pytorch/convert_authors_checkpoint.py fd_mobilenetv3_x0_32.pth \\
        microbotnet_x032.safetensors --family microbotnet --width 0.32

The network's input is whatever the checkpoint was trained on: by default mite's preprocessing
is the identity (mean 0, std 1), so `mite eval OUT --input X.npy` feeds X unchanged, exactly as
a PyTorch model(torch.from_numpy(X)) would. Give --mean/--std to have mite normalise instead.
A plain state_dict (no "net") and keys without `module.` are accepted too.
"""
import argparse
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reference_models import build  # noqa: E402
from safetensors_io import write_safetensors  # noqa: E402

FAMILIES = ["microbotnet", "mobilenetv3-small", "mobilenet-v1", "fd-mobilenet", "squeezenet"]


def strip_data_parallel(state):
    return {(k[len("module."):] if k.startswith("module.") else k): v for k, v in state.items()}


def convert(checkpoint, out_path, spec, preprocess, dataset_image_size=None):
    """checkpoint: what torch.load returned. Returns the metadata written."""
    state = checkpoint["net"] if isinstance(checkpoint, dict) and "net" in checkpoint else checkpoint
    state = strip_data_parallel(state)
    model = build(spec)
    missing, unexpected = model.load_state_dict(state, strict=False)
    # num_batches_tracked is optional, in PyTorch as in mite; anything else must match.
    missing = [k for k in missing if not k.endswith("num_batches_tracked")]
    if missing or unexpected:
        raise SystemExit("checkpoint does not match %s: missing %s, unexpected %s" % (spec["family"], missing,
                                                                                    unexpected))
    present = {k: v for k, v in model.state_dict().items() if k in state}
    meta = {"mite.model": json.dumps(spec), "mite.preprocess": json.dumps(preprocess),
            "mite.converted_by": "scripts/pytorch/convert_authors_checkpoint.py"}
    if dataset_image_size:
        meta["mite.dataset_image_size"] = str(dataset_image_size)
    for key in ("acc", "epoch"):
        if isinstance(checkpoint, dict) and key in checkpoint:
            meta["source." + key] = str(checkpoint[key])
    write_safetensors(out_path, present, meta)
    return meta


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("output")
    ap.add_argument("--family", choices=FAMILIES, default="microbotnet")
    ap.add_argument("--width", type=float, default=0.32, help="width multiplier (ignored by squeezenet)")
    ap.add_argument("--input-channels", type=int, default=3)
    ap.add_argument("--input-size", type=int, default=32)
    ap.add_argument("--classes", type=int, default=10)
    ap.add_argument("--dropout", type=float, default=-1.0, help="head dropout; negative: the family's default")
    ap.add_argument("--mean", type=float, default=0.0)
    ap.add_argument("--std", type=float, default=1.0)
    ap.add_argument("--dataset-image-size", type=int, default=0,
                    help="training images' size inside the padded input (mite.dataset_image_size), 0 = none")
    args = ap.parse_args()
    spec = {"family": args.family, "width": args.width, "input_channels": args.input_channels,
            "input_size": args.input_size, "classes": args.classes, "dropout": args.dropout}
    preprocess = {"pad_to": args.input_size, "mean": args.mean, "std": args.std}
    checkpoint = torch.load(args.checkpoint, map_location="cpu")
    meta = convert(checkpoint, args.output, spec, preprocess, args.dataset_image_size)
    print("wrote", args.output, json.dumps(meta))


if __name__ == "__main__":
    main()
