#!/usr/bin/env python3
"""Runs the thesis's and the article's cases with the `stokesbed` CLI and writes
docs/REPRODUCTION.md: each claim, our figure beside it, the command, and whether it holds.
Usage: python3 scripts/reproduce.py [--jobs 2] [--scale 1.0] [--reuse]
(scale shortens every run; --reuse keeps runs already finished in target/reproduce/)"""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# STOKESBED_BIN: a copied binary, so that rebuilding during a long run does not change it.
BIN = os.environ.get("STOKESBED_BIN", os.path.join(ROOT, "target", "release", "stokesbed"))
OUT = os.path.join(ROOT, "target", "reproduce")


def run_case(name, scene, until, sets, reuse=False):
    out = os.path.join(OUT, name)
    cmd = [BIN, "run", scene, "--until", str(until), "--out", out] + [a for s in sets for a in ("--set", s)]
    done = os.path.join(out, "summary.json")
    shown = "stokesbed run " + scene + f" --until {until:g}" + "".join(f" --set {s}" for s in sets)
    failed = os.path.join(out, "failed.txt")
    if reuse and os.path.exists(failed):
        return name, {"error": open(failed).read(), "cmd": shown}
    if not (reuse and os.path.exists(done) and json.load(open(done)).get("t", 0) >= until - 1e-9):
        run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if run.returncode != 0:
            # A refused or failed run is a result too (e.g. RK4's stability limit): keep its error.
            error = (run.stderr.strip().splitlines() or ["exit %d" % run.returncode])[-1]
            os.makedirs(out, exist_ok=True)
            open(failed, "w").write(error)
            return name, {"error": error, "cmd": shown}
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    return name, {"summary": summary, "rows": rows, "cmd": shown}


# The article's cell (17.5 × 2 × 50, 100 spheres over 5 fixed ones); the FCC presets double its
# width and height (their scene descriptions say why).
ARTICLE_CELL = ["cell=[17.5,2,50]", "mobile.random.count=100",
                "fixed=[[1.75,1],[5.25,1],[8.75,1],[12.25,1],[15.75,1]]"]


def FCC_CHOICES(u, eps):
    """(case suffix, --set values) of the FCC modelling choices tried in the article's cell."""
    return [
        ("-thesis", ["fidelity.stepper=thesis-exponential"]),
        ("-be", []),
        ("-rk4", ["fidelity.stepper=rk4", "dt=0.02"]),
        ("-xi", ["fidelity.xi_min=0.01"]),
        ("-cut8", ["fidelity.lubrication_cutoff=8"]),
        ("-interstitial", [f"gas.u={u / eps:.3g}"]),
    ]


FCC_CHOICE_NAMES = {
    "": "backward Euler, the preset's cell 35 × 2 × 100 (200 spheres)",
    "-thesis": "thesis stepper",
    "-be": "backward Euler, full R",
    "-rk4": "RK4, full R, dt 0.02",
    "-xi": "backward Euler, ξ_min 0.01",
    "-cut8": "backward Euler, lubrication cutoff 8",
    "-interstitial": "backward Euler, gas at u*/ε (interstitial)",
}


