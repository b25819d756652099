"""The type stubs (.pyi) cover the package: every public name of the
compiled module and of resotherm.allantools has a stub, with the
parameters the function takes; py.typed ships beside them."""
import ast
import inspect
import pathlib

import resotherm
import resotherm.allantools as at
from resotherm import _resotherm

PKG = pathlib.Path(resotherm.__file__).parent


def stub_names(name):
    tree = ast.parse((PKG / name).read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
    return out


def parameters(node):
    return [a.arg for a in node.args.args + node.args.kwonlyargs]


def test_py_typed_is_shipped():
    assert (PKG / "py.typed").exists()


def test_every_compiled_name_has_a_stub():
    stubs = stub_names("_resotherm.pyi")
    public = {n for n in dir(_resotherm) if not n.startswith("__")}
    assert public <= set(stubs), public - set(stubs)


def test_compiled_functions_stubs_take_their_arguments():
    stubs = stub_names("_resotherm.pyi")
    for name in ("allan_at", "gradev_at", "deviation_analysis", "stability", "noise", "read_log", "_column_data"):
        doc = getattr(_resotherm, name).__doc__.splitlines()[0]  # pybind11: name(arg: type, ...) -> ...
        args = [a.split(":")[0].strip() for a in doc[doc.index("(") + 1:doc.rindex(") ->")].split(", ")]
        assert parameters(stubs[name]) == args, name


def test_every_allantools_function_has_a_stub_with_its_signature():
    stubs = stub_names("allantools.pyi")
    for name in at.__all__:
        assert name in stubs, name
        assert parameters(stubs[name]) == list(inspect.signature(getattr(at, name)).parameters), name
