#!/usr/bin/env python3
"""Independent reference velocities for stokesbed rotation cases, via RYUON libstokes.

Physics from libstokes (through libref.so, see ref_driver.c): Ewald-summed RPY mobility
(make_matrix_mob_ewald_3all), exact two-sphere resistance (twobody_[XY][ABC]_lub, Jeffrey &
Onishi lubrication form), far-field two-body part (scalar_minv_f / scalar_minv_ft), tensor
assembly (matrix_f_ij / matrix_ft_ij). Geometry loops and linear algebra here (numpy).

Units: a = 1, 6*pi*mu*a = 1 (lone-sphere mobility 1), torque in 6*pi*mu*a^2, Omega in U/a.
"""
import ctypes, json, math, os, sys
import numpy as np

LIB = os.environ.get("REF_LIB", "/work/ftref/build/libref.so")
lib = ctypes.CDLL(LIB)
dp = ctypes.POINTER(ctypes.c_double)
lib.ref_new.restype = ctypes.c_void_p
lib.ref_new.argtypes = [ctypes.c_int, ctypes.c_int] + [ctypes.c_double] * 5
lib.ref_free.argtypes = [ctypes.c_void_p]
lib.ref_info.argtypes = [ctypes.c_void_p, dp]
lib.ref_mobility.argtypes = [ctypes.c_void_p, dp, dp]
lib.ref_lub_pair.argtypes = [ctypes.c_int] + [ctypes.c_double] * 4 + [ctypes.c_int, dp]
lib.ref_scalars.argtypes = [ctypes.c_double, ctypes.c_int, dp]

NMAX = int(os.environ.get("REF_NMAX", "148"))   # JO coefficient order (libstokes tables: XA up to 148)
EWALD_EPS = float(os.environ.get("REF_EWALD_EPS", "1e-16"))


def ptr(a):
    return a.ctypes.data_as(dp)


def ewald_info(version, np_, cell, xi, eps=EWALD_EPS):
    h = lib.ref_new(version, np_, cell[0], cell[1], cell[2], xi, eps)
    out = np.zeros(10)
    lib.ref_info(h, ptr(out))
    lib.ref_free(h)
    return out


def mobility(version, pos, cell, xi, eps=EWALD_EPS):
    """Periodic RPY mobility M_inf (libstokes, Beenakker Ewald), n = 3N (F) or 6N (FT)."""
    npart = len(pos)
    h = lib.ref_new(version, npart, cell[0], cell[1], cell[2], xi, eps)
    n = npart * (3 if version == 0 else 6)
    mat = np.zeros(n * n)
    p = np.ascontiguousarray(np.asarray(pos, dtype=float).reshape(-1))
    lib.ref_mobility(h, ptr(p), ptr(mat))
    lib.ref_free(h)
    return mat.reshape(n, n)


def lub_pair(version, d, smin, nmax=NMAX):
    k = 6 if version == 0 else 12
    out = np.zeros(k * k)
    lib.ref_lub_pair(version, d[0], d[1], d[2], smin, nmax, ptr(out))
    return out.reshape(k, k)


def image_pairs(pos, cell, cutoff):
    """All (i, j, d) with i < j and image separation d = x_j + shift - x_i, |d| < cutoff."""
    pos = np.asarray(pos, float)
    L = np.asarray(cell, float)
    nimg = [int(math.ceil(cutoff / l)) + 1 for l in L]
    res = []
    for i in range(len(pos)):
        for j in range(i + 1, len(pos)):
            d0 = pos[j] - pos[i]
            d0 = d0 - L * np.round(d0 / L)
            for ix in range(-nimg[0], nimg[0] + 1):
                for iy in range(-nimg[1], nimg[1] + 1):
                    for iz in range(-nimg[2], nimg[2] + 1):
                        d = d0 + L * np.array([ix, iy, iz])
                        if np.linalg.norm(d) < cutoff:
                            res.append((i, j, d))
    return res


def lubrication(version, pos, cell, cutoff, smin, nmax=NMAX):
    k = 3 if version == 0 else 6
    n = len(pos) * k
    Lm = np.zeros((n, n))
    pairs = image_pairs(pos, cell, cutoff)
    for i, j, d in pairs:
        b = lub_pair(version, d, smin, nmax)
        idx = np.r_[i * k:(i + 1) * k, j * k:(j + 1) * k]
        Lm[np.ix_(idx, idx)] += b
    return Lm, pairs


def gas_u(gas, x, L1):
    kind = gas.get("kind", "none")
    if kind == "none":
        return 0.0
    if kind == "uniform":
        return gas["u"]
    if kind == "spout":
        xw = x % L1
        return gas["u"] if abs(xw - 0.5 * L1) < 0.5 * gas["width"] else 0.0
    raise ValueError(kind)


