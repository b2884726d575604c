"""The other direction: weights trained by `mite train` loaded into the PyTorch reference module
(strict load_state_dict) and evaluated on the Fashion-MNIST test set with mite's preprocessing
(zero-padded, centred, (pixel / 255 - mean) / std). Compare with `mite eval WEIGHTS`.

    /usr/bin/python3 scripts/pytorch/eval_mite_weights.py models/microbotnet-x032-fashion-mnist/weights.safetensors
"""
import argparse
import gzip
import json
import os
import struct
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from microbotnet import MicroBotNet  # noqa: E402
from safetensors_io import read_safetensors, with_last_bn_names  # noqa: E402


def read_idx(path):
    with gzip.open(path, "rb") if path.endswith(".gz") else open(path, "rb") as f:
        data = f.read()
    magic, = struct.unpack(">I", data[:4])
    dims = magic & 0xFF
    shape = struct.unpack(">" + "I" * dims, data[4:4 + 4 * dims])
    return np.frombuffer(data, dtype=np.uint8, offset=4 + 4 * dims).reshape(shape)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("weights")
    ap.add_argument("--dataset", default="/usr/share/datasets/fashion-mnist")
    args = ap.parse_args()
    torch.set_num_threads(1)
    state, meta = read_safetensors(args.weights)
    spec = json.loads(meta["mite.model"])
    pre = json.loads(meta["mite.preprocess"])
    assert spec["family"] == "microbotnet"
    dropout = spec["dropout"] if spec.get("dropout", -1) >= 0 else 0.2
    model = MicroBotNet(spec["width"], spec["input_channels"], spec["classes"], dropout)
    model.load_state_dict(with_last_bn_names(state, model.state_dict().keys()), strict=True)
    model.eval()
    images = read_idx(os.path.join(args.dataset, "t10k-images-idx3-ubyte.gz"))
    labels = read_idx(os.path.join(args.dataset, "t10k-labels-idx1-ubyte.gz")).astype(np.int64)
    mean, std, size = np.float32(pre["mean"]), np.float32(pre["std"]), max(pre["pad_to"], images.shape[1])
    x = np.full((len(images), 1, size, size), (np.float32(0) - mean) / std, dtype=np.float32)
    top, left = (size - images.shape[1]) // 2, (size - images.shape[2]) // 2
    x[:, 0, top:top + images.shape[1], left:left + images.shape[2]] = \
        (images.astype(np.float32) / np.float32(255) - mean) / std
    correct = 0
    with torch.no_grad():
        for s in range(0, len(x), 250):
            logits = model(torch.from_numpy(x[s:s + 250]))
            correct += int((logits.argmax(1).numpy() == labels[s:s + 250]).sum())
    print("PyTorch %s, %s: top-1 %.2f %% (%d of %d)" % (torch.__version__, args.weights, 100.0 * correct / len(x),
                                                      correct, len(x)))


if __name__ == "__main__":
    main()
