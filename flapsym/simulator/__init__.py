"""Flight simulation on the generated functions of a directory (generated/casadi by default): the
flapping vehicle's dynamics (<model>_flight_dynamics.casadi) against its averaged counterpart, integrated
interval by interval between the wings' stroke reversals, never across a kink. What differs between
models comes from each model's flight description (flapsym.runtime.flight_description).

`craft.py` turns a vehicle file into the generated functions' inputs (through the generated
params_from_geometry and hover_trim), `integrate.py` holds the integrators, `open_loop.py` the averaging
measurement, `hover.py` hover held through the generated allocation with `flights.py` flying it,
`plots.py` the pictures (the report's flight figures, codegen/backends/report/flight_figures.py, and
`flapsym simulate --plots`); the command itself is flapsym/cli/simulate.py.

`processor_in_loop.py` closes a loop through C running as firmware on QEMU's Cortex-M4 (`firmware/`),
`firmware_measures.py` reads that firmware's sizes and worst-case stack from its build."""
