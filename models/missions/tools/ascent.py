# The booster phase that the missions start after: a 3-DOF point-mass ascent from lift-off
# to booster jettison, rebuilt from the description of the data sheet's start-state estimate
# (atlas-centaur.md, "r(t0)"), so that the start state can follow the pitch-over delta, the
# atmospheric phase's one free parameter, which TN D-5117 optimizes per mission.
#
# Model (all as that description states): spherical rotating Earth (GM 3.986032e14 m^3/s^2,
# R 6378.165 km, w 7.2921159e-5 rad/s), lift-off from LC-36 (28.4705556 N) at rest on the
# Earth; US-1976 atmosphere to 86 km (none above); boosters 2 x 165,000 lbf at sea level,
# Isp 259 s SL / 292 s vacuum; sustainer and verniers 376.5 kN, 124.5 kg/s in vacuum and
# 59,000 lbf at sea level (lift-off T/W 1.206); thrust F = F_vac - p A_e; lift-off mass
# 146,340 kg; axial force C_A(Mach) q S_ref along the Earth-relative velocity, S_ref = 78.5
# ft^2, C_A from the Atlas report's table 5-1 (total vehicle, booster phase; as transcribed in
# kwan3217/rocket_sim, the source the data sheet names); vertical rise to 20 s, then the
# thrust pitched over linearly in 8 s to delta from the vertical toward the 108 deg azimuth,
# then zero angle of attack, the thrust along the Earth-relative velocity projected on the
# inertial 108 deg launch-azimuth plane; RK4, 0.02 s steps.
#
# Our delta is not the sheet's: its state (its table, delta = 3.5 deg) is ours at
# delta = 4.05 deg (h 70.6 km, v 2913 m/s, gamma 25.17 deg, azimuth 106.06 deg, against 70.6,
# 2914, 25.2, 106.1): the two pitch-overs are defined differently (not stated there), the
# family of states is the same (its rows at 3.25-4.0 deg are ours at 3.8-4.55 deg to
# 0.7 km, 7 m/s, 0.5 deg). `DELTA_SHEET_OFFSET` converts.
import math

DELTA_SHEET_OFFSET = 0.55  # deg: our delta = the sheet's + this

G0 = 9.80665
LBF = 4.4482216152605
GM = 3.986032e14
RE = 6378165.0
WE = 7.2921159e-5
LAT = math.radians(28.4705556)
AZ = math.radians(108.0)
M0 = 146340.0
P_SL = 101325.0
FB_SL = 2 * 165000 * LBF
MDB = FB_SL / (259 * G0)
FB_VAC = FB_SL * 292 / 259
FS_VAC = 376500.0
MDS = 124.5
FS_SL = (57000 + 2 * 1000) * LBF
AB = (FB_VAC - FB_SL) / P_SL
AS = (FS_VAC - FS_SL) / P_SL
SREF = 78.5 * (12 * 0.0254) ** 2
CA_MACH = [0.00, 0.25, 0.50, 0.60, 0.70, 0.80, 0.85, 0.90, 0.93, 0.95, 1.00, 1.05, 1.10, 1.15,
           1.25, 1.40, 1.50, 1.75, 2.00, 2.50, 3.50, 4.50, 6.00, 8.00, 10.00]
CA = [0.373, 0.347, 0.345, 0.350, 0.365, 0.391, 0.425, 0.481, 0.565, 0.610, 0.725, 0.760, 0.773,
      0.770, 0.740, 0.665, 0.622, 0.530, 0.459, 0.374, 0.303, 0.273, 0.259, 0.267, 0.289]
# US-1976 layers: geopotential base (m), base temperature (K), lapse (K/m), base pressure (Pa).
LAYERS = [(0, 288.15, -0.0065, 101325.0), (11000, 216.65, 0.0, 22632.06),
          (20000, 216.65, 0.001, 5474.889), (32000, 228.65, 0.0028, 868.0187),
          (47000, 270.65, 0.0, 110.9063), (51000, 270.65, -0.0028, 66.93887),
          (71000, 214.65, -0.002, 3.956420)]
R_AIR = 287.053


def c_a(mach):
    if mach >= CA_MACH[-1]:
        return CA[-1]
    i = next(i for i in range(len(CA_MACH) - 1) if mach <= CA_MACH[i + 1])
    f = (mach - CA_MACH[i]) / (CA_MACH[i + 1] - CA_MACH[i])
    return CA[i] + f * (CA[i + 1] - CA[i])


