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
