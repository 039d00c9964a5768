"""A function body as a short program: straight-line blocks and branches, printed with CSE.

A `Program` is an ordered list of steps, each assigning named intermediates, and the result expressions
in terms of them. `Let` is straight-line code; `Branch` is if / else-if / else, each case with its own
common subexpressions, so a stroke computes only the half-stroke it is in. Printing eliminates common
subexpressions with SymPy's `cse` (temporaries numbered in order of definition, one counter per
function, so the output is the same for any PYTHONHASHSEED), gives non-symbol bases of integer powers
their own temporaries, and expands integer powers into products with SymPy's expand-pow optimisation.
One idea at some length: the steps, their CSE and their printing are one data structure and its walk.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import count

import sympy as sp
from sympy.codegen.rewriting import create_expand_pow_optimization, optimize

from .printer import FlapsymCPrinter

EXPAND_POW = create_expand_pow_optimization(16)
TEMP_PREFIX = "x"


@dataclass(frozen=True)
class Let:
    targets: tuple[sp.Symbol, ...]
    values: tuple[sp.Expr, ...]
    comment: str = ""


@dataclass(frozen=True)
class Branch:
    """targets = values of the first case whose condition holds; the last condition must be True."""
    targets: tuple[sp.Symbol, ...]
    cases: tuple[tuple[sp.Basic, tuple[sp.Expr, ...]], ...]
    comment: str = ""


@dataclass(frozen=True)
class Subroutine:
    """A static void function of the generated source, shared by several functions: it reads the fields
    of `struct` (through a pointer with the caller's name `struct_name`) and the scalar `inputs`, and
    writes the results of `program` to an array."""
    name: str
    struct: object | None  # codegen.backends.c.interface.Struct
    struct_name: str
    inputs: tuple[sp.Symbol, ...]
    program: "Program"
    comment: str = ""


@dataclass(frozen=True)
class Call:
    """targets = the results of sub with its inputs bound to args."""
    sub: Subroutine
    args: tuple[sp.Expr, ...]
    targets: tuple[sp.Symbol, ...]
    comment: str = ""


@dataclass
class Program:
    """steps, then the results; each guard must not vanish (relative to the sum of the magnitudes of its
    terms) or the function returns FLAPSYM_ERR_SINGULAR. `guard_text` says what each guard is."""
    steps: tuple = ()
    results: tuple[sp.Expr, ...] = ()
    guards: tuple[sp.Expr, ...] = ()
    guard_text: tuple[str, ...] = ()

    def flatten(self) -> list[sp.Expr]:
        """The results with every intermediate substituted back (branches become Piecewise)."""
        env: dict[sp.Symbol, sp.Expr] = {}
        for step in self.steps:
            if isinstance(step, Let):
                for s, v in zip(step.targets, step.values):
                    env[s] = v.xreplace(env)
            elif isinstance(step, Call):
                bind = {i: a.xreplace(env) for i, a in zip(step.sub.inputs, step.args)}
                for s, v in zip(step.targets, step.sub.program.flatten()):
                    env[s] = v.xreplace(bind)
            else:
                for k, s in enumerate(step.targets):
                    env[s] = sp.Piecewise(*[(vals[k].xreplace(env), cond.xreplace(env)) for cond, vals in step.cases])
        return [r.xreplace(env) for r in self.results]

    def free_symbols(self) -> set[sp.Symbol]:
        """Inputs the program reads (symbols it does not assign)."""
        assigned: set[sp.Symbol] = set()
        used: set[sp.Symbol] = set()
        for step in self.steps:
            for e in step_expressions(step):
                used |= sp.sympify(e).free_symbols - assigned
            assigned |= set(step.targets)
        for r in (*self.results, *self.guards):
            used |= r.free_symbols - assigned
        return used


    def symbols(self) -> set[sp.Symbol]:
        """Every symbol any expression of the program mentions."""
        out: set[sp.Symbol] = set()
        for step in self.steps:
            for e in step_expressions(step):
                out |= sp.sympify(e).free_symbols
        for r in (*self.results, *self.guards):
            out |= r.free_symbols
        return out


def step_expressions(step) -> list[sp.Expr]:
    """The expressions a step evaluates itself (a call: its arguments)."""
    if isinstance(step, Let):
        return list(step.values)
    if isinstance(step, Call):
        return list(step.args)
    return [e for c, vals in step.cases for e in (c, *vals)]


def check_equal(program: Program, reference: list[sp.Expr], what: str) -> None:
    """Prove a restructured program computes the reference expressions (rational functions of their
    atoms: the difference must cancel to zero)."""
    for k, (ours, ref) in enumerate(zip(program.flatten(), reference, strict=True)):
        if sp.cancel(sp.expand(ours - ref)) != 0:
            raise AssertionError(f"{what}: result {k} differs from the model: {sp.simplify(ours - ref)}")


# ------------------------------------------------------------------------------------------- printing

@dataclass
class Emitted:
    lines: list[str] = field(default_factory=list)
    helpers: set[str] = field(default_factory=set)
    subroutines: list = field(default_factory=list)


class BodyPrinter:
    """Prints one function's program with common subexpressions eliminated over all of it.

    One `cse` runs over every value of every step, case and result, so a subexpression shared by the
    two half-strokes, or by the two wings, is computed once. Each temporary is then placed where it is
    needed: inside a case when only that case uses it, otherwise before the first step that uses it.
    Temporaries are numbered in order of definition with one counter per function: printers of parts of
    one function share theirs (`numbers`)."""

    def __init__(self, indent: str = "    ", numbers=None):
        self.indent = indent
        self.printer = FlapsymCPrinter()
        self._numbers = count() if numbers is None else numbers
        self.out = Emitted()

    def _temp(self) -> sp.Symbol:
        return sp.Symbol(f"{TEMP_PREFIX}{next(self._numbers)}", real=True)

    def _code(self, expr: sp.Expr) -> str:
        expr = optimize(sp.sympify(expr), [EXPAND_POW])
        return self.printer.doprint(expr)

    def program(self, program: Program, result_names: list[str], level: int = 1) -> Emitted:
        steps = list(program.steps)
        final = len(steps)
        # every expression with the place it is evaluated: (step, case) with case None outside branches
        slots: list[tuple[tuple[int, int | None], sp.Expr]] = []
        for k, step in enumerate(steps):
            if isinstance(step, Let):
                slots += [((k, None), v) for v in step.values]
            elif isinstance(step, Call):
                slots += [((k, None), a) for a in step.args]
            else:
                for c, (cond, values) in enumerate(step.cases):
                    if cond != sp.true:
                        slots += [((k, None), cond.lhs), ((k, None), cond.rhs)]
                    slots += [((k, c), v) for v in values]
        slots += [((final, None), r) for r in program.results]
        exprs = [sp.sympify(e) for _, e in slots]
        repl, reduced = sp.cse(exprs, symbols=_Numbered(self._temp), order="canonical", list=True)
        repl, reduced = _inline_numbers(repl, reduced)
        repl, reduced = _hoist_reciprocals(repl, reduced, self._temp)
        repl, reduced = _hoist_power_bases(repl, reduced, self._temp)
        where = _placement(repl, [(loc, e) for (loc, _), e in zip(slots, reduced)])
        values = iter(reduced)
        pad = self.indent * level

        def temps_at(loc, lvl):
            for sym, val in repl:
                if where[sym] == loc:
                    self.out.lines.append(f"{self.indent * lvl}const flapsym_real {sym} = {self._code(val)};")

        for k, step in enumerate(steps):
            temps_at((k, None), level)
            if step.comment:
                self.out.lines.append(f"{pad}/* {step.comment} */")
            if isinstance(step, Let):
                for sym in step.targets:
                    self.out.lines.append(f"{pad}const flapsym_real {sym} = {self._code(next(values))};")
                continue
            if isinstance(step, Call):
                out = f"{step.sub.name.removeprefix('flapsym_')}_{k}"
                args = ([step.sub.struct_name] if step.sub.struct is not None else []) + \
                       [self._code(next(values)) for _ in step.args]
                self.out.lines.append(f"{pad}flapsym_real {out}[{len(step.targets)}];")
                self.out.lines.append(f"{pad}{step.sub.name}({', '.join(args + [out])});")
                mentioned = program.symbols()
                for j, sym in enumerate(step.targets):
                    if sym in mentioned:
                        self.out.lines.append(f"{pad}const flapsym_real {sym} = {out}[{j}];")
                self.out.subroutines.append(step.sub)
                continue
            conds = []  # in the order of `slots`: a condition's two sides, then the case's values
            for cond, _ in step.cases:
                if cond != sp.true:
                    cond = type(cond)(next(values), next(values))
                conds.append((cond, [next(values) for _ in step.targets]))
            self.out.lines += [f"{pad}flapsym_real {t};" for t in step.targets]  # one declaration each
            for c, (cond, case_values) in enumerate(conds):
                last = c == len(conds) - 1
                if last and cond != sp.true:
                    raise ValueError("the last case of a branch must be unconditional")
                head = (f"if ({self._code(cond)}) {{" if c == 0 else
                        "} else {" if last else f"}} else if ({self._code(cond)}) {{")
                self.out.lines.append(pad + head)
                temps_at((k, c), level + 1)
                for sym, v in zip(step.targets, case_values):
                    self.out.lines.append(f"{pad}{self.indent}{sym} = {self._code(v)};")
            self.out.lines.append(pad + "}")
        temps_at((final, None), level)
        for name, v in zip(result_names, values):
            self.out.lines.append(f"{pad}{name} = {self._code(v)};")
        self.out.helpers |= self.printer.helpers_used
        return self.out

    def expression(self, expr: sp.Expr) -> str:
        """One expression without CSE (validation bounds)."""
        code = self._code(expr)
        self.out.helpers |= self.printer.helpers_used
        return code


def _placement(repl, slots) -> dict[sp.Symbol, tuple[int, int | None]]:
    """Where each temporary is defined: in a case if every use (direct or through other temporaries) is
    in that one case, else before the first step using it."""
    temps = {sym for sym, _ in repl}
    uses: dict[sp.Symbol, set] = {sym: set() for sym in temps}
    for loc, e in slots:
        for sym in e.free_symbols & temps:
            uses[sym].add(loc)
    for sym, val in reversed(repl):
        for dep in val.free_symbols & temps:
            uses[dep] |= uses[sym]
    where = {}
    for sym in temps:
        locs = uses[sym] or {(0, None)}
        if len(locs) == 1 and next(iter(locs))[1] is not None:
            where[sym] = next(iter(locs))
        else:
            where[sym] = (min(loc[0] for loc in locs), None)
    return where


def _inline_numbers(repl, reduced):
    """A temporary holding a constant (2 pi), a symbol or a negated symbol is written out at each use
    instead: CSE's -omega would otherwise turn omega - delta into -delta - (-omega)."""
    consts = {}
    out = []
    for sym, val in repl:
        val = val.xreplace(consts)
        if val.is_number or val.is_Symbol or (val.is_Mul and len(val.args) == 2 and val.args[0] == -1
                                                and val.args[1].is_Symbol):
            consts[sym] = val
        else:
            out.append((sym, val))
    return out, [e.xreplace(consts) for e in reduced]


class _Numbered:
    """An iterator of fresh temporaries for sympy.cse, drawing on the function's counter."""

    def __init__(self, make):
        self.make = make

    def __iter__(self):
        return self

    def __next__(self):
        return self.make()


def _hoist_reciprocals(repl, reduced, make_temp):
    """Give a base that is divided by in two or more places (1/b and 1/b^2, or a/b and c/b in different
    expressions) a temporary 1/b, so that those are products of it: one division instead of several
    (a division takes several times a multiplication's latency and throughput)."""
    exprs = [v for _, v in repl] + list(reduced)
    uses: dict[sp.Expr, list[int]] = {}
    for k, e in enumerate(exprs):
        for p in e.atoms(sp.Pow):
            if p.exp.is_Integer and p.exp < 0 and not p.base.is_number:
                uses.setdefault(p.base, []).append(k)
    hoisted = {b: ks for b, ks in uses.items() if len(ks) >= 2}
    if not hoisted:
        return repl, reduced
    inverse = {}
    inserts: dict[int, list] = {}
    for base in sorted(hoisted, key=lambda b: (min(hoisted[b]), sp.default_sort_key(b))):
        sym = make_temp()
        inverse[base] = sym
        inserts.setdefault(min(min(hoisted[base]), len(repl)), []).append((sym, 1 / base))

    def fix(expr):
        pows = {p: inverse[p.base] ** -p.exp for p in expr.atoms(sp.Pow)
                if p.base in inverse and p.exp.is_Integer and p.exp < 0}
        return expr.xreplace(pows)

    out = []
    for k, (sym, val) in enumerate(repl):
        out += inserts.get(k, [])
        out.append((sym, fix(val)))
    out += inserts.get(len(repl), [])
    return out, [fix(e) for e in reduced]


def _hoist_power_bases(repl, reduced, make_temp):
    """Give each non-symbol base of an integer power its own temporary, so that expand-pow turns every
    power into a product of symbols (x0*x0) rather than repeating the base's arithmetic."""
    bases: dict[sp.Expr, sp.Symbol] = {}
    out = []

    def fix(expr):
        expr = expr.xreplace(bases)
        while True:
            pows = [p for p in expr.atoms(sp.Pow)
                    if p.exp.is_Integer and abs(p.exp) >= 2 and not p.base.is_Symbol and not p.base.is_number]
            if not pows:
                return expr
            base = min(pows, key=lambda p: (sp.count_ops(p.base), sp.default_sort_key(p))).base
            sym = make_temp()
            out.append((sym, base))
            bases[base] = sym
            expr = expr.xreplace({base: sym})

    for sym, val in repl:
        val = fix(val)
        out.append((sym, val))
    reduced = [fix(v) for v in reduced]
    return out, reduced


# ------------------------------------------------------------------------------------------- in line

def inline_calls(program: Program) -> Program:
    """The program with each Call replaced by its subroutine's steps, in line: a subroutine's internal
    names get the suffix _<step>, its results become the call's targets, and the struct fields it reads
    are the caller's own symbols. A call costs the caller its live values in registers (no SSE register
    survives a call on x86-64) and returns its results through memory; in line, the compiler schedules
    the subroutine's arithmetic with the caller's. Targets nothing reads are dropped."""
    steps = []
    for k, step in enumerate(program.steps):
        if not isinstance(step, Call):
            steps.append(step)
            continue
        sub = step.sub.program
        if any(isinstance(st, Call) for st in sub.steps):
            raise ValueError(f"{step.sub.name}: subroutines do not call subroutines")
        rename = dict(zip(step.sub.inputs, step.args))
        outputs = dict(zip(sub.results, step.targets))
        for st in sub.steps:
            for target in st.targets:
                rename[target] = outputs.get(target, sp.Symbol(f"{target.name}_{k}", real=True))
        comment = step.comment
        for st in sub.steps:
            if isinstance(st, Let):
                steps.append(Let(tuple(rename[t] for t in st.targets),
                                 tuple(sp.sympify(v).xreplace(rename) for v in st.values), st.comment or comment))
            else:
                steps.append(Branch(tuple(rename[t] for t in st.targets),
                                    tuple((c.xreplace(rename), tuple(sp.sympify(v).xreplace(rename) for v in vals))
                                          for c, vals in st.cases), st.comment or comment))
            comment = ""
        for result, target in zip(sub.results, step.targets):
            if not (result.is_Symbol and result in outputs):  # a result that is an expression of the steps
                steps.append(Let((target,), (sp.sympify(result).xreplace(rename),)))
    return _prune(Program(tuple(steps), program.results, program.guards, program.guard_text))


def _prune(program: Program) -> Program:
    """Drop the targets of Let and Branch steps that no later step, result or guard reads."""
    needed: set[sp.Symbol] = set()
    for e in (*program.results, *program.guards):
        needed |= sp.sympify(e).free_symbols
    kept = []
    for step in reversed(program.steps):
        if isinstance(step, Let):
            pairs = [(t, v) for t, v in zip(step.targets, step.values) if t in needed]
            if not pairs:
                continue
            step = Let(tuple(t for t, _ in pairs), tuple(v for _, v in pairs), step.comment)
        elif isinstance(step, Branch):
            keep = [j for j, t in enumerate(step.targets) if t in needed]
            if not keep:
                continue
            step = Branch(tuple(step.targets[j] for j in keep),
                          tuple((c, tuple(vals[j] for j in keep)) for c, vals in step.cases), step.comment)
        kept.append(step)
        for e in step_expressions(step):
            needed |= sp.sympify(e).free_symbols
    return Program(tuple(reversed(kept)), program.results, program.guards, program.guard_text)
