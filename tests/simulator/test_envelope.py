"""A run that leaves its envelope stops saying what left it, by how much and the limit, with units."""
from __future__ import annotations

import numpy as np
import pytest

from flapsym.simulator import integrate
from flapsym.simulator.craft import FlightError


@pytest.mark.parametrize("what, row, value, said", [
    ("position", 0, 10.00004, "|position| = 10.00004 m, beyond the 10 m"),
    ("speed", 4, -250.0, "|speed| = 250 m/s, beyond the 100 m/s"),
    ("rate", 12, 2.5e4, "|rate| = 25000 rad/s, beyond the 10000 rad/s"),
])
def test_a_state_outside_the_envelope_is_named_with_its_units(what, row, value, said):
    x = np.zeros(13)
    x[6] = 1.0  # the unit quaternion
    integrate.check_envelope(x, 0.5)  # inside: nothing said
    x[row] = value
    with pytest.raises(FlightError, match=rf"the {what} left its envelope at t = 0\.5 s: " + said.replace("|", r"\|")):
        integrate.check_envelope(x, 0.5)
    assert integrate.outside_envelope(x[:, None])[0]
