"""The hover_in_loop backend: which C library functions a controller calls decides what the report says
its float build stands for (bit for bit, or within the tested bound)."""
from __future__ import annotations

from flapsym.codegen.backends.hover_in_loop import libm_calls
from flapsym.simulator.processor_in_loop import generated_c_tree


def test_the_committed_controllers_library_calls():
    src = generated_c_tree(None) / "src"
    assert libm_calls((src / "robofly_hover.c").read_text()) == ()
    assert libm_calls((src / "mfi_hover.c").read_text()) == ("cos", "sin")


def test_a_call_is_found_and_fabs_is_not_one():
    assert libm_calls("y = FLAPSYM_FABS(x) + FLAPSYM_SQRT(x);") == ()
    assert libm_calls("y = FLAPSYM_EXP(x);") == ("exp",)


def test_a_diverging_flight_stops_the_regeneration(monkeypatch, tmp_path):
    """A controller whose flight diverges fails the run as a failed check does (nothing is written)."""
    from types import SimpleNamespace

    import pytest

    import flapsym.simulator.flights as flights
    from conftest import require_tool
    from flapsym.codegen.backends.hover_in_loop import emit
    from flapsym.codegen.pipeline import Context, VerificationFailed
    from flapsym.runtime import locations
    from flapsym.runtime.models import model
    from flapsym.runtime.vehicle_files import load

    require_tool("gcc", "gcc")

    def diverge(fs, *args, **kwargs):
        for f in fs:
            f.failure = "|position error| = 10 m > 1 m"
        return fs

    monkeypatch.setattr(flights, "fly_all", diverge)
    ctl = SimpleNamespace(key="mfi", paper="schenato2003", vehicle=load(model("schenato2003").default_vehicle))
    library = SimpleNamespace(controllers=(ctl,), directory=generated_c_tree(None))
    with pytest.raises(VerificationFailed, match="mfi: the hover with its generated controller diverged"):
        emit(tmp_path, Context(catalogues={}), c=library, casadi=locations.default_output() / "casadi")
    assert list(tmp_path.iterdir()) == []
