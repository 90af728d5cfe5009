"""Numerics that know nothing of rotors: periodic interpolation (:mod:`.periodic`), exponential
time differencing (:mod:`.exponential`) and Floquet analysis of linear periodic systems
(:mod:`.floquet`)."""
