"""wrenfold's C++ of the benchmark's SymPy expressions (a peer of benchmarks/c_backend.py, see peers.py).

The expressions go through wrenfold.sympy_conversion.from_sympy, which has no Bessel function and no
Mod: each besselj(1, x) and Mod(a, b) is first replaced by a placeholder symbol, and after the conversion
the placeholder is substituted by its value in wrenfold's own terms (J1 by the series the C uses,
peers.j1_horner; Mod(a, b) as a - b floor(a / b)). The inputs' symbols are then substituted by the
function's arguments. wrenfold transpiles each function under each of its SETTINGS (its CSE, its
factorisation, conditionals as if/else) and CppGenerator(CppMatrixTypeBehavior.Eigen) emits it, with the argument and output
formatting overridden (ArrayCppGenerator) so that the function reads and writes plain arrays: no Eigen
matrix is built or copied on either side of the call.
"""
from __future__ import annotations

import sympy as sp
import wrenfold
from wrenfold import code_generation as cg
from wrenfold import sym, type_info
from wrenfold.sympy_conversion import Conversions, from_sympy

import peers


def version() -> str:
    from importlib.metadata import version as v

    return getattr(wrenfold, "__version__", None) or v("wrenfold")


# wrenfold's optimisation options (OptimizationParams), each measured: none is fastest for every function
# here (factorisation passes help the allocation, n-ary operations schenato2003's Jacobian).
SETTINGS = {"default": "3 factorisation passes and binary operations, its defaults",
            "f6": "6 factorisation passes",
            "nary": "n-ary additions and multiplications kept, `binarize_operations` off"}


def optimization(setting: str) -> cg.OptimizationParams:
    params = cg.OptimizationParams()
    if setting == "f6":
        params.factorization_passes = 6
    elif setting == "nary":
        params.binarize_operations = False
    return params


def function(paper: str, name: str, setting: str) -> str:
    """The C++ name of the generated function (in namespace wf_<paper>)."""
    return f"{paper}_{name}_{setting}"


class ArrayCppGenerator(cg.CppGenerator):
    """wrenfold's Eigen C++ generator, reading each matrix argument and writing each matrix output as a plain
    array (p[i] for p(i, 0)) instead of an Eigen::Matrix."""

    def __init__(self):
        super().__init__(cg.CppMatrixTypeBehavior.Eigen)

    def format_function_signature(self, sig) -> str:
        params = []
        for a in sig.arguments:
            matrix = isinstance(a.type, type_info.MatrixType)
            if a.is_input:
                params.append(f"const Scalar *const {a.name}" if matrix else f"const Scalar {a.name}")
            else:
                params.append(f"Scalar *const {a.name}")
        return f"template <typename Scalar>\ninline void {sig.name}({', '.join(params)})"

    def format_get_matrix_element(self, element) -> str:
        arg = element.arg.argument
        return f"{arg.name}[{element.row * arg.type.cols + element.col}]"

    def format_assign_output_matrix(self, element) -> str:
        arg = element.arg
        return "\n".join(f"{arg.name}[{i}] = {self.format(v)};" for i, v in enumerate(element.value.args))


def _specials(outputs) -> list[sp.Basic]:
    """The besselj and Mod nodes of the outputs, each after those inside its arguments."""
    seen: dict[sp.Basic, None] = {}
    for e in outputs:
        for node in sp.postorder_traversal(e):
            if isinstance(node, (sp.besselj, sp.Mod)):
                seen.setdefault(node)
    return list(seen)


def translate(groups: list[list[sp.Symbol]], outputs: list[sp.Expr], inputs: list) -> sym.MatrixExpr:
    """The outputs as one wrenfold column, in terms of `inputs` (one wrenfold value per symbol of groups)."""
    placeholder = {node: sp.Symbol(f"_wf_special_{k}") for k, node in enumerate(_specials(outputs))}
    values = []  # (placeholder as wrenfold symbol, its value), innermost first
    for node, ph in placeholder.items():
        args = [from_sympy(a.xreplace(placeholder)).subs(values) if values else from_sympy(a.xreplace(placeholder))
                for a in node.args]
        if isinstance(node, sp.besselj):
            if node.args[0] != 1:
                raise NotImplementedError(f"besselj of order {node.args[0]}")
            value = peers.j1_horner(args[1])
        else:
            value = args[0] - args[1] * sym.floor(args[0] / args[1])
        values.append((Conversions.convert_symbol(ph), value))
    column = from_sympy(sp.Matrix([e.xreplace(placeholder) for e in outputs]))
    if values:
        column = column.subs(values)
    symbols = [s for g in groups for s in g]
    return column.subs([(Conversions.convert_symbol(s), v) for s, v in zip(symbols, inputs)])


def description(name: str, groups, outputs) -> cg.FunctionDescription:
    d = cg.FunctionDescription(name)
    inputs = []
    for k, g in enumerate(groups):
        if len(g) == 1:
            inputs.append(d.add_input_argument(f"i{k}", type_info.ScalarType(type_info.NumericType.Float)))
        else:
            arg = d.add_input_argument(f"i{k}", type_info.MatrixType(len(g), 1))
            inputs += [arg[j] for j in range(len(g))]
    d.add_output_argument("out", False, translate(groups, outputs, inputs))
    return d


def emit(paper: str, functions: dict) -> str:
    """One translation unit: wrenfold's function under each of SETTINGS and its extern "C" wrapper, for each
    of the paper's functions."""
    generator = ArrayCppGenerator()
    parts, wrappers = ["#include <cmath>", "#include <cstdint>", "", f"namespace wf_{paper} {{"], []
    for name, (groups, outputs) in functions.items():
        for setting in SETTINGS:
            entry = function(paper, name, setting)
            parts.append(generator.generate(cg.transpile(description(entry, groups, outputs), optimization(setting))))
            wrappers.append(peers.wrapper(f"wrenfold_{setting}", name, groups, len(outputs),
                                          lambda args, out, e=entry: f"wf_{paper}::{e}<double>({', '.join(args)}, {out});"))
    return "\n".join(parts + [f"}}  // namespace wf_{paper}\n"] + wrappers)
