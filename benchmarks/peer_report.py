"""The timing of the C against its peers, as BENCHMARKS.md shows it (written by benchmarks/c_backend.py): one
table per paper, every peer's ns per call beside ours validated and unchecked and the ratios to the
fastest peer, and the targets of issue 15 over both papers, each met or missed.

A timing is c_backend.Timing: ours, unchecked (every check removed), inputs (input checks only) and
peers, the ns per call of every peer measured by label (casadi and each C++ peer of peers.peers()).
"""
from __future__ import annotations

TITLES = {"casadi": "CasADi", "wrenfold": "wrenfold", "symforce": "SymForce"}
# The functions of the targets' headline: each paper's instantaneous wrench, averaged wrench, its
# Jacobian, and its allocation (doman2009) or input map (schenato2003).
HEADLINE = {"doman2009": ("instantaneous_wrench", "average_wrench", "average_wrench_jacobian", "allocation"),
            "schenato2003": ("instantaneous_wrench", "average_wrench", "average_wrench_jacobian", "input_map")}
# The small functions, the list: what validation costs them is shown, with no time target.
SMALL = ("params_from_geometry", "stroke", "hover_trim", "input_map")
ARITHMETIC = 1.0  # ours with every check removed, at most this times the fastest peer, every function
ARITHMETIC_HEADLINE = 0.8  # the same, headline functions
VALIDATED = 1.0  # ours as published (validated), headline functions not SMALL ...
VALIDATED_FROM_NS = 30.0  # ... that take at least this long at the fastest peer; otherwise the cost is shown


def title(label: str) -> str:
    return TITLES.get(label, label)


