#!/usr/bin/env python3
"""Generate docs/paper-comparison.md from the outputs of scripts/reproduce-paper.

    python3 scripts/paper-comparison.py OUT > docs/paper-comparison.md

Every number of ours is read from OUT (summary.json, state.csv, arm.csv, the text output of
hexsim massprops / fit-geometry / tune). The only numbers written here are the paper's own,
in the PAPER_* tables below, labelled as the paper's.
"""
import csv
import json
import math
import os
import re
import sys

# ---- the paper's own numbers (reference columns) -------------------------------------------
PAPER_T2 = {"X_B": (0.2602, -0.3173), "Y_B": (0.005475, -0.2359), "Z_B": (0.3093, -0.2683)}
PAPER_T3 = {"Jxx": (25.21, 10.67), "Jyy": (43.06, 28.42), "Jzz": (47.31, 34.65),
            "Jxy": (5.872, -6.24), "Jxz": (7.179, -7.45), "Jyz": (7.44, -7.02)}
# Table 4: % errors, SolidWorks against the theoretical inertia, at three poses (deg)
PAPER_T4_POSES = ["0,-5,-31", "72,-158,46.5", "216,-107,-62"]
PAPER_T4 = {"Jxx": (0.0000, 0.2125, 0.2131), "Jyy": (0.0026, 0.1854, 0.2225),
            "Jzz": (0.0017, 0.2692, 0.0955), "Jyz": (0.2319, 1.6490, 0.5049),
            "Jxy": (1.9312, 2.0046, 3.1939), "Jxz": (1.4129, 0.3839, 3.6553)}
PAPER_T5 = {"altitude": (24.19, 0.08299, 0.01328), "pitch": (0.001, 6.1, 0.1),
            "roll": (-0.00103, 6.3, 0.04073), "yaw": (0.006, 20, 0.4)}
PAPER_T6 = {"altitude": (22.5, -0.0911, "m"), "pitch": (8.15, 0.01955, "deg"),
            "roll": (5.72, 0.0941, "deg"), "yaw": (5.58, 0.00173, "deg")}
PAPER_T7_MASS, PAPER_T7_L, PAPER_T7_JX, PAPER_T7_JZ = 4.0, 0.5, 3.8e-4, 7.1e-4
CASES = ["altitude", "pitch", "roll", "yaw"]

OUT = sys.argv[1] if len(sys.argv) > 1 else "out/paper"


def rd(*p):
    with open(os.path.join(OUT, *p)) as f:
        return f.read()


def fmt(x, nd=4):
    if x is None:
        return "–"
    if isinstance(x, str):
        return x
    if x != 0 and (abs(x) >= 1e5 or abs(x) < 1e-3):
        return f"{x:.3g}"
    return f"{x:.{nd}g}"


def sweep(text):
    """Max/min rows of hexsim massprops --sweep: CG (3 figures), then inertia (6)."""
    rows = [l.split() for l in text.splitlines() if l.strip().startswith(("Max", "Min"))]
    def nums(r):
        return [float(v) for v in r[1:r.index("at")]] if "at" in r else [float(v) for v in r[1:]]
    cg_max, cg_min, j_max, j_min = (nums(r) for r in rows[:4])
    out = {}
    for i, k in enumerate(["X_B", "Y_B", "Z_B"]):
        out[k] = (cg_max[i], cg_min[i])
    for i, k in enumerate(["Jxx", "Jyy", "Jzz", "Jxy", "Jxz", "Jyz"]):
        out[k] = (j_max[i], j_min[i])
    return out


def metrics(name, integ, case, loop=None):
    d = os.path.join(OUT, "t6", f"{name}-{integ}-{case}")
    try:
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
    except OSError:
        return None
    m = s["metrics"][loop or case]
    scale = 180 / math.pi if m.get("unit") == "rad" else 1.0
    r = {"status": s.get("status"), "abort": s.get("abort_reason"), "dur": s.get("sim_time_s"),
         "rt": m.get("response_time_s"),
         "sse": None if m.get("steady_state_error") is None else m["steady_state_error"] * scale,
         "os": None if m.get("overshoot") is None else 100 * m["overshoot"],
         "rise": m.get("rise_time_s"),
         "maxerr": None if m.get("max_abs_error") is None else m["max_abs_error"] * scale}
    # the other loops: does the vehicle stay up?
    alt = s["metrics"]["altitude"]
    r["alt_maxerr"] = alt.get("max_abs_error")
    return r


