"""
A hover trim
============

The hover equilibrium with thrust in ground contact (Peters-He inflow): the collective pitch,
the blades' coning and lag, and the inflow states.
"""

import rotorbody as rb

trim = rb.analysis.trim(rb.RotorBodyParameters(), "ground")
print(f"collective {trim.controls.collective:.5f} rad, inflow {trim.uniform_inflow:.5f}")
print(dict(zip(trim.coordinate_names(), trim.q[0].round(5), strict=True)))
