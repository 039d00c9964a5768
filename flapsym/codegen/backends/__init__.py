"""The backends: one folder each (its printer, its templates, a README where it has more to say), each
registering an emitter with the pipeline. Adding a backend is adding its folder."""