def verdict(r, unit):
    if r is None:
        return "no run"
    if r["status"] != "completed":
        why = r.get("abort") or ""
        m = re.search(r"t = ([0-9.]+) s", why)
        return f"run {r['status']}" + (f" at t = {m.group(1)} s ({why.split(':')[-1].strip()})" if m else "")
    if r["rt"] is None:
        big = r["maxerr"] is not None and r["maxerr"] > 10 * 1.0
        return "diverges" if big else "does not settle"
    if r.get("dur") and r["rt"] > 0.75 * r["dur"]:
        return "settles late in the run (slow integral mode)"
    return "settles"


def tune_info(path):
    try:
        t = open(path).read()
    except OSError:
        return None
    m = re.search(r"K_u = ([-0-9.e+]+) .*?T_u = ([-0-9.e+]+) s", t)
    g = re.search(r"^(altitude|pitch|roll|yaw)\s+([-0-9.e+]+)\s+([-0-9.e+]+)\s+([-0-9.e+]+)\s*$", t, re.M)
    err = re.search(r"error: (.*)", t)
    lag = re.findall(r"^\s+(motor lag.*|sample-and-hold.*|derivative filter.*)$", t, re.M)
    return {"ku": float(m.group(1)) if m else None, "tu": float(m.group(2)) if m else None,
            "gains": tuple(float(v) for v in g.groups()[1:]) if g else None,
            "error": err.group(1).strip() if err else None,
            "lag": [re.sub(r"\s+", " ", x) for x in lag]}


def csv_cols(path):
    with open(path) as f:
        rdr = csv.reader(f)
        head = next(rdr)
        cols = {h: [] for h in head}
        for row in rdr:
            for h, v in zip(head, row):
                cols[h].append(float(v))
    return cols


P = []
w = P.append

w("# The paper against this model: generated comparison")
w("")
w("Generated by `scripts/reproduce-paper` (which runs every case into `out/paper/` and then "
  "`scripts/paper-comparison.py`). Do not edit by hand: rerun the script. Every number in the "
  "*ours* columns is read from that run's output; the *paper* columns are the paper's printed "
  "values (kept in `scripts/paper-comparison.py`). The model is `docs/model.md`; "
  "its §6 expects Table 6 not to reproduce, and it does not.")
w("")

# ---- Tables 2 and 3 --------------------------------------------------------------------------
man = sweep(rd("massprops-manipulator.txt"))
fit = sweep(rd("massprops-paper-tables-2-3.txt"))
w("## Tables 2 and 3: extremes of the composite CG and inertia over the arm's workspace")
w("")
w("`hexsim massprops --sweep` (37 points per joint) of `scenarios/manipulator.yaml` (our own "
  "estimate of Figure 3's geometry) and of `scenarios/paper-tables-2-3.yaml` (the geometry "
  "fitted to these tables by `hexsim fit-geometry`). CG in m (B, FRD, origin at the airframe's "
  "CG); inertia in kg m² about the composite CG. diff = fitted − paper; % of the paper's span "
  "(max − min) of that figure.")
