"""The stress-strain curve of the built-in scene (Case 1, v0 = 100 mm/s,
linear start) from Python, plotted with matplotlib.

Run: python examples/plot_curve.py [OUT.png]   (needs matplotlib)
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import hfdem

curve, summary = hfdem.run({"loading": {"velocity": 100.0, "initial": "linear"}})
plt.plot(curve["strain"] * 1e3, curve["stress"])
plt.xlabel("strain (1e-3)")
plt.ylabel("stress (MPa)")
plt.title(f"Case 1, v0 = 100 mm/s: strength {summary['peak_stress']:.1f} MPa")
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "curve.png", dpi=100)
