"""
Forward-flight Floquet analysis
===============================

The propulsive trim at advance ratio 0.2 and the Floquet modes about it, in the root locus
plane (every plotted root is the mode its label names).
"""

import matplotlib.pyplot as plt

import rotorbody as rb

modes = rb.modes(rb.RotorBodyParameters(advance_ratio=0.2), "air")
fig, ax = plt.subplots()
for mode in modes.modes:
    ax.plot(mode.real, mode.frequency, "o")
    ax.annotate(mode.label, (mode.real, mode.frequency), fontsize=7)
ax.set_xlabel("Re s, per rev")
ax.set_ylabel("frequency, per rev")
print(f"controls {modes.trim.controls}, least stable Re s {modes.max_real:.4f}")
