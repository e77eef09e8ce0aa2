#!/usr/bin/env python3
"""Sanity checks of the libstokes reference driver (see README.md)."""
import json, sys, os
import numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ref


def case(cell, particles, fixed=(), gas=None):
    return {"cell": cell, "particles": [list(p) for p in particles], "fixed": [list(p) for p in fixed],
            "gas": gas or {"kind": "none"}, "cutoff": 4.0, "xi_min": 1e-8}


print("1. lone sphere, cubic box L (Hasimoto 1959 to O(L^-3): 1 - 2.8372974794806/L + (4 pi/3)/L^3)")
for L in (20.0, 50.0, 100.0):
    c = case([L, L, L], [(L / 2, L / 2)])
    for xi in (2.0 / L * 3, 6.0 / L * 3):
        vft, _, _ = ref.solve(c, 1, xi)
        vf, _, _ = ref.solve(c, 0, xi)
        has = 1 - 2.8372974794806 / L + 4 * np.pi / 3 / L**3
        print(f"  L={L:5.0f} xi={xi:.3f}: Uz(FT)={vft[0,2]!r} Uz(F)={vf[0,2]!r} Ux={vft[0,0]:.1e} "
              f"Oy={vft[0,4]:.1e}  1+Uz-(Hasimoto) = {(-vft[0,2]) - has:.2e}")
c = case([17.5, 2.0, 50.0], [(8.0, 25.0)])
vft, _, _ = ref.solve(c, 1, 0.5)
print(f"  lone sphere in the thin 17.5 x 2 x 50 cell: Uz={vft[0,2]!r} Ux={vft[0,0]:.1e} Oy={vft[0,4]:.1e}")

print("3. two spheres, cubic box L=60")
L = 60.0
for label, p in (("far apart, side by side, d=20", [(20, 30), (40, 30)]),
                 ("far apart, oblique, d=(12,9)", [(24, 25.5), (36, 34.5)]),
                 ("side by side, gap 0.01", [(28.995, 30), (31.005, 30)]),
                 ("side by side, gap 1e-6", [(29.0 - 5e-7, 30), (31.0 + 5e-7, 30)]),
                 ("one above the other, gap 0.01", [(30, 28.995), (30, 31.005)])):
    c = case([L, L, L], p)
    vft, _, _ = ref.solve(c, 1, 0.2)
    vf, _, _ = ref.solve(c, 0, 0.2)
    d = np.abs(vft[:, [0, 2]] - vf[:, [0, 2]]).max()
    print(f"  {label}: FT U(left/lower)=({vft[0,0]:.10f},{vft[0,2]:.10f}) "
          f"U(right/upper)=({vft[1,0]:.10f},{vft[1,2]:.10f}) Oy=({vft[0,4]:+.6e},{vft[1,4]:+.6e}); "
          f"F Uz=({vf[0,2]:.10f},{vf[1,2]:.10f}); max|U_FT-U_F|={d:.2e}")

print("4. Ewald: M_inf (FT) of each case for several splitting parameters xi")
for path in sys.argv[1:]:
    cs = json.load(open(path))
    pos = np.array([(p[0], 0.0, p[1]) for p in cs["particles"] + cs.get("fixed", [])])
    ms = {xi: ref.mobility(1, pos, cs["cell"], xi) for xi in (0.2, 0.35, 0.5, 0.8)}
    base = ms[0.5]
    print(f"  {os.path.basename(path)}: " + ", ".join(
        f"max|M(xi={xi})-M(0.5)|={np.abs(m - base).max():.1e}" for xi, m in ms.items() if xi != 0.5))
