"""Stability: the perturbation equations about a trim (:mod:`.perturbation`), modes in
multiblade coordinates (:mod:`.modes`, :mod:`.aeroelastic_modes`) and by Floquet analysis
(:mod:`.floquet_modes`), their labels (:mod:`.labels`), tracking along a sweep
(:mod:`.tracking`) and stability maps (:mod:`.stability_map`)."""
