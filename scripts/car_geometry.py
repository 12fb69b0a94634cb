#!/usr/bin/env python3
"""Generate the car configuration's geometry resources for the Flow FMU.

Writes, under fmu-flow/resources/geometry/:
  car-body.csv  the body's centre-plane outline (with the front splitter), x,z in metres
  wing.csv      the rear wing's section relative to its pivot, at the 'zero' position
  car.json      the metadata the loader needs (pivot, CG, dimensions, drag data, sources)

Frame (all files): origin on the road surface, x = 0 at the front axle, x positive FORWARD
(the rear of the car has negative x), z up from the road; ISO 8855 axes projected on the
centre plane (y, to the left, points into the page when x is drawn to the right and z up).

Python 3 standard library only. Rerun after editing the design numbers below, then run
scripts/car_profile.py, which checks the files and draws docs/car-profile.svg.
"""

import json
import math
import os

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
OUT = os.path.join(ROOT, "fmu-flow", "resources", "geometry")

# ---------------------------------------------------------------------------------------------
# Design numbers (m). Sources and estimates are listed in SOURCES and in the README.
# ---------------------------------------------------------------------------------------------
WHEELBASE = 2.370          # published (Honda; Wikipedia infobox)
LENGTH = 4.005             # published, European/US cars (JDM catalogue 3.995)
HEIGHT = 1.255             # published, roof panel on
FRONT_OVERHANG = 0.850     # estimate (no published figure found), see README
REAR_OVERHANG = LENGTH - WHEELBASE - FRONT_OVERHANG  # 0.785
GROUND_CLEARANCE = 0.140   # floor between the axles; estimate within 0.13-0.15 m
X_NOSE = FRONT_OVERHANG
X_TAIL = -(WHEELBASE + REAR_OVERHANG)

# Front splitter: a flat plate under the bumper, bottom flush with the bumper bottom.
SPLITTER_BOTTOM = 0.150
SPLITTER_THICKNESS = 0.014     # >= 12 mm so a 10 mm grid resolves it
SPLITTER_ROOT_X = 0.770        # the bumper's lowest part (air-dam face) at splitter height
SPLITTER_PROTRUSION = 0.065    # ahead of the bumper's lowest part
SPLITTER_TIP_X = SPLITTER_ROOT_X + SPLITTER_PROTRUSION
SPLITTER_TOP = SPLITTER_BOTTOM + SPLITTER_THICKNESS

# Wing: inverted NACA 4412, blunt trailing edge, pivot on the chord line.
WING_CHORD = 0.300
WING_M, WING_P, WING_T = 0.04, 0.40, 0.12     # NACA 4412
WING_TE_THICKNESS = 0.005                     # total, >= 4 mm for the lattice
WING_PIVOT_CHORD_FRACTION = 0.30              # pivot 0.30 c behind the leading edge
WING_ZERO_ANGLE_DEG = 5.0                     # leading edge down from horizontal at 'zero'
WING_POINTS_PER_SIDE = 50                     # 2 * 50 - 1 = 99 points
WING_SPAN = 1.30                              # estimate, see SOURCES
WING_PIVOT = (-2.800, 1.180)                  # car-body frame; ~0.20 m above the deck

# Vehicle FMU defaults (fmu-vehicle/src/params.rs): CG 0.44 L behind the front axle, 0.48 m up.
CG = (-0.44 * WHEELBASE, 0.48)

# Public drag data (see SOURCES): estimates for the del Sol, none published was found.
FRONTAL_AREA = 1.83
DRAG_COEFFICIENT = 0.32

