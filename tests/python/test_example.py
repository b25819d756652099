"""examples/python_workflow.py runs on the shared real logs: the BMI270's
slopes near the published ones, the noise table, the figure when
matplotlib is importable."""
import importlib.util
import os
import pathlib
import re
import subprocess
import sys

import pytest

from conftest import SHARED

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python_workflow.py"


def test_the_python_example_runs_on_the_real_logs(tmp_path):
    if not (SHARED / "data" / "real" / "bmi270" / "bmi270_cold_hot.csv").exists():
        pytest.skip("no shared real logs")
    p = subprocess.run([sys.executable, str(EXAMPLE), "--data", str(SHARED / "data" / "real"), "--out", str(tmp_path)],
                       capture_output=True, text=True, env=dict(os.environ), timeout=300)
    assert p.returncode == 0, p.stderr
    # The author's published first-order slopes (°/s/°C): X 0.019127, Y 0.012860, Z −0.001489.
    slopes = {m[0]: float(m[1]) for m in re.findall(r"^(g[xyz]_dps)\s+(-?[0-9.]+)", p.stdout, re.M)}
    assert slopes["gx_dps"] == pytest.approx(0.019127, abs=2e-4)
    assert slopes["gy_dps"] == pytest.approx(0.012860, abs=2e-4)
    assert slopes["gz_dps"] == pytest.approx(-0.001489, abs=2e-4)
    assert re.search(r"^gx_dps: N = [0-9.]+ deg/sqrt\(h\)", p.stdout, re.M)
    figure = tmp_path / "resotherm_python_workflow.png"
    assert figure.exists() == (importlib.util.find_spec("matplotlib") is not None)
