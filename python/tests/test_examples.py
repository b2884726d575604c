"""Every example in python/examples runs, in a short form."""
import os
import pathlib
import subprocess
import sys

from PIL import Image

from conftest import golden_hash

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def run_example(name, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_sweep_plot(tmp_path):
    out = run_example("sweep_plot.py", "--out", tmp_path, "--jobs", "2", "--duration", "2", "--seeds", "1")
    assert "from 8 runs" in out and "offload  loss 0.3" in out and "adaptive loss 0.0" in out
    assert Image.open(tmp_path / "energy_vs_loss.png").size == (1000, 400)


def test_contact_sheet(tmp_path):
    out = run_example("contact_sheet.py", "--every", "1.5", "--out", tmp_path / "sheet.png")
    assert "23 frames" in out and golden_hash("explore") in out  # the mission ends at home at 33.7 s
    assert Image.open(tmp_path / "sheet.png").size[0] == 880


def test_torch_policy():
    out = run_example("torch_policy.py", "--iterations", "2", "--population", "4", "--duration", "2")
    assert "128 fp32 MACs per call" in out and "iteration 1: best mean distance" in out
    final = out.strip().splitlines()[-1]
    assert final.startswith("final mean policy: distance") and "policy compute 2." in final  # 20 calls x 128 MACs, charged