# Effective width (m) the Flow FMU multiplies the body's 2D loads per metre by: the `span_body`
# parameter's default for the car (the wing takes its own span, WING_SPAN). It matches the 2D
# profile's drag to the reference car's drag area, less the wing's drag at its own span:
# EFFECTIVE_WIDTH = (DRAG_COEFFICIENT * FRONTAL_AREA - WING_DRAG_AREA) / (D' / q), where D' / q
# (m) is the body's 2D drag per metre over the dynamic pressure at the design state (40.31
# m/s, wing angle 0, design pose, the default grid: 75 mm refined three times, open top) and
# WING_DRAG_AREA (m^2) the wing's drag there over its span, corrected to that finite span,
# both as `cargo xtask flow-grid 0.075:3` prints them: measured 2026-12-25 with the car's hybrid
# collision (share 0.01) and the explosion's linear part along the refined blocks' edges (1.5 s
# developing, 3 s averaged; the standard error of the body's drag is 3.0 % from its 0.5 s
# means). With the plain regularized collision and the explosion as it stood (commit 32b3524,
# 2026-12-24) the body's D'/q was 1.0291 m and the wing's drag area 0.0087 m^2; under the
# free-slip ceiling of before that, the whole profile's D'/q was 1.1380 m (2026-12-13).
DRAG_AREA_PER_METRE_2D = 1.1740
WING_DRAG_AREA = 0.0260
EFFECTIVE_WIDTH = round((DRAG_COEFFICIENT * FRONTAL_AREA - WING_DRAG_AREA) / DRAG_AREA_PER_METRE_2D, 3)

# ---------------------------------------------------------------------------------------------
# Body outline: control points (x, z, h, corner), counter-clockwise (x right, z up), starting
# at the rear end of the flat floor and running forward along the underside, up the nose,
# back over the bonnet, windscreen, roof, rear window and deck, and down the kammback face.
# h is the largest edge length wanted near the point; corner = True keeps a sharp vertex
# (the spline restarts there). Between corners the outline is a centripetal Catmull-Rom
# spline through the points.
# ---------------------------------------------------------------------------------------------
FINE, MID, COARSE = 0.03, 0.06, 0.10

BODY_CONTROL = [
    # flat floor (ground clearance) from behind the rear axle to ahead of the front axle
    (-2.420, GROUND_CLEARANCE, COARSE, True),
    (0.250, GROUND_CLEARANCE, COARSE, True),
    # the underside of the front overhang rises gently to the splitter
    (0.450, 0.1445, MID, False),
    (0.620, SPLITTER_BOTTOM, FINE, True),
    # splitter plate: bottom, blunt tip, top back to the bumper face
    (SPLITTER_TIP_X, SPLITTER_BOTTOM, FINE, True),
    (SPLITTER_TIP_X, SPLITTER_TOP, FINE, True),
    (SPLITTER_ROOT_X, SPLITTER_TOP, FINE, True),
    # bumper / air dam face, rounding forward to the foremost point of the nose
    (0.776, 0.205, FINE, False),
    (0.805, 0.290, FINE, False),
    (0.835, 0.360, FINE, False),
    (0.846, 0.395, FINE, False),
    (X_NOSE, 0.435, FINE, False),
    (0.846, 0.475, FINE, False),
    (0.830, 0.525, FINE, False),
    (0.800, 0.570, FINE, False),
    (0.755, 0.606, FINE, False),
    # bonnet leading edge and a low, gently rising bonnet
    (0.690, 0.632, MID, False),
    (0.550, 0.668, COARSE, False),
    (0.300, 0.722, COARSE, False),
    (0.050, 0.775, COARSE, False),
    (-0.180, 0.828, MID, False),
    (-0.320, 0.866, FINE, False),
    # cowl / windscreen base (concave)
    (-0.390, 0.886, FINE, False),
    (-0.430, 0.900, FINE, True),
    # windscreen, straight, about 61.6 deg from vertical
    (-0.695, 1.0455, COARSE, False),
    (-0.960, 1.191, FINE, False),
    # header and a short, slightly domed roof (peak = overall height)
    (-1.010, 1.214, FINE, False),
    (-1.080, 1.236, MID, False),
    (-1.200, 1.250, MID, False),
    (-1.380, HEIGHT, COARSE, False),
    (-1.560, 1.250, MID, False),
    (-1.690, 1.240, FINE, False),
    (-1.760, 1.231, FINE, False),
    # roof end (top of the targa roll hoop): a tight edge where the flow separates
    (-1.790, 1.224, FINE, True),
    # near-upright rear window inside the B-pillar hoop (about 56 deg from horizontal)
    (-1.830, 1.166, FINE, False),
    (-1.870, 1.108, FINE, False),
    (-1.910, 1.050, FINE, False),
    (-1.940, 1.010, FINE, False),
    # notch into the rear deck
    (-1.965, 0.992, FINE, False),
    (-2.000, 0.986, FINE, False),
    # flat rear deck (boot lid, stores the roof panel)
    (-2.300, 0.984, COARSE, False),
    (-2.700, 0.980, COARSE, False),
    (-3.000, 0.975, MID, False),
    # small lip at the deck's trailing edge
    (-3.100, 0.976, FINE, False),
    (-3.140, 0.974, FINE, False),
    (X_TAIL, 0.962, FINE, True),
    # kammback rear face
    (X_TAIL, 0.550, MID, True),
    (-3.152, 0.470, FINE, False),
    (-3.140, 0.400, FINE, False),
    (-3.118, 0.345, FINE, False),
    # rear bumper bottom and a rising rear underside back to the floor
    (-3.085, 0.310, FINE, False),
    (-3.020, 0.290, MID, False),
    (-2.880, 0.245, COARSE, False),
    (-2.720, 0.195, MID, False),
    (-2.590, 0.158, MID, False),
    (-2.500, 0.1435, MID, False),
]


