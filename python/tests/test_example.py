"""python/examples/plot_potential.py (docs/python.md's example) runs and its error is the lattice kernel's."""
import os
import re
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "plot_potential.py"


def test_example_writes_the_plot(tmp_path):
    out = tmp_path / "potential.png"
    run = subprocess.run([sys.executable, str(EXAMPLE), "--n", "96", "--output", str(out)], check=True,
                         capture_output=True, text=True, env=os.environ)
    assert out.stat().st_size > 10000
    error = float(re.search(r"max relative error (\S+)", run.stdout).group(1))
    assert error < 2e-3  # 1.05e-3 measured at 96^2 (6.3e-5 at 256^2)
