"""allantools' own test suite (RESOTHERM_SHARED_DIR/ref/allantools/tests)
run twice, with allantools and with resotherm.allantools in its place
(allantools_shim/): every test that passes with allantools passes with the
drop-in. Skipped, saying why, without the allantools sources or scipy
(which allantools needs). Tests marked slow are left out of both runs, and
so are the ones that need matplotlib where it is missing (they fail or are
not collected in both)."""
import os
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

SHARED = pathlib.Path(os.environ.get("RESOTHERM_SHARED_DIR", "/work/shared"))
SOURCE = SHARED / "ref" / "allantools"
SHIM = pathlib.Path(__file__).parent / "allantools_shim"


def passed_tests(tmp_path, name, python_path):
    """The ids of allantools' tests that pass with `python_path` first."""
    report = tmp_path / f"{name}.xml"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([*python_path, os.environ.get("PYTHONPATH", "")]),
               PYTHONDONTWRITEBYTECODE="1", ALLANTOOLS_SOURCE=str(SOURCE), MPLBACKEND="Agg")
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "not slow",
                          "--continue-on-collection-errors", f"--rootdir={tmp_path}", f"--junitxml={report}",
                          str(SOURCE / "tests")],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=1800)
    assert report.exists(), run.stdout[-2000:] + run.stderr[-2000:]
    passed = set()
    for case in ET.parse(report).getroot().iter("testcase"):
        if not any(child.tag in ("failure", "error", "skipped") for child in case):
            passed.add(f"{case.get('classname')}::{case.get('name')}")
    return passed


def test_every_allantools_test_that_passes_with_allantools_passes_with_the_drop_in(tmp_path):
    if not (SOURCE / "allantools" / "__init__.py").exists() or not (SOURCE / "tests").is_dir():
        pytest.skip(f"no allantools sources at {SOURCE} (allantools/ and tests/)")
    try:
        import scipy  # noqa: F401
    except ImportError:
        pytest.skip("allantools needs scipy (Debian python3-scipy)")
    real = passed_tests(tmp_path, "allantools", [str(SOURCE)])
    drop_in = passed_tests(tmp_path, "resotherm", [str(SHIM)])
    assert len(real) > 100, f"only {len(real)} allantools tests passed with allantools itself"
    lost = sorted(real - drop_in)
    assert not lost, f"{len(lost)} of {len(real)} pass with allantools, not with resotherm.allantools:\n" + \
        "\n".join(lost)
