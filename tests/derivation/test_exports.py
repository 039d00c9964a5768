"""Each paper's one declaration of its exports (derivation/<paper>/exports.py) against every backend: the C
library (its interface and its header), the CasADi files and their README, and the Python checks, which
must refuse exactly what the C refuses at the boundaries of every domain."""
from __future__ import annotations

import math
import re

import casadi as ca
import numpy as np
import pytest
import sympy as sp

import random

import test_c_backend
import test_c_flight
import test_c_schenato2003
from c_library import GENERATED, header_prototypes, header_structs, shared_precisions, status_codes
from flapsym.codegen.backends import c as c_backend
from flapsym.codegen.backends import casadi as casadi_backend
from flapsym.codegen.backends.c import doman2009 as c_doman2009
from flapsym.codegen.backends.c import schenato2003 as c_schenato2003
from conftest import require_tool
from flapsym.derivation import exports as ex
from flapsym.runtime import models, validation
from flapsym.derivation.doman2009 import exports as doman2009
from flapsym.derivation.schenato2003 import exports as schenato2003

DECLARED = {"doman2009": doman2009.exports(), "schenato2003": schenato2003.exports()}
C_INTERFACES = {"doman2009": c_doman2009.interface, "schenato2003": c_schenato2003.interface}
# an admissible value of every input of every function, as the C tests call them
VALID = {"doman2009": test_c_backend.valid_inputs(), "schenato2003": test_c_schenato2003.valid_inputs()}
for _paper, _valid in VALID.items():  # the flight dynamics, as tests/codegen/backends/c/test_c_flight.py calls them
    for _f in ("flight_dynamics", "averaged_flight_dynamics", "hover_linearisation"):
        _export = (doman2009 if _paper == "doman2009" else schenato2003).exports().function(_f)
        _valid[_f] = test_c_flight._call_inputs(_export, test_c_flight._point(
            _paper, random.Random("valid"), False, _f == "flight_dynamics"))
CASADI = GENERATED.parent / "casadi"
PAPERS = sorted(DECLARED)


def prose(path) -> str:
    """A generated comment or README as one line of words (line breaks and comment stars removed)."""
    return re.sub(r"\s*\n\s*\*?\s*", " ", path.read_text())


def test_every_paper_of_every_backend_is_declared():
    """Every registered model is declared, and the C backend builds an interface of each (its own and
    its units)."""
    assert models.names() == PAPERS
    assert sorted({i.paper for i in c_backend.interfaces()}) == PAPERS


def test_a_declaration_without_a_builder_for_an_output_fails_loudly():
    bad = ex.Output("x", lambda: sp.Matrix([1, 2]), "two values declared as one", (ex.Component("x", "1"),))
    with pytest.raises(ValueError, match="declared"):
        bad.values()


# ------------------------------------------------------------------------------------------------ C

UNITS = {"doman2009": c_doman2009.unit_interfaces, "schenato2003": c_schenato2003.unit_interfaces}


def header_stem(paper: str, f: ex.Export) -> str:
    """The header declaring f: the paper's own, or its unit's (doman2009_flight.h)."""
    return f"{paper}_{f.unit}" if f.unit else paper


@pytest.mark.parametrize("paper", PAPERS)
def test_c_interface_is_the_declaration(paper):
    declared = DECLARED[paper]
    interfaces = [C_INTERFACES[paper](), *UNITS[paper]()]
    functions = [fn for iface in interfaces for fn in iface.functions]
    assert [f.name for f in functions] == [f.name for f in declared.functions]
    assert [i.stem for i in interfaces for _ in i.functions] == [header_stem(paper, f) for f in declared.functions]
    for fn, f in zip(functions, declared.functions):
        assert fn.summary == f.summary and fn.equations == f.equations
        assert [a.name for a in fn.args] == [i.name for i in f.inputs]
        for arg, inp in zip(fn.args, f.inputs):
            got = arg.struct.fields if inp.kind == "record" else (
                (arg.quantity,) if inp.kind == "scalar" else arg.elements)
            assert got == inp.quantities  # the same symbols, units, meanings and domains
        assert [(o.name, o.size, o.unit, o.summary) for o in fn.outputs] == \
            [(o.name, o.size, o.unit, o.summary) for o in f.outputs]


