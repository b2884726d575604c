"""Writes tests/classify/data/pytorch/reference/: the paper's baselines (and MicroBotNet at the
paper's CIFAR shape) in their reference layouts, for tests/classify/reference_layout_test.cpp.

    /usr/bin/python3 scripts/pytorch/export_reference_fixtures.py [--out tests/classify/data/pytorch/reference]

Files:
  state_dicts.json          every state_dict key, shape and dtype, and the parameter count, of
                            each family's reference module (microbotnet.py, reference_models.py)
                            at the paper's widths: mite's own files must hold exactly these keys
  <model>.safetensors       small networks with non-trivial weights and BN statistics, saved as
                            the authors' code saves a checkpoint (DataParallel `module.` keys in
                            {"net", "acc", "epoch"}) and converted by convert_authors_checkpoint.py;
                            mobilenetv3_small_x010 without num_batches_tracked (as many exported
                            state dicts), its first block has no expansion conv (the SE order)
  <model>.json              two fixed 3x32x32 inputs and PyTorch's eval-mode logits and argmax

Needs torch and numpy (Debian 12: python3-torch 1.13.1). CPU, one thread, fixed seeds.
"""
import argparse
import json
import os
import sys
import tempfile

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convert_authors_checkpoint import convert  # noqa: E402
from export_fixture import f32_list, make_nontrivial  # noqa: E402
from microbotnet import parameter_count  # noqa: E402
from reference_models import build  # noqa: E402
from safetensors_io import DTYPES  # noqa: E402

KEY_SETS = [("microbotnet", 0.32), ("microbotnet", 0.10), ("mobilenetv3-small", 0.25), ("mobilenetv3-small", 1.0),
            ("mobilenet-v1", 0.25), ("mobilenet-v1", 1.0), ("fd-mobilenet", 0.25), ("fd-mobilenet", 1.0),
            ("squeezenet", 1.0)]
# name, family, width, keep num_batches_tracked
NETWORKS = [("mobilenetv3_small_x010", "mobilenetv3-small", 0.10, False),
            ("mobilenet_v1_x0125", "mobilenet-v1", 0.125, True),
            ("fd_mobilenet_x0125", "fd-mobilenet", 0.125, True)]


def spec_of(family, width):
    return {"family": family, "width": width, "input_channels": 3, "input_size": 32, "classes": 10, "dropout": -1.0}


def write_network(out, name, family, width, keep_counters, seed):
    torch.manual_seed(seed)
    spec = spec_of(family, width)
    model = build(spec)
    head = model.features[-2] if family.startswith(("microbotnet", "mobilenetv3")) else None
    make_nontrivial(model, 3, 32, head=head)
    g = torch.Generator().manual_seed(seed + 1)
    inputs = torch.randn(2, 3, 32, 32, generator=g)
    with torch.no_grad():
        logits = model(inputs)
    state = {k: v for k, v in model.state_dict().items() if keep_counters or not k.endswith("num_batches_tracked")}
    with tempfile.TemporaryDirectory() as tmp:
        pth = os.path.join(tmp, "checkpoint.pth")
        torch.save({"net": {"module." + k: v for k, v in state.items()}, "acc": 10.0, "epoch": 0}, pth)
        convert(torch.load(pth, map_location="cpu"), os.path.join(out, name + ".safetensors"), spec,
                {"pad_to": 32, "mean": 0.0, "std": 1.0})
    with open(os.path.join(out, name + ".json"), "w") as f:
        json.dump({"producer": "scripts/pytorch/export_reference_fixtures.py", "torch_version": torch.__version__,
                   "model": spec, "weights": name + ".safetensors", "input_shape": list(inputs.shape),
                   "inputs": f32_list(inputs), "logits_shape": list(logits.shape), "logits": f32_list(logits),
                   "argmax": [int(i) for i in logits.argmax(1)]}, f, separators=(",", ":"))
        f.write("\n")
    print(name, "argmax", [int(i) for i in logits.argmax(1)], "logit spread", float(logits.std()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..", "tests", "classify",
                                                  "data", "pytorch", "reference"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.set_num_threads(1)
    models = []
    for family, width in KEY_SETS:
        m = build(spec_of(family, width))
        models.append({"model": spec_of(family, width), "parameters": parameter_count(m),
                       "state": [[k, list(v.shape), DTYPES[v.dtype][0]] for k, v in m.state_dict().items()]})
    with open(os.path.join(args.out, "state_dicts.json"), "w") as f:
        json.dump({"producer": "scripts/pytorch/export_reference_fixtures.py", "torch_version": torch.__version__,
                   "models": models}, f, separators=(",", ":"))
        f.write("\n")
    for i, (name, family, width, keep) in enumerate(NETWORKS):
        write_network(args.out, name, family, width, keep, 20261221 + 10 * i)


if __name__ == "__main__":
    main()
