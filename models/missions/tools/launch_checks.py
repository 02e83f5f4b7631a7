# The checks behind docs/launch.md's "Why the losses and arc lengths differ" table: each
# candidate cause of the swapped rate-limit losses and regular-arc lengths, solved by
# continuation from the shipped solution, with the Centaur burnout mass recalibrated
# (tf = t_dep) at every point, so that the losses are the calibrated ones.
#   cargo build --release -p costate-models --bin costate
#   python3 models/missions/tools/launch_checks.py [table|lofted|pitchover|pitchover-calibrated|extremals] [COSTATE_BINARY]
# (default binary target/release/costate; with CARGO_TARGET_DIR set, pass the path).
import itertools, json, math, subprocess, sys

MODE = sys.argv[1] if len(sys.argv) > 1 else "table"
BIN = sys.argv[2] if len(sys.argv) > 2 else "target/release/costate"
TDEP = {"sun-synchronous": 706.54, "interplanetary": 710.06}
T0 = {"sun-synchronous": 156.00, "interplanetary": 155.27}
W_EARTH = 7.2921159e-5  # rad/s
R_E = 6378.165


class V(list):
    def __add__(a, b): return V(x + y for x, y in zip(a, b))
    def __sub__(a, b): return V(x - y for x, y in zip(a, b))
    def __mul__(a, k): return V(x * k for x in a)
    __rmul__ = __mul__
    def __truediv__(a, k): return V(x / k for x in a)
    def __matmul__(a, b): return sum(x * y for x, y in zip(a, b))


def cross(a, b): return V([a[1]*b[2] - a[2]*b[1], a[2]*b[0] - a[0]*b[2], a[0]*b[1] - a[1]*b[0]])
def norm(a): return math.sqrt(a @ a)


R0 = V([5679.788, 143.492, 3050.539]); V0 = V([1.3720, 2.5696, -0.0569])  # the sheet's 4.3 state


def solve(m, sets, extra=()):
    args = [BIN, "solve", m, "--json", "--no-continuation"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v!r}"]
    p = subprocess.run(args + list(extra), capture_output=True, text=True)
    try:
        return json.loads(p.stdout)
    except ValueError:
        return {"converged": False}


def params(m):
    d = {}
    for line in subprocess.run([BIN, "solve", m, "--list-parameters"], capture_output=True, text=True).stdout.splitlines():
        f = line.split()
        try:
            d[f[0]] = float(f[1])
        except (IndexError, ValueError):
            pass
    return d


def carry(sol, sets):
    """The next solve's settings: `sets` with the guesses at `sol`'s unknowns."""
    s = dict(sets)
    s.update({k: v for k, v in sol["unknowns"].items() if not k.startswith("nu_")})
    # Exactly at a root the lambda-hat . f = 1 row has a zero gradient (a maximum,
    # docs/launch.md), and Newton's first step fails: start slightly before t3.
    if "t3" in s:
        s["t3"] -= 0.05 * (s["t3"] - s["t2"])
    return s


# The sun-synchronous mission as first shipped: the sheet's 4.3 state (its pitch-over 3.5 deg),
# the Centaur burnout mass calibrated instead of the pitch-over, and that state's appendix-C
# guesses. The "table" and "lofted" rows start from it (the shipped file now starts from the
# flown, calibrated pitch-over; docs/launch.md).
SHEET_SUN = {"r0x": R0[0], "r0y": R0[1], "r0z": R0[2], "v0x": V0[0], "v0y": V0[1], "v0z": V0[2],
             "centaur_burnout_mass": 936.3979909828258, "psi": 1.4348258045090025,
             "psi_dot": 0.00024938888394937704, "beta": -0.22738975255417646,
             "beta_dot": -0.0005743574821446059, "lam_dot": -0.002211870437, "lam0": 36.915753896419645,
             "t1": 266.6588906, "sigma_mag": -0.4305086243, "t3": 279.2110939}


def start(m):
    """The solved settings each row's continuation starts from."""
    base = params(m)
    if m == "sun-synchronous":
        base.update(SHEET_SUN)
    return carry(solve(m, base), base)


