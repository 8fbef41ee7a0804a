"""cbostm/_cbostm.pyi (for editors and type checkers) says what the compiled module has: the same
names, methods and parameters, in order, as the module's own signatures."""
import ast
import re
from pathlib import Path

import cbostm
from cbostm import _cbostm

STUB = Path(cbostm.__file__).with_name("_cbostm.pyi")


def stub_signatures():
    """name or Class.name -> the parameter names the stub gives (None for properties)."""
    out = {}
    tree = ast.parse(STUB.read_text())

    def params(f):
        a = f.args
        return [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs if p.arg != "self"]

    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out[node.name] = params(node)
        elif isinstance(node, ast.ClassDef):
            out[node.name] = "class"
            for f in node.body:
                if isinstance(f, ast.FunctionDef):
                    prop = any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list)
                    out[f"{node.name}.{f.name}"] = None if prop else params(f)
    return out


def module_signatures():
    """The same from the module: pybind11 writes each signature as the first line of __doc__."""
    def params(fn):
        first = fn.__doc__.splitlines()[0]
        inside = first[first.index("(") + 1:first.rindex(")")]
        parts = [p.strip() for p in re.split(r",(?![^\[]*\])", inside)]
        names = [re.match(r"(\w+)", p).group(1) for p in parts if p and p != "*"]
        return [n for n in names if n != "self"]

    out = {}
    for name in dir(_cbostm):
        if name.startswith("_"):
            continue
        value = getattr(_cbostm, name)
        if isinstance(value, type) and issubclass(value, BaseException):
            out[name] = "class"
        elif isinstance(value, type):
            out[name] = "class"
            for member, attr in vars(value).items():
                if isinstance(attr, property):
                    out[f"{name}.{member}"] = None
                elif member == "__init__" and not (attr.__doc__ or "").startswith("__init__("):
                    continue  # no constructor: Site comes from load_site
                elif callable(attr) and (not member.startswith("_") or member == "__init__"):
                    out[f"{name}.{member}"] = params(attr)
        elif callable(value):
            out[name] = params(value)
    return out


def test_stubs_match_the_module():
    stub, module = stub_signatures(), module_signatures()
    assert set(stub) == set(module)
    for name, params in module.items():
        assert stub[name] == params, name