def catmull_rom(p0, p1, p2, p3, t, alpha=0.5):
    """Centripetal Catmull-Rom point between p1 and p2 (t in [0, 1])."""

    def tj(ti, a, b):
        d = math.hypot(b[0] - a[0], b[1] - a[1])
        return ti + max(d, 1e-12) ** alpha

    t0 = 0.0
    t1 = tj(t0, p0, p1)
    t2 = tj(t1, p1, p2)
    t3 = tj(t2, p2, p3)
    u = t1 + (t2 - t1) * t

    def lerp(a, b, ta, tb):
        w = (u - ta) / (tb - ta)
        return (a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w)

    a1 = lerp(p0, p1, t0, t1)
    a2 = lerp(p1, p2, t1, t2)
    a3 = lerp(p2, p3, t2, t3)
    b1 = lerp(a1, a2, t0, t2)
    b2 = lerp(a2, a3, t1, t3)
    return lerp(b1, b2, t1, t2)


def body_outline():
    """Sample the control polygon into the closed outline (first point not repeated)."""
    n = len(BODY_CONTROL)
    pts = [(c[0], c[1]) for c in BODY_CONTROL]
    corner = [c[3] for c in BODY_CONTROL]
    h = [c[2] for c in BODY_CONTROL]
    out = []
    for i in range(n):
        j = (i + 1) % n
        p1, p2 = pts[i], pts[j]
        # neighbours for the spline; a corner (or a straight pair) uses a reflected ghost
        if corner[i]:
            p0 = (2 * p1[0] - p2[0], 2 * p1[1] - p2[1])
        else:
            p0 = pts[(i - 1) % n]
        if corner[j]:
            p3 = (2 * p2[0] - p1[0], 2 * p2[1] - p1[1])
        else:
            p3 = pts[(j + 1) % n]
        out.append(p1)
        for t in graded(math.hypot(p2[0] - p1[0], p2[1] - p1[1]), h[i], h[j]):
            out.append(catmull_rom(p0, p1, p2, p3, t))
    return out


def graded(length, h1, h2):
    """Interior parameters (0 < t < 1) along a segment whose wanted edge length changes
    linearly from h1 at its start to h2 at its end (t taken as the arc-length fraction)."""
    if abs(h2 - h1) < 1e-12:
        integral = length / h1
    else:
        integral = length * math.log(h2 / h1) / (h2 - h1)
    steps = max(1, math.ceil(integral - 1e-9))
    ts = []
    for k in range(1, steps):
        u = k / steps
        if abs(h2 - h1) < 1e-12:
            ts.append(u)
        else:
            hs = h1 * math.exp(u * integral * (h2 - h1) / length)
            ts.append((hs - h1) / (h2 - h1))
    return ts


