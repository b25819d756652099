"""allantools with resotherm.allantools in its place: the package of
ALLANTOOLS_SOURCE (a checkout of allantools) loaded under its own name, then
every function resotherm.allantools provides put over allantools' own, in
the package and in its allantools.allantools module (which Dataset and the
other helpers call). test_allantools_suite.py runs allantools' test suite
against this."""
import importlib.util
import os
import sys

_source = os.path.join(os.environ["ALLANTOOLS_SOURCE"], "allantools")
_spec = importlib.util.spec_from_file_location("allantools", os.path.join(_source, "__init__.py"),
                                               submodule_search_locations=[_source])
_real = importlib.util.module_from_spec(_spec)
sys.modules["allantools"] = _real  # (import returns this module, not the shim)
_spec.loader.exec_module(_real)

import resotherm.allantools as _drop_in  # noqa: E402

for _name in _drop_in.__all__:
    if _name == "available":
        continue
    setattr(_real, _name, getattr(_drop_in, _name))
    setattr(_real.allantools, _name, getattr(_drop_in, _name))
