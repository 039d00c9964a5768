"""Build generated/c with CMake and load it with ctypes; read its interface from the generated header.

The test project (tests/c_harness/CMakeLists.txt) consumes generated/c through add_subdirectory, as a
user would, and links the static library whole into a shared one for ctypes.
"""
from __future__ import annotations

import copy
import ctypes
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated" / "c"
HARNESS = Path(__file__).resolve().parent / "c_harness"
WARNINGS = "-std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror"
FLOAT_WARNINGS = WARNINGS + " -Wdouble-promotion"


def cmake_build(build_dir: Path, single: bool, extra_flags: str = "", source: Path = HARNESS,
                definitions: dict | None = None) -> Path:
    """Configure and build a CMake project; returns the build directory. Raises with the tool output."""
    flags = (FLOAT_WARNINGS if single else WARNINGS) + " -O2 " + extra_flags
    args = ["cmake", "-S", str(source), "-B", str(build_dir), f"-DCMAKE_C_FLAGS={flags}",
            f"-DFLAPSYM_SINGLE_PRECISION={'ON' if single else 'OFF'}", f"-DFLAPSYM_DIR={GENERATED}",
            "-DCMAKE_BUILD_TYPE=None"]
    args += [f"-D{k}={v}" for k, v in (definitions or {}).items()]
    for cmd in (args, ["cmake", "--build", str(build_dir), "--parallel", "2"]):
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{done.stdout}\n{done.stderr}")
    return build_dir


@dataclass
class Prototype:
    name: str
    params: list[tuple[str, str, int | None]]  # (C type, name, array length or None); pointer types end in *


def header_prototypes(header: Path) -> dict[str, Prototype]:
    text = header.read_text()
    out = {}
    for m in re.finditer(r"^int (flapsym_\w+)\((.*)\);$", text, re.M):
        params = []
        for p in m.group(2).split(", "):
            arr = re.fullmatch(r"(?:const )?flapsym_real (\w+)\[(\d+)\]", p)
            if arr:
                params.append(("flapsym_real[]", arr.group(1), int(arr.group(2))))
                continue
            ptr = re.fullmatch(r"(?:const )?(\w+) \*(\w+)", p)
            if ptr:
                params.append((ptr.group(1) + "*", ptr.group(2), None))
                continue
            scalar = re.fullmatch(r"flapsym_real (\w+)", p)
            if not scalar:
                raise ValueError(f"unparsed parameter {p!r} of {m.group(1)}")
            params.append(("flapsym_real", scalar.group(1), None))
        out[m.group(1)] = Prototype(m.group(1), params)
    return out


def header_structs(header: Path) -> dict[str, list[str]]:
    text = header.read_text()
    return {m.group(2): re.findall(r"flapsym_real (\w+);", m.group(1))
            for m in re.finditer(r"typedef struct \{\n(.*?)\n\} (\w+);", text, re.S)}


def status_codes(header: Path = GENERATED / "include" / "flapsym" / "status.h") -> dict[str, int]:
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"#define (FLAPSYM_\w+) \((-?\d+)\)", header.read_text())}


class Library:
    """A loaded build: `call(name, **arrays_and_scalars)` runs one function; structs by dict."""

    def __init__(self, path: Path, paper: str, single: bool):
        self.single = single
        self.real = ctypes.c_float if single else ctypes.c_double
        self.dll = ctypes.CDLL(str(path))
        header = GENERATED / "include" / "flapsym" / f"{paper}.h"
        self.prototypes = header_prototypes(header)
        # a unit's header (doman2009_flight.h) includes its paper's for the structs defined there
        self.struct_fields = {}
        for included in re.findall(r'^#include "flapsym/(\w+)\.h"$', header.read_text(), re.M):
            if included not in ("real", "status"):
                self.struct_fields.update(header_structs(GENERATED / "include" / "flapsym" / f"{included}.h"))
        self.struct_fields.update(header_structs(header))
        self.structs = {
            name: type(name, (ctypes.Structure,), {"_fields_": [(f, self.real) for f in fields]})
            for name, fields in self.struct_fields.items()
        }
        for proto in self.prototypes.values():
            fn = getattr(self.dll, proto.name)
            fn.restype = ctypes.c_int
            fn.argtypes = [self._ctype(t) for t, _, _ in proto.params]

    def _ctype(self, t: str):
        if t == "flapsym_real":
            return self.real
        if t == "flapsym_real[]" or t == "flapsym_real*":
            return ctypes.POINTER(self.real)
        return ctypes.POINTER(self.structs[t[:-1]])

    def struct(self, name: str, values: dict):
        return self.structs[name](**{k: values[k] for k in self.struct_fields[name]})

    def call(self, name: str, inputs: dict, fill: float = 12345.0, null: str | None = None):
        """Run `name` with inputs (scalars, sequences for arrays, dicts for input structs). Outputs start
        filled with `fill` so that an untouched output can be recognised. Returns (status, outputs)."""
        proto = self.prototypes[name]
        args, outputs = [], {}
        for t, pname, n in proto.params:
            if pname in inputs:
                v = inputs[pname]
                if t == "flapsym_real":
                    args.append(self.real(v))
                elif t == "flapsym_real[]":
                    args.append((self.real * n)(*v))
                else:
                    args.append(ctypes.pointer(self.struct(t[:-1], v)))
            else:  # an output
                if t == "flapsym_real[]":
                    buf = (self.real * n)(*([fill] * n))
                elif t == "flapsym_real*":
                    buf = (self.real * 1)(fill)
                else:
                    s = self.structs[t[:-1]]
                    buf = s(**{f: fill for f in self.struct_fields[t[:-1]]})
                outputs[pname] = buf
                args.append(buf if t.startswith("flapsym_real") else ctypes.pointer(buf))
            if pname == null:
                args[-1] = None
        status = getattr(self.dll, name)(*args)
        return status, {k: self._values(v) for k, v in outputs.items()}

    def _values(self, buf):
        if isinstance(buf, ctypes.Structure):
            return {f: getattr(buf, f) for f, _ in buf._fields_}
        return [float(x) for x in buf]