def atmosphere(alt):
    """Pressure (Pa), density (kg/m^3), temperature (K) at geometric altitude alt (m)."""
    h = max(0.0, RE * alt / (RE + alt))
    if h > 86000:
        return 0.0, 0.0, 186.87
    hb, tb, lapse, pb = next(b for b in reversed(LAYERS) if h >= b[0])
    if lapse == 0:
        t, p = tb, pb * math.exp(-G0 * (h - hb) / (R_AIR * tb))
    else:
        t = tb + lapse * (h - hb)
        p = pb * (t / tb) ** (-G0 / (R_AIR * lapse))
    return p, p / (R_AIR * t), t


def _add(a, b): return [x + y for x, y in zip(a, b)]
def _sc(a, k): return [x * k for x in a]
def _dot(a, b): return sum(x * y for x, y in zip(a, b))
def _cross(a, b): return [a[1]*b[2] - a[2]*b[1], a[2]*b[0] - a[0]*b[2], a[0]*b[1] - a[1]*b[0]]
def _unit(a): return _sc(a, 1 / math.sqrt(_dot(a, a)))


R_SITE = [RE * math.cos(LAT), 0.0, RE * math.sin(LAT)]
UP = _unit(R_SITE)
EAST = [0.0, 1.0, 0.0]
NORTH = _cross(UP, EAST)
H108 = _add(_sc(NORTH, math.cos(AZ)), _sc(EAST, math.sin(AZ)))
N_PLANE = _unit(_cross(UP, H108))
OMEGA = [0.0, 0.0, WE]


def _rates(t, y, delta):
    r, v, m = y[0:3], y[3:6], y[6]
    rn = math.sqrt(_dot(r, r))
    p, rho, temp = atmosphere(rn - RE)
    vrel = _add(v, _sc(_cross(OMEGA, r), -1.0))
    vr = math.sqrt(_dot(vrel, vrel))
    if t < 20:
        d = _unit(r)
    elif t < 28:
        th = math.radians(delta) * (t - 20) / 8
        d = _add(_sc(UP, math.cos(th)), _sc(H108, math.sin(th)))
    else:
        d = _unit(vrel)
        d = _unit(_add(d, _sc(N_PLANE, -_dot(d, N_PLANE))))
    acc = _sc(d, (FB_VAC - p * AB + FS_VAC - p * AS) / m)
    if vr > 0 and rho > 0:
        drag = c_a(vr / math.sqrt(1.4 * R_AIR * temp)) * 0.5 * rho * vr * vr * SREF
        acc = _add(acc, _sc(vrel, -drag / m / vr))
    acc = _add(acc, _sc(r, -GM / rn ** 3))
    return v + acc + [-(MDB + MDS)]


def state_at(delta, t0, dt=0.02):
    """(r km, v km/s) at booster jettison t0 (s) for the pitch-over delta (deg, ours)."""
    y = R_SITE + _cross(OMEGA, R_SITE) + [M0]
    t = 0.0
    while t < t0 - 1e-9:
        h = min(dt, t0 - t)
        k1 = _rates(t, y, delta)
        k2 = _rates(t + h / 2, _add(y, _sc(k1, h / 2)), delta)
        k3 = _rates(t + h / 2, _add(y, _sc(k2, h / 2)), delta)
        k4 = _rates(t + h, _add(y, _sc(k3, h)), delta)
        y = _add(y, _sc(_add(_add(k1, _sc(k2, 2)), _add(_sc(k3, 2), k4)), h / 6))
        t += h
    return [x / 1000 for x in y[0:3]], [x / 1000 for x in y[3:6]]


def describe(r, v):
    """Altitude (km), inertial speed (km/s) and inertial flight-path angle (deg)."""
    rn, vn = math.sqrt(_dot(r, r)), math.sqrt(_dot(v, v))
    return rn - RE / 1000, vn, math.degrees(math.asin(_dot(r, v) / rn / vn))


if __name__ == "__main__":
    import sys
    for s in sys.argv[1:] or ["3.25", "3.5", "3.75", "4.0"]:
        d = float(s)
        r, v = state_at(d + DELTA_SHEET_OFFSET, 156.0)
        h, vn, g = describe(r, v)
        print(f"sheet delta {d} deg: h {h:.1f} km, v {vn * 1000:.0f} m/s, gamma {g:.2f} deg")
