"""The package as a notebook meets it: its doctest, docstrings, signatures and type stubs."""

import doctest
import inspect
from pathlib import Path

import bicycle_kane as bk


def test_module_doctest():
    result = doctest.testmod(bk)
    assert result.attempted > 0 and result.failed == 0


def test_everything_public_has_a_docstring_and_a_signature():
    for name in bk.__all__:
        obj = getattr(bk, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 40, name
            if not isinstance(obj, type) or obj is bk.System:
                inspect.signature(obj)
    for name, member in vars(bk.System).items():
        if not name.startswith("_"):
            assert member.__doc__, name
    assert str(inspect.signature(bk.System)) == "(model='whipple', params=None, set=None, nominal=None)"
    assert "speed, t_end, init=None, outputs=101" in str(inspect.signature(bk.System.simulate))


def test_type_stubs_are_shipped():
    package = Path(bk.__file__).parent
    assert (package / "py.typed").exists()
    stub = (package / "_native.pyi").read_text()
    for name in bk.__all__:
        if name != "__version__":
            assert f"{name}" in stub, name
    for name, member in vars(bk.System).items():
        if not name.startswith("_"):
            assert f"def {name}(" in stub, name
