"""The trims: the trimmed state and its helpers (:mod:`.state`), the hover equilibrium
(:mod:`.hover`), the propulsive trim in forward flight by periodic shooting
(:mod:`.propulsive`, :mod:`.marching`, :mod:`.shooting`), many at once (:mod:`.batched`),
continued in a parameter (:mod:`.continuation`), and the range of the quasi-steady
aerodynamics at a trim (:mod:`.validity`)."""
