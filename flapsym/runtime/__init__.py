"""The runtime: what flapsym needs to evaluate and fly its models without SymPy. The numeric API
(points), the vehicle files and the Vehicle, domain validation, the registry of models, where inputs
and outputs live, and the figures' style. It imports no other layer of flapsym."""