@pytest.mark.parametrize("paper", PAPERS)
def test_c_header_prototypes_units_and_domains_follow_the_declaration(paper):
    declared = DECLARED[paper]
    stems = sorted({header_stem(paper, f) for f in declared.functions})
    headers = {stem: GENERATED / "include" / "flapsym" / f"{stem}.h" for stem in stems}
    structs = {k: v for h in headers.values() for k, v in header_structs(h).items()}
    for stem, header in headers.items():
        assert list(header_prototypes(header)) == [f"flapsym_{paper}_{f.name}" for f in declared.functions
                                                   if header_stem(paper, f) == stem]
    for rec in declared.records:
        assert structs[f"flapsym_{paper}_{rec.name}"] == [q.name for q in rec.fields]
    for f in declared.functions:
        header = headers[header_stem(paper, f)]
        # a unit's header documents its functions; its structs' fields are documented where they are defined
        protos, text = header_prototypes(header), " ".join(prose(h) for h in headers.values())
        params = protos[f"flapsym_{paper}_{f.name}"].params
        assert [name for _, name, _ in params] == [i.name for i in f.inputs] + [o.name for o in f.outputs]
        for (ctype, _, size), inp in zip(params, f.inputs):
            if inp.kind == "vector":
                assert size == len(inp.quantities)
            elif inp.kind == "record":
                assert ctype == f"flapsym_{paper}_{inp.record.name}*"
            else:
                assert ctype == "flapsym_real"
        for (ctype, _, size), out in zip(params[len(f.inputs):], f.outputs):
            assert size == (out.size if out.kind == "array" else None)
            assert f"{out.name}" in text and out.unit in text
        for inp in f.inputs:
            for q in inp.quantities:
                assert f"{q.name} [{q.unit}]" in text, q.name
                assert q.domain.text(q.name) in text, q.name


# ------------------------------------------------------------------------------------------- CasADi

@pytest.mark.parametrize("paper", PAPERS)
def test_casadi_files_and_readme_follow_the_declaration(paper):
    readme = prose(CASADI / "README.md")
    for f in DECLARED[paper].functions:
        fn = ca.Function.load(str(CASADI / f"{paper}_{f.name}.casadi"))
        assert fn.name_in() == [i.name for i in f.inputs]
        assert fn.name_out() == [o.name for o in f.outputs]
        assert [fn.size_in(k) for k in range(fn.n_in())] == [(len(i.quantities), 1) for i in f.inputs]
        assert [fn.size_out(k) for k in range(fn.n_out())] == [o.shape for o in f.outputs]
        section = readme.split(f"### `{paper}_{f.name}`")[1].split("### `")[0]
        for inp in f.inputs:
            for q in inp.quantities:
                assert f"{q.name} [{q.unit}]" in section, (f.name, q.name)
                if q.domain.text(q.name) != "finite":
                    assert q.domain.text(q.name) in section, (f.name, q.name)
        for out in f.outputs:
            assert all(f"{c.name} [{c.unit}]" in section for c in out.rows + out.cols), (f.name, out.name)
    assert sorted(p.name for p in CASADI.glob(f"{paper}_*.casadi")) == \
        sorted(f"{paper}_{f.name}.casadi" for f in DECLARED[paper].functions)


# ----------------------------------------------------------------------- Python checks against the C

@pytest.fixture(scope="module")
def c_libraries(request, tmp_path_factory):
    """Each paper's double-precision library and its flight unit's (one build, each header's functions)."""
    require_tool("cmake", "cmake")
    require_tool("gcc", "gcc")
    return {name: shared_precisions(request, tmp_path_factory, name)[False]
            for paper in PAPERS for name in (paper, f"{paper}_flight")}


def _python_values(f: ex.Export, inputs: dict) -> dict:
    """C-style inputs (dicts for structs) as the Python check takes them (arrays in field order)."""
    return {i.name: [inputs[i.name][q.name] for q in i.quantities] if i.kind == "record" else inputs[i.name]
            for i in f.inputs}