def naca4_inverted_section():
    """Inverted NACA 4412 with a blunt trailing edge, relative to the pivot, zero position.

    Built in the usual airfoil frame (leading edge at 0, trailing edge at 1, camber up, flow
    left to right), then turned by 180 degrees (leading edge forward = +x, camber down: an
    inverted, downforce-making section for air flowing toward -x), which keeps the point
    order counter-clockwise, then shifted so the pivot is the origin and turned leading edge
    down by the zero-position angle.
    """
    c, m, p, t = WING_CHORD, WING_M, WING_P, WING_T
    n = WING_POINTS_PER_SIDE
    # half-cosine spacing, clustered at both ends
    xs = [0.5 * (1.0 - math.cos(math.pi * k / (n - 1))) for k in range(n)]
    yt_te_std = 5 * t * (0.2969 - 0.1260 - 0.3516 + 0.2843 - 0.1015)
    ramp = 0.5 * WING_TE_THICKNESS / c - yt_te_std  # opens the TE linearly to the target

    def surface(x):
        yt = 5 * t * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x ** 2
                      + 0.2843 * x ** 3 - 0.1015 * x ** 4) + ramp * x
        if x < p:
            yc = m / p ** 2 * (2 * p * x - x ** 2)
            dyc = 2 * m / p ** 2 * (p - x)
        else:
            yc = m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x - x ** 2)
            dyc = 2 * m / (1 - p) ** 2 * (p - x)
        th = math.atan(dyc)
        upper = (x - yt * math.sin(th), yc + yt * math.cos(th))
        lower = (x + yt * math.sin(th), yc - yt * math.cos(th))
        return upper, lower

    upper = [surface(x)[0] for x in xs]
    lower = [surface(x)[1] for x in xs]
    # Selig order (counter-clockwise): TE upper -> LE -> TE lower in the airfoil frame; after
    # the 180-degree turn: TE lower corner -> lower (suction) side -> LE -> upper side -> TE
    std = list(reversed(upper)) + lower[1:]
    a = math.radians(WING_ZERO_ANGLE_DEG)
    out = []
    for (x, y) in std:
        # 180-degree turn, scaled to the chord, origin at the pivot on the chord line
        dx = (WING_PIVOT_CHORD_FRACTION - x) * c
        dz = -y * c
        # positive rotation about +y (ISO pitch sense): leading edge down
        out.append((dx * math.cos(a) + dz * math.sin(a), -dx * math.sin(a) + dz * math.cos(a)))
    return out


SOURCES = [
    "Wheelbase 2370 mm, length 4005 mm, width 1695 mm, height 1255 mm, curb weight 1041-1150 kg: "
    "Honda CR-X del Sol infobox, Wikipedia (mirror http://108.161.137.60/piglix/Honda_Civic_Del_Sol and "
    "https://wiki.privacytools.io/wiki/Honda_CR-X_del_Sol); the Japanese catalogue gives 3995 x 1695 x 1255 mm, "
    "wheelbase 2370 mm (https://cargeek.jp/8874, https://b-cles.jp/car/?p=12171).",
    "Front/rear overhang 0.850/0.785 m: ESTIMATE (no published figure found); the overhangs must sum to "
    "4.005 - 2.370 = 1.635 m; split from the car's side-view proportions (front-drive Civic front end, a long "
    "flat boot deck). Uncertain by about +-0.05 m.",
    "Ground clearance 0.140 m: ESTIMATE within 0.13-0.15 m; no published figure for the del Sol found.",
    "Frontal area 1.83 m^2: ESTIMATE scaled from the 1990 Honda CRX Si (Cd 0.29, drag area 5.71 ft^2, hence "
    "A = 19.7 ft^2 = 1.83 m^2; http://www.curbsideclassic.com/automotive-histories/"
    "automotive-aerodynamics-drag-area-size-matters/) by width x height (1695 x 1255 vs 1675 x 1270 mm: "
    "ratio 1.00). A 0.84 x width x height rule gives 1.79 m^2.",
    "Drag coefficient 0.32: ESTIMATE, no published del Sol figure found; bracketed by Honda's own figures for "
    "its relatives: CR-X 2nd generation Cd 0.30 (https://headphonespeaker.com/even-though-it-is-ff-it-is-"
    "handled-like-a-razor-2nd-generation-cr-x-was-a-hot-hatch-with-sharpness-1-2-page), 1990 CRX Si Cd 0.29 "
    "(curbsideclassic, above), Civic hatchback Cd 0.36 at ~1.9 m^2 (Honda Insight press material, "
    "http://www.insightman.com/pk_body/pk_body-02.htm); the del Sol's notchback targa tail with an upright "
    "rear window sits above the fastback CR-X. Drag area 0.59 m^2 (range about 0.53-0.64).",
    "CG (-1.0428, 0.48) m: the Vehicle FMU's defaults (fmu-vehicle/src/params.rs: 0.44 L behind the front "
    "axle, 0.48 m above the road).",
    "Wing: inverted NACA 4412 (NACA Report 460 four-digit equations), chord 0.300 m, trailing edge opened "
    "linearly to 5 mm, zero position 5 deg leading edge down; pivot on the chord line 0.30 c behind the "
    "leading edge, 0.20 m above the deck (design choice for an aftermarket-style wing).",
    "Wing span 1.30 m: ESTIMATE. The study gives the wing's chord (0.3 m) but not its span; no published "
    "figure for its wing or the del Sol's was found. The wing sits on the boot deck between the rear lamps: "
    "the body is 1.695 m wide, the deck narrows with the tumblehome, and the uprights stand inboard of the "
    "lamps, so the span is taken as about three quarters of the width (aspect ratio 4.3). Uncertain by about "
    "+-0.15 m.",
    "Splitter: 65 mm ahead of the bumper's lowest part, 14 mm thick, underside flush with the bumper bottom "
    "at 0.150 m (design choice).",
]


