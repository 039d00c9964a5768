"""The generated hover controller built for the host (simulator/host_controller.py): the double build is
the Python API's controller (the same C through _native) to the bit, the float build rounds its inputs to
float, bad calls are refused with their status, and a build is reused until a source changes."""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import require_tool
from flapsym.runtime.hover_controller import HoverController
from flapsym.runtime.models import model
from flapsym.runtime.vehicle_files import load
from flapsym.simulator.craft import craft
from flapsym.simulator.flights import fly_all
from flapsym.simulator.host_controller import BuiltController, build
from flapsym.simulator.hover import PERTURBATIONS, design
from flapsym.simulator.processor_in_loop import generated_c_tree
from flapsym.simulator.software_in_loop import GeneratedFlight


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    require_tool("gcc", "gcc")
    work = tmp_path_factory.mktemp("host-controller")
    return {single: build(work, "robofly", single=single) for single in (False, True)}


def test_the_double_build_flies_as_the_python_apis_controller_to_the_bit(built):
    c = craft("doman2009", load(model("doman2009").default_vehicle))
    d = design(c)
    flights = [GeneratedFlight(c, d, PERTURBATIONS[0], 6, sample_rate=2000.0, controller=k)
               for k in (BuiltController(built[False]), HoverController("robofly"))]
    fly_all(flights)
    (t0, e0, *_), (t1, e1, *_) = (f.record() for f in flights)
    assert not any(f.failure for f in flights)
    assert np.array_equal(t0, t1) and np.array_equal(e0, e1)


def test_the_float_build_takes_and_gives_floats(built):
    k = BuiltController(built[True])
    assert k.real is np.float32 and BuiltController(built[False]).real is np.float64
    k.init()
    c = craft("doman2009", load(model("doman2009").default_vehicle))
    k.sample(0.0, c.x_hover)
    u, limited = k.update(0.0)
    assert u.shape == (len(c.u_hover),) and not limited
    assert np.all(u == u.astype(np.float32))  # every output a float
    # the hover inputs to float precision (the sample is the hover state itself)
    assert np.allclose(u, c.u_hover, rtol=1e-5, atol=1e-6 * np.max(np.abs(c.u_hover)))


def test_bad_calls_are_refused_with_their_status(built):
    k = BuiltController(built[False])
    with pytest.raises(RuntimeError, match="hover_update refused the call: status -"):
        k.update(0.0)  # uninitialised memory
    k.init()
    with pytest.raises(RuntimeError, match="hover_sample refused the call: status -"):
        k.sample(0.0, np.full(13, np.nan))
    with pytest.raises(RuntimeError, match="hover_update refused the call: status -"):
        k.update(0.0)  # no sample taken


def test_a_build_is_reused_until_a_source_changes(built, tmp_path):
    library = built[False]
    stamp = library.stat().st_mtime_ns
    assert build(library.parent, "robofly") == library and library.stat().st_mtime_ns == stamp
    tree = tmp_path / "c"
    shutil.copytree(generated_c_tree(None), tree)
    (tree / "src" / "robofly_hover.c").write_text((tree / "src" / "robofly_hover.c").read_text() + "\n/* changed */\n")
    assert build(library.parent, "robofly", tree) == library and library.stat().st_mtime_ns != stamp


def test_a_vehicle_without_a_controller_is_named(tmp_path):
    with pytest.raises(ValueError, match="no hover controller for vehicle 'hawkmoth'"):
        build(tmp_path, "hawkmoth")