def col(rows, key, t_from=0.0):
    return [float(r[key]) for r in rows if float(r["t"]) >= t_from]


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--reuse", action="store_true", help="keep finished runs in target/reproduce/")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "--locked"], cwd=ROOT, check=True)
    voids = void_table()
    T = lambda t: max(20.0, round(t * args.scale))
    cases = {}
    for st in (1, 10, 100):
        cases[f"sed-st{st}"] = ("sedimentation", T(300), [f"st={st}"])
    for u in (0.1, 0.15, 0.2, 0.3):
        cases[f"bub-u{u}"] = ("bubbling", T(1000), [f"gas.u={u}"])
    for st in (1, 3, 30, 100):
        cases[f"bub-st{st}"] = ("bubbling", T(1000), [f"st={st}"])
    cases["channeling"] = ("channeling", T(1000), [])
    cases["slug-u0.3"] = ("slugging", T(1000), [])
    for u in (0.3, 0.6, 1.0, 1.3):
        cases[f"spout-u{u}"] = ("spouted-bed", T(600), [f"gas.u={u}"])
    cases["mixed-cohesive"] = ("mixed-cohesive", T(1000), [])
    cases["mixed-control"] = ("mixed-cohesive", T(1000), ["cohesion=null"])
    cases["mixed-y-images"] = ("mixed-cohesive", T(1000), ["cohesion.y_images=true"])
    cases["cohesive-sedimentation"] = ("cohesive-sedimentation", T(1000), [])
    for name in ("fcc-riser", "fcc-distributor-031", "fcc-distributor-021"):
        cases[name] = (name, T(1000), [])
    # In the article's cell: the article integrates eq (1) on the full R (RK4, refused here at
    # h·λ_max/St = 3.1): backward Euler on the full R (the default) against the thesis stepper
    # (R replaced by I), then each other choice the article leaves open, one at a time.
    for name, eps in (("fcc-distributor-031", 0.55), ("fcc-distributor-021", 0.49)):
        u = {"fcc-distributor-031": 0.31, "fcc-distributor-021": 0.21}[name]
        be = "fidelity.stepper=backward-euler"
        for tag, sets in FCC_CHOICES(u, eps):
            cases[name + tag] = (name, T(1000), ARTICLE_CELL + (sets if tag in ("-rk4", "-thesis") else [be] + sets))
    res = {}
    with cf.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run_case, n, *c, args.reuse) for n, c in cases.items()]
        for fut in cf.as_completed(futures):
            name, r = fut.result()
            res[name] = r
            print("done", name, flush=True)
    write_doc(res, args.scale, voids)


def densest_slab(path, width):
    """(z0, 1 − VF) of the `width`-tall slab of the time-averaged profile with the most solid."""
    with open(path) as f:
        prof = [(float(r["z"]), float(r["vf_mean"])) for r in csv.DictReader(f)]
    dz = prof[1][0] - prof[0][0]
    k = max(1, round(width / dz))
    best = max(range(len(prof) - k + 1), key=lambda i: sum(v for _, v in prof[i:i + k]))
    return prof[best][0] - dz / 2, 1 - sum(v for _, v in prof[best:best + k]) / k


def void_table():
    """The void detector's calibration (tests/core/voids.rs, `error_table`): one line per D."""
    out = subprocess.run(["cargo", "test", "--release", "--locked", "--test", "core", "voids::error_table", "--",
                          "--ignored", "--nocapture"], cwd=ROOT, check=True, capture_output=True, text=True).stdout
    rows = {}
    for line in out.splitlines():
        if line.startswith("D ") and "| mean" in line:
            d = float(line.split(":")[0][1:])
            tail = line.split("| mean")[1].split("worst")
            rows[d] = tuple(t.replace("two-phase", "").strip() for t in tail)
    return rows


REGIMES = [  # (case, preset, the thesis's or the article's regime, the label that agrees)
    ("sed-st10", "sedimentation", "settles, packed", "packed"),
    ("bub-u0.2", "bubbling", "bubbling", "bubbling"),
    ("channeling", "channeling", "channeling", "channeling"),
    ("slug-u0.3", "slugging", "slugging", "slugging"),
    ("spout-u1.0", "spouted-bed", "spouted bed", "spouting"),
    ("mixed-cohesive", "mixed-cohesive", "cohesive clusters", "agglomerated"),
    ("cohesive-sedimentation", "cohesive-sedimentation", "settles", "packed"),
    ("fcc-riser", "fcc-riser", "(article) riser: transport", "transport"),
    ("fcc-distributor-031", "fcc-distributor-031", "(article) bubbling", "bubbling"),
    ("fcc-distributor-021", "fcc-distributor-021", "(article) bubbling", "bubbling"),
]

