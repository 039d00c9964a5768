"""flapsym: symbolic derivation, verification and code generation for flapping-wing micro air vehicles.

`flapsym.doman2009` and `flapsym.schenato2003` evaluate the models on NumPy arrays through the generated
C library; `flapsym.Vehicle` reads a vehicle file; `flapsym.simulate` flies a model's generated functions
(`flapsym.hover_design` gives its hover trim and LQR). The derivations (SymPy) are in
`flapsym.derivation`, the backends and the command line in `flapsym.codegen`. Importing this package
imports no SymPy.
"""
__version__ = "0.1.0"


def __getattr__(name):  # flapsym.Vehicle, flapsym.simulate without importing NumPy for `import flapsym`
    if name == "Vehicle":
        from flapsym.runtime.vehicle import Vehicle

        return Vehicle
    if name in ("simulate", "hover_design"):
        from flapsym.simulator import api

        return getattr(api, name)
    raise AttributeError(f"module 'flapsym' has no attribute {name!r}")
