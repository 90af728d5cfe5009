"""Numerics that know nothing of rotors: periodic interpolation (:mod:`.periodic`), exponential
time differencing (:mod:`.exponential`), Floquet analysis of linear periodic systems
(:mod:`.floquet`), modal identification (:mod:`.era`) and periodic orbits by harmonic balance
with pseudo-arclength continuation (:mod:`.harmonic_balance`)."""
