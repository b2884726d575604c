#!/usr/bin/env python3
"""Writes the small seed corpora under tests/fuzz/<target>/corpus/ (committed; rerun only to
regenerate them). Scenario seeds are the example scenarios and the malformed corpus; binary
seeds are tiny valid files plus one or two refused variants each."""
import gzip
import json
import pathlib
import shutil
import struct
import zlib

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def corpus(target):
    d = HERE / target / "corpus"
    d.mkdir(parents=True, exist_ok=True)
    return d


def write(target, name, data):
    (corpus(target) / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def scenario_seeds():
    for f in sorted((ROOT / "scenarios" / "examples").glob("*.json")):
        shutil.copyfile(f, corpus("scenario") / ("example_" + f.name))
    for f in sorted((ROOT / "tests" / "scenarios" / "malformed").glob("*.json")):
        # The huge-array cases are too big to be useful seeds; a texture of /dev/zero reads 64 MiB
        # on every execution.
        if f.stat().st_size <= 4096 and f.name != "texture_dev_zero.json":
            shutil.copyfile(f, corpus("scenario") / ("malformed_" + f.name))


def override_seeds():
    seeds = {
        "mass": "/robots/0/mass_kg=0.5",
        "name": "/name=trial",
        "vector": "/robots/0/linear_velocity_m_s=[1,0,0]",
        "new_object": "/physics/gravity_m_s2=[0,0,-1.62]\n/world/ground/enabled=false",
        "array_index": "/robots/1/waypoints/1/t_s=2",
        "escape": "/robots/0/a~1b=1\n/robots/0/a~0b=2",
        "bad_escape": "/robots~2=1",
        "no_equals": "/seed",
        "not_a_pointer": "robots/0=1",
        "index_past_end": "/robots/9/mass_kg=1",
        "through_scalar": "/seed/x=1",
        "camera": "/robots/1/camera/noise/gaussian_sigma=300\n/robots/1/camera/width=0",
        "task": "/robots/0/tasks/0/placement=\"offload\"\n/robots/0/tasks/0/macs=1e30",
        "whole_document": "/=1",
        "many": "\n".join("/robots/%d/name=r%d" % (i, i) for i in range(4)),
        "duplicate_key_in_value": '/physics={"dt_s": 0.001, "dt_s": 0.002}',
        "underflow": "/duration_s=1e-400",
        "control_bytes_in_pointer": "/dur\x1b[31mation=1",
    }
    for name, text in seeds.items():
        write("override", name + ".txt", text)


def safetensors(tensors, metadata=None):
    header, data, offset = {}, b"", 0
    if metadata is not None:
        header["__metadata__"] = metadata
    for name, (dtype, shape, payload) in tensors.items():
        header[name] = {"dtype": dtype, "shape": shape, "data_offsets": [offset, offset + len(payload)]}
        data += payload
        offset += len(payload)
    text = json.dumps(header).encode()
    return struct.pack("<Q", len(text)) + text + data


def png(width, height, depth=8, colour_type=0, rows=None, ihdr_only=False):
    """A PNG: IHDR, then (unless ihdr_only) one IDAT of `rows` (filter byte + samples) and IEND."""
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0))
    if ihdr_only:
        return out
    if rows is None:
        rows = b"".join(b"\0" + bytes((x * 37 + y * 11) % 256 for x in range(width)) for y in range(height))
    return out + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


def image_header_seeds():
    write("image_header", "valid_grey_7x5.png", png(7, 5))
    write("image_header", "valid_rgb_4x3.png", png(4, 3, 8, 2, b"".join(b"\0" + bytes(range(12)) for _ in range(3))))
    write("image_header", "valid_grey16_2x2.png", png(2, 2, 16, 0, b"\0\1\2\3\4" * 2))
    write("image_header", "huge_30000x30000.png", png(30000, 30000, ihdr_only=True))
    write("image_header", "over_side_limit.png", png(513, 1, ihdr_only=True))
    write("image_header", "bad_depth_for_colour.png", png(2, 2, 16, 3, ihdr_only=True))
    write("image_header", "zero_width.png", png(0, 4, ihdr_only=True))
    write("image_header", "truncated_ihdr.png", png(8, 8, ihdr_only=True)[:20])
    write("image_header", "header_lies_about_size.png", png(7, 5)[:16] + struct.pack(">II", 9, 9) + png(7, 5)[24:])
    write("image_header", "not_png.txt", b"root:x:0:0:root:/root:/bin/bash\n")