def write_csv(path, pts):
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write("x,z\n")
        for (x, z) in pts:
            f.write(f"{x:.5f},{z:.5f}\n")


def main():
    os.makedirs(OUT, exist_ok=True)
    body = body_outline()
    wing = naca4_inverted_section()
    write_csv(os.path.join(OUT, "car-body.csv"), body)
    write_csv(os.path.join(OUT, "wing.csv"), wing)
    meta = {
        "body": "car-body.csv",
        "wing": "wing.csv",
        "wing_pivot": [WING_PIVOT[0], WING_PIVOT[1]],
        "cg": [round(CG[0], 4), CG[1]],
        "wheelbase": WHEELBASE,
        "length": LENGTH,
        "height": HEIGHT,
        "frontal_area_m2": FRONTAL_AREA,
        "drag_coefficient": DRAG_COEFFICIENT,
        "drag_area_m2": round(DRAG_COEFFICIENT * FRONTAL_AREA, 4),
        "drag_area_per_metre_2d_m": DRAG_AREA_PER_METRE_2D,
        "effective_width_m": EFFECTIVE_WIDTH,
        "front_axle_x": 0.0,
        "rear_axle_x": -WHEELBASE,
        "front_overhang": FRONT_OVERHANG,
        "rear_overhang": round(REAR_OVERHANG, 4),
        "ground_clearance": GROUND_CLEARANCE,
        "width": 1.695,
        "wing_airfoil": "inverted NACA 4412, trailing edge opened to 5 mm",
        "wing_chord": WING_CHORD,
        "wing_span_m": WING_SPAN,
        "wing_zero_angle_deg": WING_ZERO_ANGLE_DEG,
        "wing_pivot_chord_fraction": WING_PIVOT_CHORD_FRACTION,
        "wing_angle_range_deg": [-10.0, 60.0],
        "wing_angle_sign": "positive = leading edge down (rotation about +y, ISO pitch sense): "
                           "x = px + dx cos(a) + dz sin(a), z = pz - dx sin(a) + dz cos(a)",
        "frame": "metres; origin on the road, x = 0 at the front axle, x forward, z up; "
                 "outlines counter-clockwise with x to the right and z up, first point not repeated",
        "sources": SOURCES,
    }
    with open(os.path.join(OUT, "car.json"), "w", encoding="utf-8", newline="\n") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")
    print(f"wrote {len(body)} body points, {len(wing)} wing points to {OUT}")


if __name__ == "__main__":
    main()