def cont(m, cur, target, steps=4):
    """Continuation from the solved settings `cur` to `target`, linear, with step halving."""
    b0 = {k: cur[k] for k in target}
    sol, done, h = None, 0.0, 1.0 / steps
    while done < 1 - 1e-12:
        f = min(1.0, done + h)
        trial = dict(cur)
        trial.update({k: b0[k] + f * (target[k] - b0[k]) for k in target})
        s = solve(m, trial)
        if s.get("converged"):
            cur, sol, done, h = carry(s, trial), s, f, min(1.5 * h, 0.5)
        else:
            h /= 2
            if h < 1e-3:
                return None, cur
    return sol, cur


def calibrate(m, cur):
    """Secant on centaur_burnout_mass until the rate-limited tf = t_dep."""
    r = solve(m, cur)
    if not r.get("converged"):
        return None, cur
    b0, f0 = cur["centaur_burnout_mass"], r["figures"]["tf"] - TDEP[m]
    b1 = b0 + 30.648 * f0
    for _ in range(12):
        s1 = carry(r, cur); s1["centaur_burnout_mass"] = b1
        r1 = solve(m, s1)
        if not r1.get("converged"):
            return None, cur
        f1 = r1["figures"]["tf"] - TDEP[m]
        if abs(f1) < 1e-6:
            return r1, carry(r1, s1)
        b0, f0, b1, r, cur = b1, f1, b1 - f1 * (b1 - b0) / (f1 - f0), r1, carry(r1, s1)
    return None, cur


def secant(m, cur, settings, x0, x1):
    """Secant on a scalar x until the rate-limited tf = t_dep, the rest of the settings
    carried from solve to solve; `settings(x)` gives the settings that x changes, and `cur`
    must be solved at x0. Returns (x, solution, settings), or None without convergence."""
    t = dict(cur); t.update(settings(x0))
    f0 = solve(m, t)["figures"]["tf"] - TDEP[m]
    for _ in range(20):
        t = dict(cur); t.update(settings(x1))
        s1 = solve(m, t)
        if not s1.get("converged"):
            return None
        cur = carry(s1, t)
        f1 = s1["figures"]["tf"] - TDEP[m]
        if abs(f1) < 1e-7:
            return x1, s1, cur
        x0, f0, x1 = x1, f1, x1 - f1 * (x1 - x0) / (f1 - f0)
    return None


def jump(m, sets):
    """The unlimited twin's attitude jump at t2 (deg), from the rate-limited settings."""
    u = {k: v for k, v in sets.items() if k not in ("t1", "t3", "sigma_mag", "turn_seed")}
    tw = solve(m + "-unlimited", u)
    return tw["figures"]["theta0"] * 180 / math.pi if tw.get("converged") else float("nan")


def row(case, m, sol, sets):
    F = sol["figures"]
    print("| %s | %s | %.2f | %.2f | %.3f | %.2f | %.2f | %.2f |" % (
        m, case, F["centaur_burnout_mass"], F["t3"], F["t2"] - F["t1"], F["regular_arc_duration"],
        F["payload_unlimited"] - F["payload"], jump(m, sets)), flush=True)


def case(m, name, target, steps=4):
    cur = start(m)
    sol, cur = cont(m, cur, target, steps)
    if sol is not None:
        sol, cur = calibrate(m, cur)
    if sol is None:
        print(f"| {m} | {name} | no convergence on the continuation path | | | | | |", flush=True)
        return None
    row(name, m, sol, cur)
    return cur


def rv(r, v): return {"r0x": r[0], "r0y": r[1], "r0z": r[2], "v0x": v[0], "v0y": v[1], "v0z": v[2]}


def perturb(dgam=0.0, dv=0.0, dh=0.0):
    """The sheet's state with its flight-path angle, speed or altitude changed (in its plane)."""
    rh = R0 / norm(R0); hh = cross(R0, V0); hh = hh / norm(hh); th = cross(hh, rh)
    g = math.asin(V0 @ rh / norm(V0)) + math.radians(dgam)
    return R0 + rh * dh, (rh * math.sin(g) + th * math.cos(g)) * (norm(V0) + dv)


