"""SymForce's C++ of the benchmark's SymPy expressions (a peer of benchmarks/c_backend.py, see peers.py).

The SymPy expressions are walked node by node into SymForce's symbolic API (sf.*, SymEngine here):
J1 by the series the C uses in sf terms (peers.j1_horner), Mod by sf.Mod (a - b floor(a / b)),
Piecewise by sf.Piecewise. symforce.codegen.Codegen with CppConfig emits each function (SymForce's CSE,
Eigen types: each input group of more than one value an Eigen::Matrix, the outputs one returned
Eigen::Matrix); the wrapper maps the plain arrays onto those types (Eigen::Map) around the call.
"""
from __future__ import annotations

import re
import tempfile
from pathlib import Path

import symforce

symforce.set_epsilon_to_symbol()  # before any other symforce import; no epsilon is used here
symforce.set_log_level("warning")

import sympy as sp  # noqa: E402
import symforce.symbolic as sf  # noqa: E402
from symforce import python_util  # noqa: E402
from symforce.codegen import Codegen, CppConfig  # noqa: E402
from symforce.codegen.codegen_config import RenderTemplateConfig  # noqa: E402
from symforce.values import Values  # noqa: E402

import peers  # noqa: E402

_UNARY = {sp.sin: sf.sin, sp.cos: sf.cos, sp.tan: sf.tan, sp.Abs: sf.Abs, sp.exp: sf.exp, sp.log: sf.log,
          sp.floor: sf.floor}
_RELATIONAL = {sp.StrictLessThan: lambda a, b: a < b, sp.LessThan: lambda a, b: a <= b,
               sp.StrictGreaterThan: lambda a, b: a > b, sp.GreaterThan: lambda a, b: a >= b}


def version() -> str:
    return symforce.__version__


SETTINGS = {"default": "CppConfig's defaults (its CSE)"}


def function(paper: str, name: str, setting: str = "default") -> str:
    """The C++ name of the generated function (in namespace sym): Codegen's CamelCase of <paper>_<name>."""
    return python_util.snakecase_to_camelcase(f"{paper}_{name}")


def to_symforce(e: sp.Basic, env: dict, memo: dict):
    """A SymPy expression in SymForce's symbolic API; shared subtrees are built once (memo)."""
    if e in memo:
        return memo[e]
    if e.is_Symbol:
        out = env[e]
    elif e is sp.true:
        out = True
    elif e.is_Integer:
        out = sf.Integer(int(e))
    elif e.is_Rational:
        out = sf.Rational(int(e.p), int(e.q))
    elif e is sp.pi:
        out = sf.pi
    elif e.is_Float:
        out = sf.Float(float(e))
    elif e.is_Add:
        out = sf.Add(*[to_symforce(a, env, memo) for a in e.args])
    elif e.is_Mul:
        out = sf.Mul(*[to_symforce(a, env, memo) for a in e.args])
    elif e.is_Pow:
        out = sf.Pow(to_symforce(e.base, env, memo), to_symforce(e.exp, env, memo))
    elif type(e) in _UNARY:
        out = _UNARY[type(e)](to_symforce(e.args[0], env, memo))
    elif isinstance(e, sp.besselj):
        if e.args[0] != 1:
            raise NotImplementedError(f"besselj of order {e.args[0]}")
        out = peers.j1_horner(to_symforce(e.args[1], env, memo))
    elif isinstance(e, sp.Mod):
        out = sf.Mod(to_symforce(e.args[0], env, memo), to_symforce(e.args[1], env, memo))
    elif isinstance(e, sp.Piecewise):
        out = sf.Piecewise(*[(to_symforce(a.expr, env, memo), to_symforce(a.cond, env, memo)) for a in e.args])
    elif type(e) in _RELATIONAL:
        out = _RELATIONAL[type(e)](to_symforce(e.lhs, env, memo), to_symforce(e.rhs, env, memo))
    else:
        raise NotImplementedError(f"no SymForce translation for {type(e).__name__}")
    memo[e] = out
    return out


def generate(paper: str, name: str, groups, outputs, directory: Path) -> str:
    """The generated header's text."""
    inputs, env = Values(), {}
    for k, g in enumerate(groups):
        if len(g) == 1:
            inputs[f"i{k}"] = env[g[0]] = sf.Symbol(f"i{k}")
        else:
            column = sf.Matrix(len(g), 1).symbolic(f"i{k}")
            inputs[f"i{k}"] = column
            env.update({s: column[j] for j, s in enumerate(g)})
    memo: dict = {}
    out = sf.Matrix([to_symforce(e, env, memo) for e in outputs])
    config = CppConfig(render_template_config=RenderTemplateConfig(autoformat=False))
    codegen = Codegen(inputs, Values(out=out), config, name=f"{paper}_{name}", return_key="out")
    data = codegen.generate_function(output_dir=directory, skip_directory_nesting=True)
    text = Path(data.generated_files[0]).read_text()
    if f" {function(paper, name)}(" not in text:
        raise RuntimeError(f"SymForce named the function of {paper}_{name} otherwise")
    return text


def emit(paper: str, functions: dict) -> str:
    """One translation unit: SymForce's function and an extern "C" wrapper for each of the paper's functions."""
    parts, wrappers = ["#include <Eigen/Core>", "#include <cmath>", ""], []
    with tempfile.TemporaryDirectory(prefix="flapsym-symforce-") as tmp:
        for name, (groups, outputs) in functions.items():
            text = generate(paper, name, groups, outputs, Path(tmp))
            parts.append(re.sub(r"^#(?:pragma once|include .*)$", "", text, flags=re.M))

            def call(args, out, groups=groups, n=len(outputs), entry=function(paper, name)):
                mapped = [a if len(g) == 1 else f"Eigen::Map<const Eigen::Matrix<double, {len(g)}, 1>>({a})"
                          for a, g in zip(args, groups)]
                return (f"Eigen::Map<Eigen::Matrix<double, {n}, 1>> result({out}); "
                        f"result = sym::{entry}<double>({', '.join(mapped)});")

            wrappers.append(peers.wrapper("symforce_default", name, groups, len(outputs), call))
    return "\n".join(parts + wrappers)