def solve(case, version, xi, nmax=NMAX, mob=None):
    cell = case["cell"]
    mobile = [(p[0], 0.0, p[1]) for p in case["particles"]]
    fixed = [(p[0], 0.0, p[1]) for p in case.get("fixed", [])]
    pos = np.array(mobile + fixed, float)
    nm, nt = len(mobile), len(pos)
    k = 3 if version == 0 else 6
    if mob is None:
        mob = mobility(version, pos, cell, xi)
    Rinf = np.linalg.inv(mob)
    Rinf = 0.5 * (Rinf + Rinf.T)
    smin = 2.0 + case["xi_min"]
    Lm, pairs = lubrication(version, pos, cell, case["cutoff"], smin, nmax)
    R = Rinf + Lm
    vinf = np.zeros(nt * k)
    for a in range(nt):
        vinf[a * k + 2] = gas_u(case.get("gas", {"kind": "none"}), pos[a, 0], cell[0])
    F = np.zeros(nm * k)
    F[2::k] = -1.0
    m = nm * k
    rhs = F + R[:m, m:] @ vinf[m:]
    v = vinf[:m] + np.linalg.solve(R[:m, :m], rhs)
    v = v.reshape(nm, k)
    return v, len(pairs), mob


def main():
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("cases", nargs="+")
    ap.add_argument("--xi", type=float, default=0.5)
    ap.add_argument("--xi2", type=float, default=0.35, help="second splitting parameter (check)")
    ap.add_argument("--outdir", default=None)
    args = ap.parse_args()
    commit = open("/work/ftref/build/libstokes.commit").read().strip() \
        if os.path.exists("/work/ftref/build/libstokes.commit") else "unknown"
    for path in args.cases:
        case = json.load(open(path))
        name = os.path.basename(path).replace(".case.json", "")
        vft, npairs, mft = solve(case, 1, args.xi)
        vf, _, mf = solve(case, 0, args.xi)
        # Ewald check with a second splitting parameter
        cell = case["cell"]
        pos = np.array([(p[0], 0.0, p[1]) for p in case["particles"] + case.get("fixed", [])])
        mft2 = mobility(1, pos, cell, args.xi2)
        dM = np.abs(mft2 - mft).max()
        vft2, _, _ = solve(case, 1, args.xi2, mob=mft2)
        dV2 = np.abs(vft2 - vft).max()
        # JO order check
        vft_n, _, _ = solve(case, 1, args.xi, nmax=100, mob=mft)
        dVn = np.abs(vft_n - vft).max()
        U_ft = vft[:, [0, 2]]
        U_f = vf[:, [0, 2]]
        umax = np.abs(U_ft).max()
        rot = np.abs(U_ft - U_f).max() / np.abs(U_f).max()
        print(f"{name}: N={len(case['particles'])}+{len(case.get('fixed', []))} pairs={npairs} "
              f"max|U|={umax:.6g} max|Uft-Uf|/max|Uf|={rot:.3e} max|Oy|={np.abs(vft[:,4]).max():.3e} "
              f"Ewald dM(xi {args.xi} vs {args.xi2})={dM:.2e} dU={dV2:.2e} dU(nmax148 vs 100)={dVn:.2e} "
              f"|Uy|,|Ox|,|Oz| max={np.abs(vft[:, [1, 3, 5]]).max():.1e}", flush=True)
        out = {
            "source": f"libstokes {commit} (kichiki/libstokes, RYUON): make_matrix_mob_ewald_3all, "
                      f"twobody_[XY][ABC]_lub + twobody_scale (JO lub form, nmax={NMAX} capped per table), scalar_minv_f/ft, "
                      f"matrix_f_ij/matrix_ft_ij; driver scripts/reference/ref.py",
            "case": name,
            "ft": {"velocities": [[float(a), float(b)] for a, b in U_ft],
                   "omega": [float(o) for o in vft[:, 4]]},
            "f": {"velocities": [[float(a), float(b)] for a, b in U_f]},
            "notes": (f"a=1, 6 pi mu a=1, Omega in U/a, Omega_y right-handed about +y. "
                      f"Ewald xi={args.xi} eps={EWALD_EPS}; max |dM| vs xi={args.xi2}: {dM:.2e}, "
                      f"max |dU_FT|: {dV2:.2e}. Lubrication over all image pairs (incl. y images) "
                      f"with |d|<{case['cutoff']}, no self-image lubrication, s clamped to 2+xi_min; "
                      f"{npairs} image pairs. max|U_FT-U_F|/max|U_F| = {rot:.3e}; "
                      f"max |dU_FT| JO nmax {NMAX} vs 100: {dVn:.2e}. Accuracy is limited by libstokes' "
                      f"Jeffrey-Onishi coefficient tables (lubrication form truncated at m<148 XA, 140 YA, "
                      f"130 YB, 150 XC/YC): near-contact scalars are off by ~1e-5 absolute, which moves "
                      f"velocities of cases with near-contact pairs by up to ~4e-5 max|U| (measured at the "
                      f"F level against a 400-term JO sum); cases without pairs closer than s=2.1 are "
                      f"accurate to ~1e-10."),
        }
        if args.outdir:
            with open(os.path.join(args.outdir, name + ".reference.json"), "w") as fh:
                fh.write(json.dumps(out, indent=1, default=repr))
                fh.write("\n")


if __name__ == "__main__":
    main()