def _with(inputs: dict, inp: ex.Input, k: int, value: float) -> dict:
    new = {name: (dict(v) if isinstance(v, dict) else list(v) if isinstance(v, list) else v)
           for name, v in inputs.items()}
    if inp.kind == "record":
        new[inp.name][inp.quantities[k].name] = value
    elif inp.kind == "vector":
        new[inp.name][k] = value
    else:
        new[inp.name] = value
    return new


def _env(f: ex.Export, inputs: dict) -> dict:
    values = _python_values(f, inputs)
    return {q.symbol: (values[i.name][k] if i.kind != "scalar" else values[i.name])
            for i in f.inputs for k, q in enumerate(i.quantities)}


def boundary_cases(f: ex.Export, inputs: dict):
    """(what, inputs) for every quantity of every input: NaN and the infinities, and each domain bound
    (evaluated at the other inputs' values), the next doubles either side of it."""
    env = _env(f, inputs)
    for inp in f.inputs:
        for k, q in enumerate(inp.quantities):
            for v in (math.nan, math.inf, -math.inf):
                yield f"{inp.name}.{q.name} = {v}", _with(inputs, inp, k, v)
            for bound in (q.domain.lo, q.domain.hi):
                if bound is None:
                    continue
                b = float(sp.sympify(bound).xreplace(env))
                for v in (b, math.nextafter(b, -math.inf), math.nextafter(b, math.inf)):
                    yield f"{inp.name}.{q.name} = {v!r} (bound {bound})", _with(inputs, inp, k, v)


@pytest.mark.parametrize("paper", PAPERS)
def test_python_checks_refuse_exactly_what_the_c_refuses(c_libraries, paper):
    """The C's input checks (FLAPSYM_ERR_NONFINITE, FLAPSYM_ERR_DOMAIN) against the Python ones; an input
    both accept may still give a result the C refuses (an overflow, a singular matrix), a check of results."""
    codes = status_codes()
    ok, input_errors = codes["FLAPSYM_OK"], {codes["FLAPSYM_ERR_NONFINITE"], codes["FLAPSYM_ERR_DOMAIN"]}
    result_errors = {ok, codes["FLAPSYM_ERR_RANGE"], codes["FLAPSYM_ERR_SINGULAR"]}
    checked = 0
    for f in DECLARED[paper].functions:
        lib = c_libraries[header_stem(paper, f)]
        table = ex.domain_table(f)
        valid = VALID[paper][f.name]
        assert lib.call(f"flapsym_{paper}_{f.name}", valid)[0] == ok
        assert not validation.refused(table, _python_values(f, valid))[0].any()
        for what, inputs in boundary_cases(f, valid):
            status = lib.call(f"flapsym_{paper}_{f.name}", inputs)[0]
            c_refuses = status in input_errors
            py_refuses = bool(validation.refused(table, _python_values(f, inputs))[0].any())
            assert c_refuses == py_refuses, f"{f.name}: {what}: C refuses {c_refuses}, Python {py_refuses}"
            assert c_refuses or status in result_errors
            if py_refuses:
                with pytest.raises(ValueError, match=f.name):
                    validation.check(f.name, table, _python_values(f, inputs))
            checked += 1
    assert checked > 100


def test_python_checks_broadcast_and_name_the_bad_point():
    f = DECLARED["doman2009"].function("average_wrench")
    valid = VALID["doman2009"]["average_wrench"]
    p = np.array([valid["p"][q.name] for q in doman2009.PARAMS.fields])
    u = np.tile(valid["u"], (5, 1))
    u[3, 1] = 0.6 * u[3, 0]  # delta_L beyond omega_L / 2 at point 3
    bad, _ = validation.refused(ex.domain_table(f), {"p": p, "u": u})
    assert bad.tolist() == [False, False, False, True, False]
    with pytest.raises(ValueError, match=r"u\.delta_L = 420\.0 at point \(3,\) is outside its domain; allowed: "
                                         r"-omega_L/2 < delta_L < omega_L/2 \(the split cycle .*\), finite \[rad/s\]"):
        validation.check("average_wrench", ex.domain_table(f), {"p": p, "u": u})
