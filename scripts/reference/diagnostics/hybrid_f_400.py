# Run from anywhere after run.sh; expects /work/ftref/proj/*.out.json, /work/ftref/*.reference.json (ref.py --outdir /work/ftref)
# and jo_check built at /work/ftref/jo_check (see README.md).
# Diagnostic: F level with the project's 400-term JO X^A,Y^A (via jo_check) in place of
# libstokes' 148/140-term tables; everything else (Ewald, far-field 2B, images, clamp) from ref.py.
import sys, json, subprocess, numpy as np
sys.path.insert(0, '/work/main/scripts/reference'); import ref
def solve_hybrid(case, n=400):
    cell = case['cell']
    pos = np.array([(p[0], 0, p[1]) for p in case['particles'] + case['fixed']])
    nm, nt = len(case['particles']), len(pos)
    M = ref.mobility(0, pos, cell, 0.5)
    pairs = ref.image_pairs(pos, cell, case['cutoff'])
    smin = 2 + case['xi_min']
    ss = [max(np.linalg.norm(d), smin) for _, _, d in pairs]
    out = subprocess.run(['/work/ftref/jo_check/target/release/jo_check', str(n), '-'],
                         input='\n'.join(repr(float(s)) for s in ss) + '\n', capture_output=True, text=True); assert out.returncode == 0, out.stderr[-500:]; out = out.stdout.split('\n')
    L = np.zeros((3 * nt, 3 * nt)); o = np.zeros(24)
    for (i, j, d), s, line in zip(pairs, ss, out):
        x11, x12, y11, y12 = map(float, line.split())
        ref.lib.ref_scalars(s, 148, ref.ptr(o))
        fx11, fx12, fy11, fy12 = o[20:24]
        e = d / np.linalg.norm(d); ee = np.outer(e, e); I = np.eye(3)
        A11 = (x11 - fx11) * ee + (y11 - fy11) * (I - ee)
        A12 = (x12 - fx12) * ee + (y12 - fy12) * (I - ee)
        a, b = slice(3 * i, 3 * i + 3), slice(3 * j, 3 * j + 3)
        L[a, a] += A11; L[b, b] += A11; L[a, b] += A12; L[b, a] += A12
    R = np.linalg.inv(M) + L
    vinf = np.zeros(3 * nt)
    for k in range(nt): vinf[3 * k + 2] = ref.gas_u(case['gas'], pos[k, 0], cell[0])
    F = np.zeros(3 * nm); F[2::3] = -1
    m = 3 * nm
    v = vinf[:m] + np.linalg.solve(R[:m, :m], F + R[:m, m:] @ vinf[m:])
    return v.reshape(nm, 3)[:, [0, 2]], min(np.linalg.norm(d) for _, _, d in pairs)
for name in sys.argv[1:]:
    case = json.load(open(f'/work/main/tests/core/data/rotation/{name}.case.json'))
    proj = np.array(json.load(open(f'/work/ftref/proj/{name}.out.json'))['velocities'])
    refd = np.array(json.load(open(f'/work/ftref/{name}.reference.json'))['f']['velocities'])
    v, smin = solve_hybrid(case)
    print(f"{name}: min s={smin!r}; hybrid(400-term JO) vs project: {np.abs(v-proj).max()/np.abs(proj).max():.2e}; "
          f"libstokes ref vs project: {np.abs(refd-proj).max()/np.abs(proj).max():.2e}")