# Sheet 4.3's pitch-over table: delta -> (h km, v_inertial km/s, gamma_inertial deg,
# azimuth_inertial deg, downrange km).
PITCHOVER = {3.25: (74.1, 2.875, 28.0, 105.9, 78), 3.5: (70.6, 2.914, 25.2, 106.1, 82),
             3.75: (67.0, 2.950, 22.5, 106.2, 86), 4.0: (63.4, 2.984, 20.0, 106.2, 90)}


def pitchover_state(d, t0):
    h, v, g, az, dr = PITCHOVER[d]
    lat0, a, A = math.radians(28.4705556), dr / R_E, math.radians(108)
    lat = math.asin(math.sin(lat0) * math.cos(a) + math.cos(lat0) * math.sin(a) * math.cos(A))
    lon = math.atan2(math.sin(A) * math.sin(a) * math.cos(lat0), math.cos(a) - math.sin(lat0) * math.sin(lat)) + W_EARTH * t0
    rh = V([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    e = V([-math.sin(lon), math.cos(lon), 0]); n = cross(rh, e)
    g, az = math.radians(g), math.radians(az)
    return rh * (R_E + h), (rh * math.sin(g) + (e * math.sin(az) + n * math.cos(az)) * math.cos(g)) * v


def table():
    print("| mission | case | burnout (kg) | t3 (s) | t2 - t1 (s) | t3 - t2 (s) | loss (kg) | jump at t2 (deg) |")
    print("|---|---|---|---|---|---|---|---|")
    for m in ("sun-synchronous", "interplanetary"):
        case(m, "shipped", {})
        if m == "interplanetary":
            for nm, t in (("t0", T0[m]), ("injection", TDEP[m])):
                case(m, f"right ascension from the launch meridian at {nm} (+{math.degrees(W_EARTH * t):.2f} deg)",
                     {"ra_deg": 190.5 + math.degrees(W_EARTH * t)})
        for nm, kw in (("gamma(t0) +5 deg", dict(dgam=5)), ("gamma(t0) -5 deg", dict(dgam=-5)),
                       ("v(t0) +100 m/s", dict(dv=0.1)), ("v(t0) -100 m/s", dict(dv=-0.1)),
                       ("h(t0) +10 km", dict(dh=10)), ("h(t0) -10 km", dict(dh=-10))):
            case(m, nm, rv(*perturb(**kw)))
        if m == "interplanetary":
            # Where the flatter starts lose the regular planar arc (t2 - t1 -> 0).
            for dg in (-1, -2):
                case(m, f"gamma(t0) {dg} deg", rv(*perturb(dgam=dg)))
        # The table's states are rebuilt from (h, v, gamma, azimuth, downrange), shifted by
        # the rebuild's offset at 3.5 deg (under 1 km, 3 m/s) so that 3.5 deg is the sheet's.
        r35, v35 = pitchover_state(3.5, T0[m])
        for d in (3.25, 3.75, 4.0):
            r, v = pitchover_state(d, T0[m])
            case(m, f"sheet 4.3 pitch-over {d} deg", rv(r + (R0 - r35), v + (V0 - v35)))
        rh = cross(R0, V0); rh = rh / norm(rh)
        case(m, "n = h-hat(t0) (the start state's plane)", {"nx": rh[0], "ny": rh[1], "nz": rh[2]})
        case(m, "sustainer 397.1 kN, 129.08 kg/s (sheet 2.1 alternative)", {"F_sust": 397138.0, "mdot_sust": 129.08})
        case(m, "Centaur thrust and flow +2 %", {"F_cent": 133446.6 * 1.02, "mdot_cent": 30.648 * 1.02})
        case(m, "panel, fairing, Atlas jettison masses -15 %", {"m_panels": 459.0, "m_fairing": 807.5, "m_atlas_jett": 3162.0})


def lofted():
    """Sun-synchronous: the start state's flight-path angle raised (|v|, r fixed), then
    calibrated instead of the burnout mass, which stays at the sheet's 1800 kg."""
    m = "sun-synchronous"
    print("| mission | case | burnout (kg) | t3 (s) | t2 - t1 (s) | t3 - t2 (s) | loss (kg) | jump at t2 (deg) |")
    print("|---|---|---|---|---|---|---|---|")
    cur = start(m)
    for dg in (5, 10, 15, 20, 25):
        sol, cur = cont(m, cur, rv(*perturb(dgam=dg)), 3)
        sol, cur = calibrate(m, cur)
        row(f"gamma(t0) +{dg} deg", m, sol, cur)
    sol, cur = cont(m, cur, rv(*perturb(dgam=21.0)) | {"centaur_burnout_mass": 1800.0}, 3)
    found = secant(m, cur, lambda g: rv(*perturb(dgam=g)), 21.0, 21.5)
    if found is None:
        print("no convergence of the secant on the flight-path angle"); return
    g1, s1, cur = found
    row(f"gamma(t0) +{g1:.3f} deg calibrated, burnout 1800 kg (sheet)", m, s1, cur)
    print("start state:", {k: cur[k] for k in ("r0x", "r0y", "r0z", "v0x", "v0y", "v0z")})
    print("unknowns:", {k: v for k, v in s1["unknowns"].items() if not k.startswith("nu_")})
    print("figures:", {k: s1["figures"][k] for k in ("t1", "t2", "t3", "tf", "payload", "payload_unlimited")})
    # A second family, higher and slower as a lofted ascent is: the sheet's pitch-over table
    # extrapolated linearly (least squares per column) below its 3.25-4.0 deg. Far outside it,
    # so a trend, not a state.
    ds = sorted(PITCHOVER)
    def fit(i):
        ys = [PITCHOVER[d][i] for d in ds]; mx = sum(ds) / 4; my = sum(ys) / 4
        b = sum((x - mx) * (y - my) for x, y in zip(ds, ys)) / sum((x - mx) ** 2 for x in ds)
        return lambda d: my + b * (d - mx)
    cols = [fit(i) for i in range(5)]
    r35, v35 = pitchover_state(3.5, T0[m])
    cur = start(m)
    for d in (3.0, 2.5, 2.0, 1.5, 1.0, 0.5):
        PITCHOVER[d] = tuple(f(d) for f in cols)
        r, v = pitchover_state(d, T0[m])
        sol, cur = cont(m, cur, rv(r + (R0 - r35), v + (V0 - v35)), 3)
        sol, cur = calibrate(m, cur)
        h, vv, g = PITCHOVER[d][:3]
        row(f"pitch-over {d} deg extrapolated (h {h:.1f} km, v {vv:.3f} km/s, gamma {g:.1f} deg)", m, sol, cur)


def flown(m, d):
    """The start settings flown by the rebuilt ascent (ascent.py) at the pitch-over d (deg,
    the sheet's convention), shifted by the rebuild's offset at the sheet's 3.5 deg
    (0.05 km, 1 m/s) so that 3.5 deg is exactly the sheet's state."""
    import ascent
    r35, v35 = (V(x) for x in ascent.state_at(3.5 + ascent.DELTA_SHEET_OFFSET, T0[m]))
    r, v = (V(x) for x in ascent.state_at(d + ascent.DELTA_SHEET_OFFSET, T0[m]))
    return rv(r + (R0 - r35), v + (V0 - v35))


def pitchover():
    """The start state flown by the rebuilt booster ascent (ascent.py) at each pitch-over
    delta, the burnout mass calibrated at each: the largest calibrated burnout mass is the
    largest payload, i.e. the optimal pitch-over, which TN D-5117 uses for both missions."""
    import ascent
    print("| mission | case | burnout (kg) | t3 (s) | t2 - t1 (s) | t3 - t2 (s) | loss (kg) | jump at t2 (deg) |")
    print("|---|---|---|---|---|---|---|---|")
    grid = {"sun-synchronous": (3.25, 3.0, 2.75, 2.5, 2.25, 2.0, 1.75, 1.5, 1.25, 1.0, 0.75, 0.5),
            "interplanetary": (3.6, 3.7, 3.8, 3.9, 4.0, 3.25, 3.0, 2.5)}
    for m in [a for a in sys.argv[3:] if a in grid] or grid:
        cur = start(m)
        for d in grid[m]:
            if m == "interplanetary" and d == 3.25:
                cur = start(m)
            r, v = (V(x) for x in ascent.state_at(d + ascent.DELTA_SHEET_OFFSET, T0[m]))
            h, vv, g = ascent.describe(r, v)
            sol, cur2 = cont(m, cur, flown(m, d), 3)
            if sol is not None:
                sol, cur2 = calibrate(m, cur2)
            name = f"pitch-over {d} deg flown (h {h:.1f} km, v {vv:.3f} km/s, gamma {g:.1f} deg)"
            if sol is None:
                print(f"| {m} | {name} | no convergence on the continuation path | | | | | |", flush=True)
                continue
            cur = cur2
            row(name, m, sol, cur)


def pitchover_calibrated():
    """Sun-synchronous: the sheet's burnout mass (1800 kg) kept and the pitch-over
    calibrated instead (the sheet's first-named candidate), so that the rate-limited
    solution injects 800 kg at depletion; prints the start state and both solutions."""
    m = "sun-synchronous"
    cur = start(m)
    for d in (3.0, 2.5, 2.0, 1.5, 1.25):
        sol, cur = cont(m, cur, flown(m, d), 3)
    sol, cur = cont(m, cur, flown(m, 1.05) | {"centaur_burnout_mass": 1800.0}, 4)
    found = secant(m, cur, lambda d: flown(m, d), 1.05, 1.1)
    if found is None:
        print("no convergence of the secant on the pitch-over"); return
    d1, s1, cur = found
    row(f"pitch-over {d1:.6f} deg calibrated, burnout 1800 kg (sheet)", m, s1, cur)
    print("delta:", repr(d1))
    print("start state:", {k: cur[k] for k in ("r0x", "r0y", "r0z", "v0x", "v0y", "v0z")})
    print("unknowns:", {k: v for k, v in s1["unknowns"].items() if not k.startswith("nu_")})
    print("figures:", s1["figures"])
    u = {k: v for k, v in cur.items() if k not in ("t1", "t3", "sigma_mag", "turn_seed")}
    tw = solve(m + "-unlimited", u)
    print("twin unknowns:", {k: v for k, v in tw["unknowns"].items() if not k.startswith("nu_")})
    print("twin figures:", tw["figures"])


def extremals():
    """Other extremals of the unlimited twins: Newton from a grid of attitude guesses."""
    for m in ("sun-synchronous-unlimited", "interplanetary-unlimited"):
        seen = set()
        for psi, beta, psid, betad, lamd in itertools.product((0.2, 0.5, 0.8, 1.1, 1.4), (0.3, 0.0, -0.3, -0.7, -1.1),
                                                            (0.0, 0.002), (-0.002, 0.0, 0.002), (-0.0025, 0.0)):
            s = solve(m, dict(psi=psi, beta=beta, psi_dot=psid, beta_dot=betad, lam_dot=lamd, lam0=20.0),
                      ["--max-iterations", "80"])
            if s.get("converged") and round(s["figures"]["tf"], 3) not in seen:
                seen.add(round(s["figures"]["tf"], 3))
                F = s["figures"]
                # The interplanetary targets (S . h = 0, S . e = -1) hold for the incoming
                # asymptote too: print the outgoing one's direction, which must be the target.
                where = (f"outgoing asymptote declination {F['asymptote_declination']:.2f} deg,"
                         f" right ascension {F['asymptote_right_ascension'] % 360:.2f} deg"
                         if "asymptote_declination" in F else f"altitude {F['altitude_km']:.1f} km")
                print(f"{m}: tf {F['tf']:.4f} s, jump at t2 {math.degrees(F['theta0']):.2f} deg, {where},"
                      f" from psi {psi}, beta {beta}, psi_dot {psid}, beta_dot {betad}, lam_dot {lamd}", flush=True)


{"table": table, "lofted": lofted, "pitchover": pitchover, "pitchover-calibrated": pitchover_calibrated, "extremals": extremals}[MODE]()
