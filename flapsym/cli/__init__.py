"""The command line (`flapsym`, `python -m flapsym`): it parses and prints; the work is the pipeline's
(flapsym.codegen.pipeline) and the simulator's."""
