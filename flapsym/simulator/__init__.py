"""Flight simulation on the generated functions: the flapping vehicle's dynamics (generated/casadi/
<paper>_flight_dynamics.casadi) against its averaged counterpart, integrated interval by interval between
the wings' stroke reversals, never across a kink.

`vehicle.py` turns a vehicle file into the generated functions' inputs (through the generated
params_from_geometry and hover_trim), `integrate.py` holds the integrators, `open_loop.py` the averaging
measurement (item 4 of the flight issue), `hover.py` hover held through the generated allocation for
both papers (item 5) with `flights.py` flying it, `plots.py` the pictures (the report's flight
figures, codegen/backends/report/flight_figures.py, and `--plots`), `command.py` the `flapsym simulate` CLI."""