MAPS = [  # (directory under assets/maps, title, what the thesis reports there)
    ("bubbling", "St × u* over the distributor (bubbling family)",
     "the thesis: at St 10 the bed is fixed at u* 0.1 and bubbles at 0.15–0.3 (fig. 3.2.7); channeling below St 1 (§3.2). "
     "A sphere relaxes to its drag over St time units, so in the top rows (St of the order of the runs' 500 "
     "or more) the bed has not come to rest even without gas, and a label there describes the transient"),
    ("slugging", "St × u* without fixed spheres (slugging family)",
     "the thesis: a slug cycles the cell at u* 0.3–0.6, St 15 (§3.3). Without fixed spheres the cell has no "
     "floor and a uniform gas only shifts the frame (U0 = u* + R⁻¹F, docs/MODEL.md §Fixed particles), so "
     "below transport (u* above the suspension's hindered settling velocity: a net upward flux) a row should "
     "carry one label: where it does not, the runs differ only by rounding, amplified by the chaotic "
     "dynamics, which shows how robust a label is"),
    ("spout", "spout u* × spout width (spouted-bed family)",
     "the thesis: a spout with circulation for u* 0.2–1.3 in a 3.5-wide band at St 10 (§3.4). Both maps run "
     "the preset's St 30 (§Steppers has the thesis's St 10 point)"),
    ("cohesion", "cohesion F_max × u* (all spheres cohesive, St 10)",
     "the thesis: cohesion suppresses fluidization (§3.5); the model's Geldart C. The `agglomerated` label counts "
     "contact clusters, which dense beds form without cohesion too (docs/REGIMES.md, row 4), so its cells at small "
     "F_max may be dense beds rather than agglomerates; F_max = 0 (no force) is never `agglomerated`"),
]


# Each family's maps: backward Euler on the full R (the presets' stepper) in assets/maps/NAME, the
# thesis stepper beside it in assets/maps/NAME-thesis (assets/maps/README.md).
MAP_STEPPERS = [("", "backward Euler (the presets' stepper)"), ("-thesis", "the thesis stepper")]


def map_paragraph(name, title, thesis):
    """Where the labels change on a family's shipped maps, from assets/maps/NAME[-thesis]/map.json."""
    lines = [f"### {title}\n", f"{thesis[0].upper()}{thesis[1:]}.\n"]
    for suffix, stepper in MAP_STEPPERS:
        d = name + suffix
        path = os.path.join(ROOT, "assets", "maps", d, "map.json")
        if not os.path.exists(path):
            lines.append(f"With {stepper}: not made yet (`scripts/maps.sh {name}`).\n")
            continue
        with open(path) as f:
            m = json.load(f)
        (xa, ya) = m["axes"][0], m["axes"][1]
        by = {}
        for p in m["points"]:
            by[(float(p["params"][xa["key"]]), float(p["params"][ya["key"]]))] = p
        xs, ys = [float(v) for v in xa["values"]], [float(v) for v in ya["values"]]
        rows = []
        for y in ys:
            labels = [by.get((x, y), {}).get("label", "—") for x in xs]
            runs, prev = [], None
            for x, lab in zip(xs, labels):
                if lab != prev:
                    runs.append(f"{lab} from {x:g}")
                    prev = lab
            rows.append(f"- {ya['key']} {y:g}: " + ", ".join(runs))
        agree = [p["agreement"] for p in m["points"] if p.get("agreement") is not None]
        lines += [f"![{d} map](../assets/maps/{d}/map.png)\n",
                  f"With {stepper}: labels along {xa['key']} (the label of each point's second half, majority "
                  f"over its seeds; mean agreement {mean(agree):.2f}).\n"] + rows + [""]
    return lines


KEPT = "<!-- Sections below are not generated by scripts/reproduce.py, which keeps them. -->"