def safetensors_seeds():
    weight = struct.pack("<6f", 1, -2, 0.5, 0, 3, 1e-3)
    step = struct.pack("<q", 7)
    write("safetensors", "valid_two_tensors.safetensors",
          safetensors({"weight": ("F32", [2, 3], weight), "step": ("I64", [], step)}, {"format": "pt"}))
    write("safetensors", "valid_empty_tensor.safetensors", safetensors({"empty": ("F32", [0, 4], b"")}))
    write("safetensors", "header_too_long.safetensors", struct.pack("<Q", 1 << 40) + b"{}")
    write("safetensors", "shape_mismatch.safetensors", safetensors({"w": ("F32", [3, 3], weight)}))
    write("safetensors", "unsupported_dtype.safetensors", safetensors({"w": ("F16", [3], b"\0" * 6)}))
    write("safetensors", "short.safetensors", b"\x02\0\0")
    dup = b'{"w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}, "w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}}'
    write("safetensors", "duplicate_tensor.safetensors", struct.pack("<Q", len(dup)) + dup + b"\0" * 4)
    meta = b'{"__metadata__": {"a": "1", "a": "2"}}'
    write("safetensors", "duplicate_metadata_key.safetensors", struct.pack("<Q", len(meta)) + meta)
    under = b'{"w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4], "x": 1e-400}}'
    write("safetensors", "header_number_underflow.safetensors", struct.pack("<Q", len(under)) + under + b"\0" * 4)


def idx(dims, values):
    return bytes([0, 0, 8, len(dims)]) + b"".join(struct.pack(">I", d) for d in dims) + bytes(values)


def idx_seeds():
    images = idx([2, 3, 3], range(18))
    write("idx", "valid_images.idx", images)
    write("idx", "valid_labels.idx", idx([4], [0, 9, 3, 1]))
    write("idx", "valid_images.idx.gz", gzip.compress(images, mtime=0))
    write("idx", "truncated.idx", idx([2, 3, 3], range(10)))
    write("idx", "huge_dims.idx", bytes([0, 0, 8, 3]) + struct.pack(">III", 0xFFFFFFFF, 0xFFFFFFFF, 0xFFFFFFFF))
    write("idx", "truncated.idx.gz", gzip.compress(images, mtime=0)[:-6])
    write("idx", "float_type.idx", bytes([0, 0, 0x0D, 1]) + struct.pack(">I", 1) + b"\0\0\0\0")


def cifar_seeds():
    record = lambda label, fill: bytes([label]) + bytes([fill]) * 3072
    write("cifar10", "valid_two_records.bin", record(3, 10) + record(9, 200))
    write("cifar10", "bad_label.bin", record(10, 0))
    write("cifar10", "truncated.bin", record(1, 5)[:2000])


def kitti_seeds():
    identity = "1 0 0 0 0 1 0 0 0 0 1 0"
    write("kitti_poses", "valid.txt", identity + "\n1 0 0 0.5 0 1 0 0 0 0 1 1.25e-3\n")
    write("kitti_poses", "blank_lines.txt", "\n" + identity + "\n\n")
    write("kitti_poses", "eleven_numbers.txt", "1 0 0 0 0 1 0 0 0 0 1\n")
    write("kitti_poses", "nan.txt", "1 0 0 nan 0 1 0 0 0 0 1 0\n")
    calib = "P0: 718.856 0 607.1928 0 0 718.856 185.2157 0 0 0 1 0\n"
    write("kitti_calib", "valid.txt", calib + "P1: 718.856 0 607.1928 -386.1448 0 718.856 185.2157 0 0 0 1 0\n"
          "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n")
    write("kitti_calib", "no_p0.txt", "P1: 1 0 0 0 0 1 0 0 0 0 1 0\n")
    write("kitti_calib", "duplicate.txt", calib + calib)
    write("kitti_calib", "zero_focal.txt", "P0: 0 0 1 0 0 1 1 0 0 0 1 0\n")
    write("kitti_calib", "no_colon.txt", "P0 1 0 0 0 0 1 0 0 0 0 1 0\n")


if __name__ == "__main__":
    scenario_seeds()
    override_seeds()
    safetensors_seeds()
    image_header_seeds()
    idx_seeds()
    cifar_seeds()
    kitti_seeds()
