"""safetensors read/write by hand (F32 and I64 only), so the scripts here need torch and numpy only."""
import json
import struct

import numpy as np
import torch

DTYPES = {torch.float32: ("F32", "<f4"), torch.int64: ("I64", "<i8")}


def write_safetensors(path, tensors, metadata):
    """8-byte little-endian header length, JSON header, raw little-endian data (in key order)."""
    header = {"__metadata__": metadata}
    blobs = []
    offset = 0
    for name, t in tensors.items():
        dtype, np_dtype = DTYPES[t.dtype]
        raw = t.detach().cpu().contiguous().numpy().astype(np_dtype).tobytes()
        header[name] = {"dtype": dtype, "shape": list(t.shape), "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    text = json.dumps(header, separators=(",", ":")).encode("utf-8")
    text += b" " * ((8 - (8 + len(text)) % 8) % 8)  # data 8-byte aligned, as the reference writer
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for raw in blobs:
            f.write(raw)


def read_safetensors(path):
    """Returns (state dict of tensors, metadata dict)."""
    raw = open(path, "rb").read()
    n = struct.unpack("<Q", raw[:8])[0]
    header = json.loads(raw[8:8 + n])
    meta = header.pop("__metadata__", {})
    out = {}
    for name, v in header.items():
        a, b = v["data_offsets"]
        dt = {"F32": "<f4", "I64": "<i8"}[v["dtype"]]
        out[name] = torch.from_numpy(np.frombuffer(raw[8 + n + a:8 + n + b], dtype=dt).reshape(v["shape"]).copy())
    return out, meta


def with_last_bn_names(state, model_keys):
    """Files mite wrote before it adopted the authors' names lack `.lastBN` in a MicroBotNet
    residual block's projection BN: renames such keys where the model expects `lastBN`."""
    out = dict(state)
    for key in model_keys:
        if ".lastBN." in key and key not in out:
            legacy = key.replace(".lastBN.", ".")
            if legacy in out:
                out[key] = out.pop(legacy)
    return out