def write_doc(res, scale, voids):
    lines = []
    add = lines.append
    half = lambda r: float(r["rows"][-1]["t"]) / 2

    def late(name, key):
        """Mean of column `key` over the second half of run `name`."""
        return mean(col(res[name]["rows"], key, half(res[name])))

    def energy_height(names, labels):
        """Late means of E and h for each run, and the "E: …<br>h: …" cell that shows them."""
        ke = [late(n, "kinetic_energy") for n in names]
        hh = [late(n, "com_height") for n in names]
        cell = ("E: " + ", ".join(f"{x}: {e:.3f}" for x, e in zip(labels, ke)) +
                "<br>h: " + ", ".join(f"{x}: {v:.1f}" for x, v in zip(labels, hh)))
        return ke, hh, cell
    s = lambda n: res[n]["summary"]
    def verdict(ok):
        return "holds" if ok else "**does not hold**"
    def cmds(*names):
        return "<br>".join(f"`{res[n]['cmd']}`" for n in names)

    add("# Reproduction of the thesis's and the article's claims\n")
    add("Generated by `python3 scripts/reproduce.py` (each preset's defaults: full SD, tabulated far field, "
        f"backward Euler on the full R, docs/MODEL.md §Which stepper is the default; seed 1, run-length scale {scale:g}); "
        "raw output in `target/reproduce/`. "
        "Means are over the second half of each run unless stated. One seed per case: differences "
        "smaller than the run-to-run scatter (std columns) are not significant.\n")
    add("| claim (thesis / article) | ours | command | verdict |")
    add("|---|---|---|---|")

    # 1. sedimentation slows with St
    def settle_time(n):
        h = col(res[n]["rows"], "com_height")
        t = col(res[n]["rows"], "t")
        final = mean(h[-max(1, len(h) // 10):])
        h0 = h[0]
        for ti, hi in zip(t, h):
            if hi - final <= 0.1 * (h0 - final):
                return ti
        return float("nan")
    ts = [settle_time(f"sed-st{st}") for st in (1, 10, 100)]
    add(f"| Sedimentation slows as St grows (§3.1, fig. 3.1.3) | time to 90 % of the fall of h: "
        f"St 1: {ts[0]:.0f}, St 10: {ts[1]:.0f}, St 100: {ts[2]:.0f} | {cmds('sed-st1', 'sed-st10', 'sed-st100')} | "
        f"{verdict(ts[0] < ts[1] < ts[2])} |")
    # 2. velocity spread rises then falls
    r = res["sed-st10"]["rows"]
    sz = col(r, "std_speed")
    peak = max(sz)
    add(f"| Velocity spread rises from 0, peaks, then falls as the bed settles (fig. 3.1.2) | std|u|: start "
        f"{sz[0]:.3f}, peak {peak:.3f} at t = {float(r[sz.index(peak)]['t']):.0f}, end {sz[-1]:.3f} | {cmds('sed-st10')} | "
        f"{verdict(sz[0] < 0.2 * peak and sz[-1] < 0.5 * peak)} |")
    # 3. channeling
    c = s("channeling")["regime"]
    ev = c["evidence"]
    add(f"| Channeling at St 0.5, u* 0.15 (fig. 3.2.1) | regime `{c['label']}`, agreement {c['agreement']:.2f} "
        f"(bed area fraction {ev['bed_fraction']:.2f}, column contrast {ev['channel']:.2f}; docs/REGIMES.md) | "
        f"{cmds('channeling')} | {verdict(c['label'] == 'channeling' and c['agreement'] >= 2 / 3)} |")
    # 4. bubbles at St 10 u* 0.2
    b = s("bub-u0.2")
    add(f"| Bubbles form at St 10, u* 0.2 (fig. 3.2.2) | voids tracked: {b['bubble_diameter']['count']}, mean "
        f"equivalent diameter {b['bubble_diameter']['mean']:.1f} radii, rise velocity "
        f"{b['bubble_rise_velocity']['mean']:.2f} | {cmds('bub-u0.2')} | {verdict(b['bubble_diameter']['count'] > 0)} |")
    # 5. KE and height rise with u*
    us = (0.1, 0.15, 0.2, 0.3)
    ke, hh, cell = energy_height([f"bub-u{u}" for u in us], us)
    add("| Kinetic energy and bed height rise with u* at St 10 (figs 3.2.16–17) | " + cell +
        f" | {cmds(*[f'bub-u{u}' for u in us])} | {verdict(all(a < b for a, b in zip(ke, ke[1:])) and all(a < b for a, b in zip(hh, hh[1:])))} |")
    # 6. KE peaks in St, height keeps rising
    sts = (1, 3, 10, 30, 100)
    names = [f"bub-st{x}" if x != 10 else "bub-u0.2" for x in sts]
    ke, hh, cell = energy_height(names, [f"St {x}" for x in sts])
    imax = ke.index(max(ke))
    add("| At u* 0.2 kinetic energy peaks in St while the height keeps rising (figs 3.2.14–15) | " + cell +
        f" | {cmds(*names)} | {verdict(0 < imax < len(sts) - 1 and all(a <= b for a, b in zip(hh, hh[1:])))} |")
    # 7. slug velocity
    sl = s("slug-u0.3")
    add(f"| Without fixed spheres a slug cycles the cell at ≈ 0.26 for u* 0.3, St 15 (§3.3) | slug velocity "
        f"{sl['slug_velocity']:.3f} (profile-peak tracking) | {cmds('slug-u0.3')} | "
        f"{verdict(abs(abs(sl['slug_velocity']) - 0.26) < 0.08)} |")
    # 8. spouted bed
    us = (0.3, 0.6, 1.0, 1.3)
    ke, hh, cell = energy_height([f"spout-u{u}" for u in us], us)
    add("| Spouted bed: height and kinetic energy rise with u* (figs 3.4.4–5) | " + cell +
        f" | {cmds(*[f'spout-u{u}' for u in us])} | {verdict(ke[0] < ke[-1] and hh[0] < hh[-1])} |")
    # 9. cohesion suppresses fluidization
    (kc, k0), (hc, h0), _ = energy_height(["mixed-cohesive", "mixed-control"], ["", ""])
    add(f"| Cohesion suppresses fluidization (§3.5, figs 3.5.7–8) | E {kc:.3f} vs {k0:.3f} without cohesion; h {hc:.1f} "
        f"vs {h0:.1f} | {cmds('mixed-cohesive', 'mixed-control')} | {verdict(kc < k0 and hc < h0)} |")
    # 10. FCC porosity
    # In the article's cell (ARTICLE_CELL), with the default stepper.
    p31, p21 = s("fcc-distributor-031-be")["porosity"]["mean"], s("fcc-distributor-021-be")["porosity"]["mean"]
    add(f"| FCC near the distributor: porosity 0.55 at u* 0.31 and 0.49 at u* 0.21 (article, its cell) | {p31:.2f} and {p21:.2f} "
        f"| {cmds('fcc-distributor-031-be', 'fcc-distributor-021-be')} | {verdict(abs(p31 - 0.55) < 0.05 and abs(p21 - 0.49) < 0.05)} |")
    d31, d21 = s("fcc-distributor-031-be")["bubble_diameter"]["mean"], s("fcc-distributor-021-be")["bubble_diameter"]["mean"]
    l31, l21 = s("fcc-distributor-031-be")["largest_void"]["mean"], s("fcc-distributor-021-be")["largest_void"]["mean"]
    add(f"| FCC bubble sizes ≈ 18 and 12 radii (article, its cell) | calibrated detector: mean void diameters {d31:.1f} and "
        f"{d21:.1f} radii, largest per record {l31:.1f} and {l21:.1f} | "
        f"{cmds('fcc-distributor-031-be', 'fcc-distributor-021-be')} | {verdict(abs(d31 - 18) < 4 and abs(d21 - 12) < 4)} |")
    # The same with the article's integrator, RK4 on the full R at a dt it is stable at.
    r31, r21 = s("fcc-distributor-031-rk4")["largest_void"]["mean"], s("fcc-distributor-021-rk4")["largest_void"]["mean"]
    m31, m21 = s("fcc-distributor-031-rk4")["bubble_diameter"]["mean"], s("fcc-distributor-021-rk4")["bubble_diameter"]["mean"]
    add(f"| FCC bubble sizes ≈ 18 and 12 radii (article), with the article's integrator (RK4 on the full R, dt 0.02; "
        f"§The FCC cases: which modelling choices the article's figures need) | largest void per record {r31:.1f} and {r21:.1f} radii (mean over all voids of 4 radii "
        f"and more {m31:.1f} and {m21:.1f}) | {cmds('fcc-distributor-031-rk4', 'fcc-distributor-021-rk4')} | "
        f"{verdict(abs(r31 / 18 - 1) < 0.1 and abs(r21 / 12 - 1) < 0.1)} (largest void, within 10 %) |")
    fr = s("fcc-riser")
    add(f"| FCC riser without fixed spheres, u* 1.53 (article) | mean E {fr['kinetic_energy']['mean']:.3f}, "
        f"h {fr['com_height']['mean']:.1f} | {cmds('fcc-riser')} | reported only |")
    add("\n## Regimes per preset\n")
    add("The label of each run's second half by majority of its 50-unit windows and the agreement (that "
        "label's share of them), from `summary.json`'s `regime` (docs/REGIMES.md). The thesis's regimes are held to "
        "agreement ≥ 2/3.\n")
    add("| preset | thesis / article | ours | agreement | windows of the second half | command |")
    add("|---|---|---|---|---|---|")
    for case, preset, theirs, want in REGIMES:
        g = s(case)["regime"]
        counts = ", ".join(f"{k} {v}" for k, v in sorted(g["evidence"]["counts"].items(), key=lambda kv: -kv[1]))
        ok = g["label"] == want and g["agreement"] >= 2 / 3
        add(f"| {preset} | {theirs} | `{g['label']}`{'' if ok else ' **(misses)**'} | {g['agreement']:.2f} | {counts} | {cmds(case)} |")
    add("\n## The FCC cases: which modelling choices the article's figures need\n")
    add("Porosity by two definitions over the slab z ∈ [2, 12] above the distributor (volume ε = 1 − VF, in-plane "
        "ε_A = 1 − area fraction; §Void detector and porosity definitions) and, from the time-averaged profile, the "
        "densest 10-radius slab (where the bed is); voids by the calibrated detector; the pressure drop's late mean "
        "(docs/MODEL.md §Fluidization curve). All but the first row run in the article's cell (17.5 × 2 × 50, 100 "
        "spheres over 5 fixed ones); the first is the preset as it ships. The thesis stepper replaces R "
        "by I in the relaxation; backward Euler and RK4 integrate eq (1) on the full R, as the article does (its "
        "RK4 is refused at the presets' dt 0.1, h·λ_max/St = 3.1, docs/MODEL.md §Time integration, and runs at dt "
        "0.02). Below the thesis and backward-Euler rows, one choice at a time is changed from backward Euler.\n")
    add("| case | article | choice | ε [2, 12] | ε_A [2, 12] | densest slab: z, ε | voids: mean, largest per record | pressure drop | regime |")
    add("|---|---|---|---|---|---|---|---|---|")
    for base, art in (("fcc-distributor-031", "ε 0.55, bubbles ≈ 18"), ("fcc-distributor-021", "ε 0.49, bubbles ≈ 12")):
        for tag, choice in FCC_CHOICE_NAMES.items():
            case = base + tag
            if "error" in res[case]:
                add(f"| {base} | {art} | {choice} | refused: {res[case]['error']} | | | | | |")
                continue
            sm = s(case)
            z0, eps = densest_slab(os.path.join(OUT, case, "profile.csv"), 10.0)
            add(f"| {base} | {art} | {choice} | {sm['porosity']['mean']:.2f} | {sm['porosity']['area_mean']:.2f} | "
                f"{z0:.0f}–{z0 + 10:.0f}, {eps:.2f} | {sm['bubble_diameter']['mean']:.1f}, {sm['largest_void']['mean']:.1f} | "
                f"{sm['pressure_drop']['late_mean']:.2f} | "
                f"`{sm['regime']['label']}` {sm['regime']['agreement']:.2f} |")
    add("\nCommands: " + ", ".join(f"`{res[b + t]['cmd']}`" for b in ("fcc-distributor-031", "fcc-distributor-021")
                                  for t in FCC_CHOICE_NAMES if t) + ".\n")
    big = {b + t: s(b + t)["largest_void"]["mean"] for b in ("fcc-distributor-031", "fcc-distributor-021")
           for t in FCC_CHOICE_NAMES}
    slab = {c: densest_slab(os.path.join(OUT, c, "profile.csv"), 10.0) for c in big}
    pct = lambda c, want: f"{100 * abs(big[c] / want - 1):.0f} %"
    add(f"Which choices matter, the largest void per record against the article's bubbles (18 and 12 radii): "
        f"**the stepper** first. The thesis stepper, which relaxes every sphere to the gas alone, spreads the bed and "
        f"keeps its voids small ({big['fcc-distributor-031-thesis']:.1f} and {big['fcc-distributor-021-thesis']:.1f}); on the "
        f"full R backward Euler gives {big['fcc-distributor-031-be']:.1f} and {big['fcc-distributor-021-be']:.1f}, "
        f"and the article's own integrator, RK4 on the full R at dt 0.02 (where h·λ_max/St stays under RK4's "
        f"2.79; at the presets' dt 0.1 it is refused at 3.1), {big['fcc-distributor-031-rk4']:.1f} and "
        f"{big['fcc-distributor-021-rk4']:.1f}: within {pct('fcc-distributor-031-rk4', 18)} and "
        f"{pct('fcc-distributor-021-rk4', 12)} of the article (backward Euler, first order and damping, gives "
        f"smaller voids than RK4 at both velocities). **ξ_min** matters at u* 0.21: 0.01 instead of 1e-4 lets the spheres part more easily and "
        f"gives {big['fcc-distributor-021-xi']:.1f} (at 0.31: {big['fcc-distributor-031-xi']:.1f}). **The "
        f"lubrication cutoff** 8 instead of 4 moves them by less ({big['fcc-distributor-031-cut8']:.1f}, "
        f"{big['fcc-distributor-021-cut8']:.1f}). **The frame of the gas velocity**: the presets impose u* as the "
        f"gas velocity far from the spheres, in the frame of the fixed ones (docs/MODEL.md §Fixed particles); "
        f"reading the article's velocity as superficial and imposing the interstitial u*/ε instead overshoots "
        f"({big['fcc-distributor-031-interstitial']:.1f} and {big['fcc-distributor-021-interstitial']:.1f}, the beds "
        f"blown against the distributor's periodic image above), so the article's u* is the one the presets use. "
        f"The porosities hold under none of these choices. At u* 0.31 every full-R bed collects against the periodic "
        f"image of the distributor above (densest slab z {slab['fcc-distributor-031-rk4'][0]:.0f}–"
        f"{slab['fcc-distributor-031-rk4'][0] + 10:.0f}, ε {slab['fcc-distributor-031-rk4'][1]:.2f} with RK4 against the "
        f"article's 0.55), so over z ∈ [2, 12] the porosity is the freeboard's; the article, which reports the same "
        f"collecting for its 0.44 m/s case, shows its bed near the distributor. At u* 0.21 the densest slab stays at "
        f"ε {slab['fcc-distributor-021-rk4'][1]:.2f} (RK4) against 0.49: the article's bed is denser than any run "
        f"here, and the article does not say over which heights or times it averaged. So the porosity claims stay "
        f"\"does not hold\"; the bubble sizes hold with the article's integrator and not with the thesis stepper "
        f"(claims table above).\n")
    pd = {c: s(c)["pressure_drop"]["late_mean"] for c in big}
    add(f"**The cell.** In the article's cell the article's bubbles are slugs by the wall-bounded criterion "
        f"(d_b ≥ 0.6 of the 17.5 width, docs/REGIMES.md row 6), and at u* 0.31 the full-R bed is held by the "
        f"distributor's periodic image (pressure drop {pd['fcc-distributor-031-be']:.2f} with backward Euler): both "
        f"the cell's, not the regime's. The presets double the width and the height at the same St, u* and spheres "
        f"per unit width: there the bed stays free (pressure drop {pd['fcc-distributor-031']:.2f} and "
        f"{pd['fcc-distributor-021']:.2f}), its largest voids ({big['fcc-distributor-031']:.1f} and "
        f"{big['fcc-distributor-021']:.1f} radii) stay below 0.6 of its 35 width, and it reads "
        f"`{s('fcc-distributor-031')['regime']['label']}` and `{s('fcc-distributor-021')['regime']['label']}` "
        f"(docs/REGIMES.md §Label stability per preset for five seeds).\n")
    add("\n## Regime maps\n")
    add("Made by `scripts/maps.sh` (commands, fidelity and cost: assets/maps/README.md).\n")
    for name, title, thesis in MAPS:
        lines.extend(map_paragraph(name, title, thesis))
    add("\n## Void detector and porosity definitions\n")
    add("**Porosity** (src/stats/porosity.rs), over the slab z ∈ [base, base + 10], base = the top of the fixed spheres "
        "(z ∈ [2, 12] in the presets) or 0 without them, averaged over every record (the summary's `porosity`, not only "
        "the second half): volume ε = 1 − VF with VF the exact sphere–slab volume of mobile and fixed spheres over "
        "L1 · L2 · 10 (`mean`), and in-plane ε_A = 1 − A/(L1 · 10) with A the exact area of the unit disks in the band "
        "(`area_mean`); for whole spheres ε_A = 1 − 1.5 VF at L2 = 2.\n")
    add("**Voids** (src/stats/bubbles/): points of a 0.25-radius grid at least 1 + 1.5 radii from every centre are "
        "cores; 4-connected cores (periodic in x) are one void, which spans the width if its cores opened by 1.5 "
        "radii cover every column. Its size is two-phase (src/stats/bubbles/two_phase.rs): the region R of the cores "
        "and every point within 2.5 radii of a rim core (R's edge passes through the rim spheres' centres, so half of "
        "each rim sphere, its share of the dense phase, lies inside), the sphere area S_R inside it and the area "
        "fraction φ_d of the dense phase in the rows of R and 2 radii either side outside every void give the area "
        "|R| − S_R/φ_d, the room the missing spheres would take, and D = 2√(area/π). Voids under 4 radii, and those "
        "open to the freeboard, are dropped. Calibrated by tests/core/voids.rs (`error_table`, run by this script) on "
        "hexagonal packings (area fraction 0.5, 0.6, 0.75) and a random one (0.5) with a disk of diameter D cut out "
        "(the spheres whose centres lie in it removed), at three positions (one across the periodic boundary): error "
        "of the recovered diameter against D, mean over the 12 beds and worst single one, and the worst against the "
        "configuration's own two-phase size (the removed spheres over the bed's density: cuts of somewhat different D "
        "remove the same spheres, so the configuration does not fix D):\n")
    ds = [d for d in sorted(voids) if d >= 6]
    add("| D (radii) | " + " | ".join(f"{d:g}" for d in ds) + " |")
    add("|---|" + "---|" * len(ds))
    add("| mean error against D | " + " | ".join(voids[d][0] for d in ds) + " |")
    add("| worst against D | " + " | ".join(voids[d][1] for d in ds) + " |")
    add("| worst against the two-phase size | " + " | ".join(voids[d][2] for d in ds) + " |\n")
    add("Before, the free area between the spheres (the cores opened by 1.5 radii) was the void's area: it misses "
        "the cusps between the rim spheres, the more the denser the bed: a D = 6 void read up to 19 % small at area "
        "fraction 0.75 (mean over the three positions −14 %), and against the two-phase size voids read about 10 % "
        "large at 0.5 and 12 % small at 0.75. Counting the missing spheres "
        "removes that bias; what remains at D = 6 is one sphere more or less inside R (about 4 are removed at 0.5). "
        "The test asserts each configuration within 10 % of its two-phase size from D = 8 on (16 % at D = 6), each "
        "bed's mean within 10 % and the mean over the beds within 5 % of D. "
        "`stokesbed run --out` writes voids.csv (all void diameters and the largest void per "
        "record, 1-radius bins) and summary.json's `largest_void`.")
    add("\n## Notes\n")
    add("- The thesis's stepper replaces R by I in the relaxation (a modelling choice, "
        "docs/MODEL.md §Modelling choices); the full-R steppers give other transients.")
    add("- Under the defaults (backward Euler on the full R) three of the thesis's trends that held under the thesis stepper do not (claims table above): at u* 0.2 the kinetic energy does not peak in St (flat from St 1 to 10 on three seeds, then falling), and the height barely changes up to St 10 (§Why the kinetic energy does not peak in St on the full R, below); the slug of the slugging preset travels faster than the thesis's 0.26 (§Why the slug travels faster on the full R, below, finds why in the runs); the cohesive mixture freezes (E ≈ 0) but its network stands higher than the bed without cohesion, held open and carried by the gas (docs/REGIMES.md, row 3). They are the full R's dynamics (neighbours locked by their films, docs/MODEL.md §Which stepper is the default), not tuned away; `--set fidelity.stepper=thesis-exponential` runs the thesis's stepper.")
    ky, hy = late("mixed-y-images", "kinetic_energy"), late("mixed-y-images", "com_height")
    add(f"- Cohesion acts between spheres in the plane only (`cohesion.y_images`, default false). With the "
        f"y-images too, each pair's force sums a column of images 2 radii apart, and the long-ranged "
        f"(1, 0.5, 0.05, 20) law of §3.5 then expands the bed instead: E {ky:.3f}, h {hy:.1f} against "
        f"{k0:.3f}, {h0:.1f} without cohesion ({cmds('mixed-y-images')}). The thesis's claim holds only "
        f"in-plane, which is why that is the default.")
    path = os.path.join(ROOT, "docs", "REPRODUCTION.md")
    # Sections below KEPT (the stepper comparison, from scripts/fidelity_labels.py --knob stepper)
    # are not generated here: they are carried over from the file as it is.
    kept = ""
    if os.path.exists(path):
        old = open(path).read()
        if KEPT in old:
            kept = old[old.index(KEPT):]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n" + ("\n" + kept if kept else ""))
    print("wrote docs/REPRODUCTION.md")


if __name__ == "__main__":
    sys.exit(main())