def timing_table(names, timing: dict, cxx) -> list[str]:
    """The peers' and our ns per call of one paper's functions, and our ratios to the fastest peer. A C++
    peer that is skipped (cxx: peers.Peer with a reason) has its column marked so; one whose fastest
    setting is not its default names that setting."""
    labels = ["casadi"] + [p.label for p in cxx]
    lines = ["| function | " + " | ".join(f"{title(label)} ns" for label in labels)
             + " | fastest peer | ours, validated, ns | ratio | ours, input checks only | ratio "
             "| ours, checks removed | ratio | validation costs, ns |",
             "| --- | " + " | ".join("---:" for _ in labels) + " | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    default = {p.label: next(iter(p.settings), None) for p in cxx}

    def cell(t, k):
        if k not in t.peers:
            return "skipped"
        setting = t.settings.get(k, default.get(k))
        return f"{t.peers[k]:.1f}" + ("" if setting == default.get(k) else f" ({setting})")

    for n in names:
        t = timing[n]
        label, fastest = t.fastest()
        cells = [cell(t, k) for k in labels]
        lines.append(f"| `{n}` | " + " | ".join(cells) + f" | {title(label)} | {t.ours:.1f} | {t.ours / fastest:.2f} | "
                     f"{t.inputs:.1f} | {t.inputs / fastest:.2f} | {t.unchecked:.1f} | {t.unchecked / fastest:.2f} | "
                     f"{t.ours - t.unchecked:.1f} |")
    return lines


def ratio_text(ratio: float, limit: float) -> str:
    """Two decimals, or three where two would round a miss onto the limit."""
    return f"{ratio:.3f}" if round(ratio, 2) == limit and ratio > limit else f"{ratio:.2f}"


def _misses(items, limit: float) -> list[str]:
    return [f"`{paper}` `{n}` ({ratio_text(ratio, limit)})" for paper, n, ratio in items if ratio > limit]


def _verdict(items, limit: float) -> str:
    missed = _misses(items, limit)
    if not missed:
        return f"met for all {len(items)}."
    return f"met for {len(items) - len(missed)} of {len(items)}; missed by " + ", ".join(missed) + "."


def targets(results: dict[str, dict], cxx) -> list[str]:
    """The targets over both papers (results: paper -> name -> Timing), each with its verdict and the
    functions that miss it; then what validation costs where no time target applies. The first line says
    against which peers: a skipped C++ peer (cxx) is named as not measured, so never counted as beaten."""
    measured = ["CasADi"] + [title(p.label) for p in cxx if p.skipped is None]
    skipped = [title(p.label) for p in cxx if p.skipped is not None]
    lines = ["- the fastest peer of each function is the fastest of " + ", ".join(measured)
             + (f"; not measured here, so not beaten: {', '.join(skipped)} (skipped, see above)" if skipped else "")
             + "."]
    every, headline, validated, small = [], [], [], []
    for paper, timing in results.items():
        for n, t in timing.items():
            _, fastest = t.fastest()
            every.append((paper, n, t.unchecked / fastest))
            if n in HEADLINE[paper]:
                headline.append((paper, n, t.unchecked / fastest))
            if n in HEADLINE[paper] and n not in SMALL and fastest >= VALIDATED_FROM_NS:
                validated.append((paper, n, t.ours / fastest))
            else:
                small.append(f"`{paper}` `{n}` {t.ours - t.unchecked:.1f} ns ({t.ours:.1f} validated against "
                             f"{t.unchecked:.1f} with no check; fastest peer {fastest:.1f}, ratio "
                             f"{t.ours / fastest:.2f})")
    lines += ["- arithmetic, ours with every check removed at most "
             f"{ARITHMETIC:.1f} times the fastest peer, every function: " + _verdict(every, ARITHMETIC),
             f"- arithmetic, the same at most {ARITHMETIC_HEADLINE:.1f} times the fastest peer, headline functions "
             "(each paper's instantaneous wrench, averaged wrench, its Jacobian, allocation or input map): "
             + _verdict(headline, ARITHMETIC_HEADLINE),
             f"- validated, ours as published at most {VALIDATED:.1f} times the fastest peer, headline functions "
             f"taking {VALIDATED_FROM_NS:.0f} ns or more at the fastest peer, other than the small ones ("
             + ", ".join(f"`{n}`" for n in SMALL) + "): " + _verdict(validated, VALIDATED),
             "- what validation costs (ours validated minus ours with no check; no target), the small functions: "
             + "; ".join(small) + "."]
    return lines


def peers_paragraph(cxx, casadi_version: str) -> list[str]:
    """Who the peers are and how each is built; a skipped peer with its reason."""
    lines = [f"- CasADi {casadi_version}: its C code generator, the SymPy expressions walked into SX (`cse` on), "
             "gcc `-O2 -std=c99`, called through its `(arg, res, iw, w, mem)` entry points."]
    for p in cxx:
        if p.skipped is not None:
            lines.append(f"- {title(p.label)}: skipped, {p.skipped}. Its column reads \"skipped\"; it is not "
                         "counted as beaten.")
        elif p.label == "wrenfold":
            lines.append(f"- {p.title}: the SymPy expressions through `wrenfold.sympy_conversion.from_sympy` "
                         "(besselj and Mod, which it lacks, substituted after the conversion in wrenfold's terms: "
                         "the series, `a - b floor(a/b)`), `transpile` (its CSE and factorisation, conditionals "
                         "as if/else), emitted by a subclass of `CppGenerator(CppMatrixTypeBehavior.Eigen)` that "
                         "overrides `format_function_signature`, `format_get_matrix_element` and "
                         "`format_assign_output_matrix` so the function reads and writes plain arrays (no Eigen "
                         "matrix built or copied); every function generated under each of its optimisation settings, "
                         + "; ".join(f"{k} ({v})" for k, v in p.settings.items())
                         + ", and the fastest taken function by function (a time under a setting other than the "
                         "default is marked with it): wrenfold at its fastest here (`benchmarks/wrenfold_cpp.py`).")
        elif p.label == "symforce":
            lines.append(f"- {p.title}: the SymPy expressions walked into SymForce's symbolic API (`sf.*` on "
                         "SymEngine; J1 by the series, Mod by `sf.Mod`, Piecewise by `sf.Piecewise`), emitted by "
                         "`symforce.codegen.Codegen` with `CppConfig` (Eigen: each input group an "
                         "`Eigen::Matrix` argument, the outputs one returned `Eigen::Matrix`, mapped onto the "
                         "plain arrays by `Eigen::Map` in the wrapper; `benchmarks/symforce_cpp.py`).")
        else:
            lines.append(f"- {p.title}.")
    return lines