class Mutant:
    """A deliberately broken build, to test the tests: `call` is the library's, except that each OK call of
    `function` has its outputs passed to wrong(inputs, outputs), which may change them in place."""

    def __init__(self, lib: Library, function: str, wrong):
        self.lib, self.function, self.wrong = lib, function, wrong
        self.mutated = 0  # the calls whose outputs wrong() changed

    def call(self, name: str, inputs: dict, **kw):
        status, out = self.lib.call(name, inputs, **kw)
        if name == self.function and status == 0:
            before = copy.deepcopy(out)
            self.wrong(inputs, out)
            self.mutated += out != before
        return status, out


def log_uniform(lo: float, hi: float):
    """Hypothesis floats spread evenly in log scale over [lo, hi]."""
    import math

    from hypothesis import strategies as st

    return st.floats(math.log(lo), math.log(hi)).map(math.exp)


def shared_precisions(request, tmp_path_factory, paper: str, extra_flags: str = "") -> dict[bool, Library]:
    """generated/c built in double (False) and float (True) and loaded as paper's library (or a unit's,
    e.g. doman2009_flight): built once per test run for every test file and xdist worker that asks with the
    same flags (the harness builds the whole of generated/c, both papers' libraries)."""
    from conftest import once, shared_dir

    name = "c-library" + "".join(f"-{flag.removeprefix('-D').lower()}" for flag in extra_flags.split())

    def build(root: Path) -> None:
        for single in (False, True):
            cmake_build(root / ("float" if single else "double"), single, extra_flags)

    root = once(shared_dir(request, tmp_path_factory), name, build)
    return {single: Library(root / ("float" if single else "double") / "libflapsym_ctypes.so", paper, single)
            for single in (False, True)}


def assert_rejected(lib: Library, function: str, valid: dict, cases: list) -> None:
    """`function` accepts `valid`; each (what, inputs, code) of `cases` returns its status code and leaves
    every output as the call filled it."""
    codes = status_codes()
    assert lib.call(function, valid)[0] == codes["FLAPSYM_OK"]
    for what, new, code in cases:
        status, out = lib.call(function, new, fill=12345.0)
        assert status == codes[code], f"{what}: got {status}, expected {code}"
        for buf in out.values():
            vals = buf.values() if isinstance(buf, dict) else buf
            assert all(v == 12345.0 for v in vals), f"{what}: an output was written"


def checked_fields(paper: str, function: str, arg: str) -> list[str] | None:
    """The struct fields the header says flapsym_<paper>_<function> checks of `arg`: a list, or None for
    every field."""
    header = (GENERATED / "include" / "flapsym" / f"{paper}.h").read_text()
    doc = header[:header.index(f"int flapsym_{paper}_{function}(")].rsplit("/*", 1)[1]
    m = re.search(rf"\b{arg}: \w+; reads and checks ([\w, ]+) only\.", doc)
    if m:
        return m.group(1).split(", ")
    assert re.search(rf"\b{arg}: \w+; every field is checked", doc), doc
    return None


def assert_unread_fields_unchecked(lib: Library, paper: str, function: str, valid: dict, fields: list[str]) -> None:
    """A NaN in a field of `p` that the header says `function` does not read leaves the call valid."""
    only = checked_fields(paper, function, "p")
    assert only and len(only) < len(fields)
    for f in fields:
        if f not in only:
            status, _ = lib.call(f"flapsym_{paper}_{function}", {**valid, "p": {**valid["p"], f: float("nan")}})
            assert status == status_codes()["FLAPSYM_OK"], f


def assert_null_pointers_rejected(lib: Library, function: str, valid: dict) -> None:
    """NULL for each pointer argument in turn returns FLAPSYM_ERR_NULL and writes no other output."""
    pointers = [name for t, name, _ in lib.prototypes[function].params if t != "flapsym_real"]
    assert pointers
    for name in pointers:
        status, out = lib.call(function, valid, null=name)
        assert status == status_codes()["FLAPSYM_ERR_NULL"], name
        for k, buf in out.items():
            if k != name:
                vals = buf.values() if isinstance(buf, dict) else buf
                assert all(v == 12345.0 for v in vals), f"{name}: {k} was written"


def run(cmd: list[str], timeout: float = 120, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, **kw)