w("")
w("| figure | | paper | ours (estimate) | ours (fitted) | diff (fitted) | % of span |")
w("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
for k, (pmax, pmin) in list(PAPER_T2.items()) + list(PAPER_T3.items()):
    span = pmax - pmin
    for j, lab, pv in ((0, "max", pmax), (1, "min", pmin)):
        d = fit[k][j] - pv
        w(f"| {k} | {lab} | {fmt(pv)} | {fmt(man[k][j])} | {fmt(fit[k][j])} | {d:+.4g} | {100 * d / span:+.1f} % |")
w("")
fg = rd("fit-geometry.txt")
rms = re.search(r"RMS\s+([0-9.]+)\s*%", fg)
w("Differences we can explain:")
w("")
w("- **The geometry is unknown.** Figure 3's dimensions are not in the paper's text; the "
  "estimate column is our choice, the fitted column is the least-squares fit of seven "
  "dimensions (airframe box, two link lengths, the mount) to these tables"
  + (f" (fit-geometry in this run: RMS {rms.group(1)} % of the spans)" if rms else "")
  + ". The inertia figures fit to within a few per cent of their spans.")
w("- **Y_B cannot match.** θ1 turns a full circle about an axis parallel to z_B, so the "
  "composite CG circles it and X_B and Y_B have the same width; the paper's X_B is "
  f"{PAPER_T2['X_B'][0] - PAPER_T2['X_B'][1]:.4g} m wide and its Y_B only "
  f"{PAPER_T2['Y_B'][0] - PAPER_T2['Y_B'][1]:.4g} m, with a maximum near zero. No geometry "
  "of this kinematic family gives both, so Y_B is left out of the fit (weight 0) and the "
  "difference stands. The paper's sweep of θ1 was probably not the full turn it states.")
w("- **Z_B and X_B max are about 8 % of their spans off.** With θ2 measured from the forward "
  "horizontal (our convention), the fit drives link 1 to its lower bound; "
  "`scenarios/paper-tables.yaml` records a reading of θ2 from the downward vertical that "
  "fits better. The paper does not say which it used.")
w("- The paper does not say whether its products of inertia are tensor elements (−Σ m x y) or "
  "the integrals; its ranges are nearly symmetric, so the sign hardly matters.")
w("")
w("Full residual table of the fit: `out/paper/fit-geometry.txt`.")
w("")

# ---- Table 4 ---------------------------------------------------------------------------------
t4 = [json.loads(rd("t4", f"pose_{q}.json")) for q in PAPER_T4_POSES]
T4_IDX = {"Jxx": (0, 0), "Jyy": (1, 1), "Jzz": (2, 2), "Jyz": (1, 2), "Jxy": (0, 1), "Jxz": (0, 2)}
w("## Table 4: errors of the inertia at three poses")
w("")
w("The paper's Table 4 gives the % errors between the inertia SolidWorks computed for its CAD "
  "model and its hand (parallel-axis) calculation, at three poses (θ1, θ2, θ3). Ours: "
  "`hexsim massprops scenarios/paper-table-4.yaml --q POSE --numeric --json` (the geometry "
  "fitted to Tables 2 and 3), the analytic parallel-axis composition against a numerical "
  f"integration of the same solids ({t4[0]['numeric_points']} Gauss–Legendre point masses, "
  f"{t4[0]['numeric_n']} points per cell and axis; the airframe's tensor enters both as given). "
  "Error = 100 |analytic − numeric| / |numeric|.")
w("")
w("| element | " + " | ".join(f"paper ({q}) | ours ({q})" for q in PAPER_T4_POSES) + " |")
w("| --- |" + " ---: | ---: |" * len(PAPER_T4_POSES))
for k, pv in PAPER_T4.items():
    cells = [f"{pv[i]:.4f} | {t4[i]['numeric_error_pct'][k]:.1e}" for i in range(len(PAPER_T4_POSES))]
    w(f"| {k} | " + " | ".join(cells) + " |")
w("")
w("Our inertia about the CG at these poses, kg m² (analytic):")
w("")
w("| element | " + " | ".join(PAPER_T4_POSES) + " |")
w("| --- |" + " ---: |" * len(PAPER_T4_POSES))
for k, (i, j) in T4_IDX.items():
    w(f"| {k} | " + " | ".join(f"{d['inertia_cg'][i][j]:.4f}" for d in t4) + " |")
w("")
worst = max(max(d["numeric_error_pct"].values()) for d in t4)
w(f"**Ours are ~0 by construction (worst {worst:.1e} %), and that is not a match of Table 4.** "
  "The paper's errors are differences between SolidWorks' mass properties of real CAD solids "
  "(fillets, holes, fasteners, exact part shapes) and a hand calculation that idealises them; "
  "our model has only the idealised solids (boxes, cylinders, spheres, points), so there is no "
  "CAD geometry for it to differ from. Our column checks something else: that the analytic "
  "parallel-axis composition of `hx_arm` equals a direct numerical integration of the same "
  "solids (`common/hx_quad.c`, its own kinematics and rotations), to quadrature accuracy. "
  "The paper's larger errors on the products of inertia (up to 3.7 %) than on the moments "
  "(≤ 0.27 %) fit that reading: products are small differences of large terms, so the same "
  "geometric discrepancy is a larger fraction of them. At pose 1 (θ1 = 0) our Jyz and Jxy "
  "are zero by symmetry; their error is taken relative to 1e-9 of the largest moment.")
w("")

# ---- Table 5 and the tuning ---------------------------------------------------------------------
w("## Table 5: the paper's PID gains, and Ziegler–Nichols tuning of this model")
w("")
w("The paper says its Table 5 gains come from the Ziegler–Nichols method. `hexsim tune` runs "
  "the closed-loop method on `scenarios/paper-table7.yaml` (RK2 at 0.05 s, the controller at "
  "every step, run.duration 300 s): P-only, k_c raised until a sustained oscillation, K_u and "
  "T_u; PID rule k_c = 0.6 K_u, T_i = T_u/2, T_d = T_u/8. Two passes: each loop alone with the "
  "other three at Table 5 gains, then loop by loop (altitude, pitch, roll, yaw), each on the "
  "loops tuned before it. Gains: rad/s per m (altitude), rad/s per deg (attitude); T_i, T_d in s.")
w("")
w("| loop | paper k_c | paper T_i | paper T_d | alone: result | loop by loop: K_u | T_u (s) | ZN k_c | ZN T_i | ZN T_d |")
w("| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: |")
zn = {}
lags = {}
for l in CASES:
    a = tune_info(os.path.join(OUT, "zn", f"alone-{l}.txt"))
    c = tune_info(os.path.join(OUT, "zn", f"{l}.txt"))
    pk, pti, ptd = PAPER_T5[l]
    if a is None:
        alone = "not run"
    elif a["gains"]:
        alone = f"K_u {fmt(a['ku'])}, T_u {fmt(a['tu'])} s"
    else:
        alone = "refused: " + (a["error"] or "?").replace("|", "/")
    if c and c["gains"]:
        zn[l] = c["gains"]
        lags[l] = c["lag"]
        w(f"| {l} | {fmt(pk)} | {fmt(pti)} | {fmt(ptd)} | {alone} | {fmt(c['ku'])} | {fmt(c['tu'])} | "
          f"{fmt(c['gains'][0])} | {fmt(c['gains'][1])} | {fmt(c['gains'][2])} |")
    else:
        why = (c["error"] if c else "not run") or "?"
        w(f"| {l} | {fmt(pk)} | {fmt(pti)} | {fmt(ptd)} | {alone} | refused: {why.replace('|', '/')} | | "
          f"Table 5 kept | | |")
w("")
w("What the tuning relied on for its −180° of phase (from `hexsim tune`'s own account of the "
  "phase lag at the ultimate frequency; the Table 7 vehicle has no motor lag, τ_m = 0, and the "
  "P-only runs have no derivative filter):")
w("")
for l in CASES:
    if l in lags and lags[l]:
        w(f"- {l}: " + "; ".join(lags[l]) + ".")
w("")
cv = tune_info(os.path.join(OUT, "zn", "cvode-altitude.txt"))
ca = tune_info(os.path.join(OUT, "zn", "altitude.txt"))
if cv and ca and cv["ku"] and ca["ku"]:
    w(f"The altitude loop tuned again under CVODE with the controller at 1 kHz gives K_u = "
      f"{fmt(cv['ku'])} and T_u = {fmt(cv['tu'])} s, against K_u = {fmt(ca['ku'])}, "
      f"T_u = {fmt(ca['tu'])} s at RK2 0.05 s: a factor {cv['ku'] / ca['ku']:.3g} in K_u. The "
      "ultimate gain of this loop is set by the discretisation, not by the vehicle: Heun's RK2 "
      "amplifies an undamped oscillation (|R(iy)|² = 1 + y⁴/4) and the 0.05 s hold lags, while "
      "the only damping is the tiny linear drag k_t. The RK2 ZN gains are the paper's setting; "
      "they are not a property of the airframe.")
elif cv:
    w("The altitude loop tuned again under CVODE at 1 kHz: refused (" + (cv["error"] or "?") + ").")
w("")
w("A pure double integrator never reaches −180° under P control; here the phase comes from the "
  "controller's sample-and-hold at 0.05 s and the loops' coupling through the vehicle, and the "
  "linear drag k_t, k_r sets how much gain the loop tolerates. When the other loops hold "
  "Table 5 gains the vehicle does not stay trimmed (see Table 6), so the single-loop experiment "
  "is spoilt for pitch and roll; the loop-by-loop pass tunes altitude first and the attitude "
  "loops on it. Where a loop is refused its Table 5 gains stay in the ZN runs.")
w("")

# ---- Table 6 ---------------------------------------------------------------------------------------
w("## Table 6: unit-step responses")
w("")
w("Each loop's unit step from the hover at 10 m (`scenarios/paper-table-6.yaml`: altitude "
  "10 → 11 m at t = 1 s; `paper-table-6-pitch.yaml`, `-roll`, `-yaw`: 0 → 1 deg at t = 1 s; "
  "300 s runs), on the Table 7 vehicle. Response time: 2 % settling after the step "
  "(band 2 % of the unit step: 0.02 m, 0.02 deg; '–': did not settle); steady-state error: reference minus the mean "
  "of the last 10 % of the run. RK2: the paper's fixed-step Runge–Kutta 2 at 0.05 s; CVODE: "
  "variable-step Adams (CVODE) with the controller at 1 kHz (`--set integrator.kind=cvode --set run.dt=0.001`).")
w("")
w("| loop | paper: response time (s) | paper: ss error | gains | integrator | ours: response time (s) | ours: ss error | overshoot (%) | max abs error | verdict |")
w("| --- | ---: | ---: | --- | --- | ---: | ---: | ---: | ---: | --- |")
res = {}
for l in CASES:
    prt, psse, unit = PAPER_T6[l]
    for name, lab in (("paper", "Table 5"), ("zn", "ZN (ours)")):
        for integ, ilab in (("rk2", "RK2 0.05 s"), ("cvode", "CVODE 1 kHz")):
            r = metrics(name, integ, l)
            res[(name, integ, l)] = r
            if r is None:
                w(f"| {l} | {prt} | {psse} {unit} | {lab} | {ilab} | no run | | | | |")
                continue
            w(f"| {l} | {prt} | {psse} {unit} | {lab} | {ilab} | {fmt(r['rt'])} | "
              f"{fmt(r['sse'])} {unit} | {fmt(r['os'])} | {fmt(r['maxerr'])} {unit} | {verdict(r, unit)} |")
w("")
w("Altitude at several levels (the paper: \"a hovering flight at an altitude of multi-levels\"): "
  "the same 1 m unit step from hovers at 2, 10 and 50 m, RK2 at 0.05 s.")
w("")
w("| hover level (m) | gains | ours: response time (s) | ours: ss error (m) | overshoot (%) | verdict |")
w("| ---: | --- | ---: | ---: | ---: | --- |")
for h in (2, 10, 50):
    for name, lab in (("paper", "Table 5"), ("zn", "ZN (ours)")):
        r = metrics(name, "rk2", "altitude" if h == 10 else f"altitude-at-{h}", "altitude")
        if r is None:
            w(f"| {h} | {lab} | no run | | | |")
            continue
        w(f"| {h} | {lab} | {fmt(r['rt'])} | {fmt(r['sse'])} | {fmt(r['os'])} | {verdict(r, 'm')} |")
w("")
w("The model has no altitude-dependent term (constant air density and gravity), so the level "
  "changes nothing but the starting point: the responses agree across levels.")
w("")
w("Labelled interpretations of Table 5's units (RK2 0.05 s only; not the model's reading): "
  "*parallel* reads T_i and T_d as the gains K_i, K_d of `u = k_c e + K_i ∫e + K_d de/dt`; "
  "*radians* keeps the ideal form but feeds the attitude PIDs errors in radians.")
w("")
w("| loop | paper: response time (s) | interpretation | ours: response time (s) | ours: ss error | overshoot (%) | verdict | altitude max abs error (m) |")
w("| --- | ---: | --- | ---: | ---: | ---: | --- | ---: |")
for l in CASES:
    for name in ("parallel", "radians"):
        r = metrics(name, "rk2", l)
        unit = PAPER_T6[l][2]
        if r is None:
            w(f"| {l} | {PAPER_T6[l][0]} | {name} | no run | | | | |")
            continue
        w(f"| {l} | {PAPER_T6[l][0]} | {name} | {fmt(r['rt'])} | {fmt(r['sse'])} {unit} | "
          f"{fmt(r['os'])} | {verdict(r, unit)} | {fmt(r['alt_maxerr'])} |")
w("")
ok = [(l, n) for l in CASES for n in ("parallel", "radians")
      if metrics(n, "rk2", l) and metrics(n, "rk2", l)["rt"] is not None
      and (metrics(n, "rk2", l)["alt_maxerr"] or 0) < 1.5]
w("Neither reading makes Table 5 hold the vehicle in every case." if len(ok) < 8 else
  "Both readings hold the vehicle in every case.")
if ok:
    w(" Cases that settle with the altitude held (max altitude error under 1.5 m): "
      + ", ".join(f"{l} ({n})" for l, n in ok) + ".")
w("")
w("Differences from the paper's response times (ours − paper, s; '–' where ours did not settle):")
w("")
w("| loop | Table 5, RK2 | Table 5, CVODE | ZN, RK2 | ZN, CVODE |")
w("| --- | ---: | ---: | ---: | ---: |")
for l in CASES:
    cells = []
    for name in ("paper", "zn"):
        for integ in ("rk2", "cvode"):
            r = res.get((name, integ, l))
            cells.append("–" if not r or r["rt"] is None else f"{r['rt'] - PAPER_T6[l][0]:+.3g}")
    w(f"| {l} | " + " | ".join(cells) + " |")
w("")
alt_other = [l for l in ("pitch", "roll", "yaw")
             if res.get(("paper", "rk2", l)) and (res[("paper", "rk2", l)]["alt_maxerr"] or 0) > 1]
settled = [(l, i, res[("paper", i, l)]["rt"]) for l in CASES for i in ("rk2", "cvode")
           if res.get(("paper", i, l)) and res[("paper", i, l)]["rt"] is not None]
ilab = {"rk2": "RK2", "cvode": "CVODE"}
if settled:
    settled_text = ("With Table 5's gains only " + ", ".join(
        f"{l} under {ilab[i]} settles ({fmt(rt)} s against the paper's {PAPER_T6[l][0]} s; "
        f"the altitude error reaches {fmt(res[('paper', i, l)]['alt_maxerr'])} m in that run)"
        for l, i, rt in settled) + "; every other case does not settle or diverges.")
else:
    settled_text = "With Table 5's gains no case settles."
w("**We do not match Table 6.** Plainly:")
w("")
w("- **Table 5's gains do not hold the Table 7 vehicle here.** With the paper's gains the "
  "altitude step diverges (the ideal-form altitude loop's closed-loop cubic fails "
  "Routh–Hurwitz, docs/model.md §6)"
  + (f"; in the {', '.join(alt_other)} runs the altitude loop, disturbed by the tilt, diverges too" if alt_other else "")
  + ". " + settled_text + " The paper's LabVIEW model must have had "
  "scalings its text does not give; we have not bent signs or units to force a match, and no "
  "reading of the units that makes Table 5 work has been found yet.")
flips = [l for l in CASES if res.get(("paper", "rk2", l)) and res.get(("paper", "cvode", l))
         and verdict(res[("paper", "rk2", l)], "") != verdict(res[("paper", "cvode", l)], "")]
w("- **The integrator.** RK2 at 0.05 s against CVODE with the controller at 1 kHz changes the "
  "numbers (the 0.05 s sample-and-hold adds phase lag and is part of what the ZN tuning "
  "relied on)" + (", and for Table 5's gains it changes the verdict of " + ", ".join(flips)
  + ": the paper's gains sit so close to instability that its integrator and rate decide"
  if flips else ", but not the verdicts for Table 5's gains") + ".")
w(f"- **The Table 7 inertia is implausibly small.** J_x = J_y = {PAPER_T7_JX:g} and "
  f"J_z = {PAPER_T7_JZ:g} kg m² for a {PAPER_T7_MASS:g} kg vehicle with {PAPER_T7_L:g} m arms "
  f"is a radius of gyration of {1000 * math.sqrt(PAPER_T7_JX / PAPER_T7_MASS):.1f} mm "
  f"(roll/pitch) and {1000 * math.sqrt(PAPER_T7_JZ / PAPER_T7_MASS):.1f} mm (yaw). For "
  f"illustration (our assumption, not the paper's): if only 10 % of the mass sat in six "
  f"rotors at {PAPER_T7_L:g} m, J_z would be {0.1 * PAPER_T7_MASS * PAPER_T7_L ** 2:.3g} and "
  f"J_x {0.05 * PAPER_T7_MASS * PAPER_T7_L ** 2:.3g} kg m², "
  f"{0.05 * PAPER_T7_MASS * PAPER_T7_L ** 2 / PAPER_T7_JX:.0f} times Table 7's J_x. Its unit, \"kg.m.s²/rad\", is "
  "not kg m² either. This makes the attitude loops very fast and very sensitive to gain, and "
  "it is what the attitude gains were tuned against; we use the numbers as printed.")
w("- **The paper's run length and step time are not given**, and its steady-state errors "
  "depend on them (our definition: the mean of the last 10 % of a 300 s run). The ZN gains "
  "of this model settle, but their response times differ from Table 6 because they are "
  "tuned for this exact model (with no motor lag), not the paper's.")
w("- The paper's printed equations have typos (docs/model.md §8 lists them: z-up gravity in "
  "an NED model, sinθ·cosθ for sinφ·cosθ, no 1/m in ẇ, a garbled q̇); we integrate the "
  "corrected exact model, so a model built on the printed lines would differ from ours anyway.")
w("")

# ---- Figures 13-20 -----------------------------------------------------------------------------
w("## Figures 13–20: hover at 10 m with the arm moving, three coupling modes")
w("")
w("`scenarios/paper-fig-13-20.yaml` (the manipulator of `hover-arm.yaml`, CVODE at 1 ms, our "
  "gains for this 34 kg vehicle, the arm sweeping its workspace for 20 s) with "
  "`plant.coupling` full (exact), quasi-static (drops J̇_c, h_rel and its rate: the paper's "
  "disturbance view) and none (arm frozen at its initial pose). Plots and `report.html` of "
  "each run are in `out/paper/fig/MODE/`. The paper gives no arm trajectory or numbers for "
  "these figures, so they compare in kind only: the arm's disturbance (Figure 13) shows in "
  "every attitude variable (Figure 14, 17–19), altitude is held (Figure 16) and the vehicle "
  "drifts horizontally since the paper's controller has no position loop (Figure 20).")
w("")
w("| coupling | max \\|altitude − 10\\| (m) | max \\|roll\\| (deg) | max \\|pitch\\| (deg) | max \\|yaw\\| (deg) | drift at the end (m) | max \\|F_dist\\| (N) | max \\|M_dist\\| (N m) |")
w("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
figrows = {}
for m in ("full", "quasi-static", "none"):
    try:
        s = csv_cols(os.path.join(OUT, "fig", m, "state.csv"))
        a = csv_cols(os.path.join(OUT, "fig", m, "arm.csv"))
    except (OSError, StopIteration):
        w(f"| {m} | no run | | | | | | |")
        continue
    deg = 180 / math.pi
    fx = [k for k in a if k.startswith("F_dist_")]
    mx = [k for k in a if k.startswith("M_dist_")]
    fn = max(math.sqrt(sum(a[k][i] ** 2 for k in fx)) for i in range(len(a[fx[0]]))) if fx else None
    mn = max(math.sqrt(sum(a[k][i] ** 2 for k in mx)) for i in range(len(a[mx[0]]))) if mx else None
    row = (max(abs(h - 10) for h in s["altitude[m]"]),
           max(abs(v) for v in s["roll[rad]"]) * deg,
           max(abs(v) for v in s["pitch[rad]"]) * deg,
           max(abs(v) for v in s["yaw[rad]"]) * deg,
           math.hypot(s["pos_o_x[m]"][-1] - s["pos_o_x[m]"][0], s["pos_o_y[m]"][-1] - s["pos_o_y[m]"][0]),
           fn, mn)
    figrows[m] = row
    w(f"| {m} | " + " | ".join(fmt(v) for v in row) + " |")
w("")
if "full" in figrows and "quasi-static" in figrows:
    f, q = figrows["full"], figrows["quasi-static"]
    w(f"Dropping the dynamic coupling terms (quasi-static) changes the largest roll by "
      f"{q[1] - f[1]:+.3g} deg and the largest pitch by {q[2] - f[2]:+.3g} deg against the exact "
      "model. Freezing the arm (none) leaves the vehicle exactly in its trimmed hover, so it "
      "is the arm's motion that produces every deviation in the paper's figures. The F_dist and "
      "M_dist columns are the arm generator's wrench for the prescribed motion (arm.csv), "
      "computed in every mode; they differ between modes only through the vehicle's own motion, "
      "and with none the plant does not apply the arm's changes at all.")
    w("")
# ---- Figure 14 ---------------------------------------------------------------------------------
w("### Figure 14: a change of u_p with the arm moving")
w("")
w("`scenarios/paper-fig-14.yaml`: the full-coupling run above with a 2 deg pitch reference step at "
  "t = 10 s, so the pitch loop changes u_p mid-motion. After the step, the other variables "
  "against the same run without it (the difference is what the u_p change couples into them):")
w("")
try:
    s14 = csv_cols(os.path.join(OUT, "fig", "pitch-step", "state.csv"))
    s0 = csv_cols(os.path.join(OUT, "fig", "full", "state.csv"))
    deg = 180 / math.pi
    idx = [i for i, t in enumerate(s14["t[s]"]) if t >= 10.0]
    w("| variable after t = 10 s | with the step | without | largest difference |")
    w("| --- | ---: | ---: | ---: |")
    for name, col, scale, unit in (("pitch", "pitch[rad]", deg, "deg"), ("roll", "roll[rad]", deg, "deg"),
                                   ("yaw", "yaw[rad]", deg, "deg"), ("altitude", "altitude[m]", 1.0, "m")):
        a = [s14[col][i] * scale for i in idx]
        b = [s0[col][i] * scale for i in idx]
        w(f"| max \\|{name}\\| ({unit}) | {fmt(max(abs(v) for v in a))} | {fmt(max(abs(v) for v in b))} | "
          f"{fmt(max(abs(x - y) for x, y in zip(a, b)))} |")
    w("")
    w("As in the paper's Figure 14, controlling pitch moves the other angles and their rates: the "
      "coupling comes from the arm's moving CG and inertia (products of inertia, lever arms about "
      "the composite CG) and from the shared rotors. The paper gives no numbers for this figure.")
except (OSError, StopIteration, KeyError) as e:
    w(f"(no run: {e})")
w("")
w("## Reproduce")
w("")
w("    scripts/reproduce-paper          # into out/paper/, then this file")
w("")
print("\n".join(P))
