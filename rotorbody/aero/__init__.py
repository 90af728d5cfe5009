"""The aerodynamics: quasi-steady strip theory at the blade sections (:mod:`.strip_theory`), the
sections on the moving structure (:mod:`.sections`), the inflow models (:mod:`.inflow`) and the
aeroelastic system that joins them to the structure (:mod:`.aeroelastic_system`)."""
