"""
Modes of the baseline
=====================

The paper's Table 1 rotor in vacuo in ground contact: its labelled modes about the zero state
in multiblade coordinates, frequency against the interblade stiffness omega_h.
"""

import matplotlib.pyplot as plt
import numpy as np

import rotorbody as rb

base = rb.RotorBodyParameters(lock_number=0.0)
stiffness = np.linspace(0.0, 0.8, 17)
sets = [rb.modes(base.replace(interblade_stiffness=float(w))) for w in stiffness]
fig, ax = plt.subplots()
for label in ("lag collective", "lag regressive", "lag progressive", "body roll"):
    ax.plot(stiffness, [s[label].frequency for s in sets], label=label)
ax.set_xlabel("interblade stiffness omega_h, per rev")
ax.set_ylabel("fixed-frame frequency, per rev")
ax.legend()
print(sets[0].to_xarray())
