#!/usr/bin/env python3
"""Compare reference F-level velocities with the project's `stokesbed solve` output.
Usage: compare.py REF.json PROJECT_OUT.json"""
import json, sys
import numpy as np
ref = json.load(open(sys.argv[1]))
proj = json.load(open(sys.argv[2]))
uf = np.array(ref["f"]["velocities"]); up = np.array(proj["velocities"])
uft = np.array(ref["ft"]["velocities"])
d = np.abs(uf - up).max() / np.abs(up).max()
r = np.abs(uft - uf).max() / np.abs(uf).max()
i = np.unravel_index(np.abs(uf - up).argmax(), uf.shape)
print(f"{ref['case']}: F vs project max|dU|/max|U| = {d:.3e} (worst sphere {i[0]}, comp {'xz'[i[1]]}); "
      f"FT vs F max|dU|/max|U| = {r:.3e}")
