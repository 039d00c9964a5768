"""The pipeline runs each emitter after the emitters it needs and passes it their results by name."""
from __future__ import annotations

import pytest

from flapsym.codegen import pipeline


@pytest.fixture
def registry(monkeypatch):
    monkeypatch.setattr(pipeline, "EMITTERS", {})
    monkeypatch.setattr(pipeline, "load_backends", lambda: None)
    return pipeline.EMITTERS


def test_an_emitter_gets_what_it_needs_by_name(registry, tmp_path):
    ran = []

    @pipeline.emitter("report", needs=("casadi", "c"))
    def report(out, ctx, casadi, c):
        ran.append(("report", casadi, c))
        return "tex"

    @pipeline.emitter("casadi")
    def casadi(out, ctx):
        ran.append(("casadi",))
        return out / "casadi"

    @pipeline.emitter("c")
    def c(out, ctx):
        ran.append(("c",))
        return "library"

    results = pipeline.generate_into(tmp_path, pipeline.Context(catalogues={}))
    assert ran == [("c",), ("casadi",), ("report", tmp_path / "casadi", "library")]
    assert results == {"c": "library", "casadi": tmp_path / "casadi", "report": "tex"}


def test_a_job_of_some_emitters_takes_a_given_result_instead_of_running_that_emitter(registry, tmp_path):
    """flapsym report's job: the stability analysis cached with the tree is given, so only the report runs;
    a regeneration keeps that emitter's result for the cache (kept_results)."""
    ran = []
    pipeline.emitter("analysis", kept=True)(lambda out, ctx: ran.append("analysis") or {"growth": 0.9})
    pipeline.emitter("report", needs=("analysis",))(lambda out, ctx, analysis: ran.append(("report", analysis)))
    given = {"analysis": {"growth": 0.5}}
    pipeline.generate_into(tmp_path, pipeline.Context(catalogues={}), only=("analysis", "report"), given=given)
    assert ran == [("report", {"growth": 0.5})]
    results = pipeline.generate_into(tmp_path, pipeline.Context(catalogues={}))
    assert pipeline.kept_results(results) == {"analysis": {"growth": 0.9}}


def test_a_job_of_some_emitters_runs_what_they_need_that_is_not_given(registry, tmp_path):
    """`only` names the emitters asked for: one they need runs too unless its result is given (flapsym
    report without a cached analysis), and one whose result is given does not run."""
    ran = []
    pipeline.emitter("c")(lambda out, ctx: ran.append("c") or "library")
    pipeline.emitter("flights", needs=("c",), kept=True)(lambda out, ctx, c: ran.append(("flights", c)) or "traces")
    pipeline.emitter("analysis")(lambda out, ctx: ran.append("analysis") or "growth")
    pipeline.emitter("report", needs=("flights", "analysis"))(
        lambda out, ctx, flights, analysis: ran.append(("report", flights, analysis)))
    results = pipeline.generate_into(tmp_path, pipeline.Context(catalogues={}), only=("report",),
                                     given={"analysis": "cached"})
    assert ran == ["c", ("flights", "library"), ("report", "traces", "cached")]
    assert set(results) == {"c", "flights", "report"}
    ran.clear()
    pipeline.generate_into(tmp_path, pipeline.Context(catalogues={}), only=("report",),
                           given={"analysis": "cached", "flights": "kept"})
    assert ran == [("report", "kept", "cached")]
    with pytest.raises(ValueError, match="no backend registers an emitter pdf"):
        pipeline.generate_into(tmp_path, pipeline.Context(catalogues={}), only=("pdf",))


def test_the_order_does_not_depend_on_registration(registry):
    for name, needs in (("python", ("c",)), ("c", ()), ("report", ("casadi",)), ("casadi", ()), ("vehicles", ())):
        pipeline.emitter(name, needs)(lambda out, ctx, **_: None)
    order = [e.name for e in pipeline.emitters()]
    assert order == ["c", "casadi", "vehicles", "python", "report"]


def test_a_missing_or_circular_need_is_refused(registry):
    pipeline.emitter("python", needs=("c",))(lambda out, ctx, c: None)
    with pytest.raises(ValueError, match="python needs c, which no backend registers"):
        pipeline.emitters()
    pipeline.emitter("c", needs=("python",))(lambda out, ctx, python: None)
    with pytest.raises(ValueError, match="emitters need each other"):
        pipeline.emitters()
    with pytest.raises(ValueError, match="registered twice"):
        pipeline.emitter("c")(lambda out, ctx: None)


def test_every_backend_registers_and_the_report_flies_what_casadi_wrote():
    pipeline.load_backends()
    emitters = {e.name: e for e in pipeline.emitters()}
    assert set(emitters) == {"c", "casadi", "catalogue", "cortex_m4", "hover_in_loop", "python", "report", "stability",
                             "vehicles"}
    assert emitters["cortex_m4"].needs == ("c",) and dict(emitters["cortex_m4"].tools).keys() == {
        "cmake", "arm-none-eabi-gcc", "qemu-system-arm"}
    assert all(not e.tools for name, e in emitters.items() if name != "cortex_m4")  # the rest need no Debian tool
    assert emitters["report"].needs == ("casadi", "stability", "hover_in_loop") and emitters["python"].needs == ("c",)
    assert emitters["hover_in_loop"].needs == ("c", "casadi") and emitters["hover_in_loop"].kept
    assert emitters["stability"].needs == ("casadi",) and emitters["catalogue"].needs == ("stability",)
