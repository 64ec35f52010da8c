#!/usr/bin/env python3
"""Derive the golden values of tests/data/{linear,parallel_bond,smooth_joint,flat_joint}.toml.

Run once by hand (python3 derive_golden.py, from this folder); the Rust test suite only reads
the TOML files. Nothing here calls or copies the Rust code: every number comes from the
formulas of /work/shared/reference/physics.md, written out below in plain Python floats
(IEEE double, like the engine):

* geometry and kinematics, §1.2-§1.3: the normal increment is du.n (opening positive), the
  shear increment du - (du.n) n, the twist increment dtheta.n, the bending increment the rest;
* carrying a stored tangent vector onto the new contact plane, §1.5: the exact rotation taking
  n_old to n (Rodrigues, axis n_old x n, angle atan2(|n_old x n|, n_old.n)), then the exact
  rotation about n by the frame twist, then projection onto the plane;
* linear model, §3.2-§3.3 (absolute normal mode, reference gap 0): kn = pi min(R1,R2)^2 E*/(R1+R2),
  ks = kn/kappa, Fn = -kn gap while gap < 0 (else no force and the stored shear is cleared),
  trial Fs = carry(Fs) - ks dus capped at mu Fn; the slip dissipation of a step is the work of the
  mean shear force on the increment minus the change of the shear-spring energy,
  -1/2 (F_old + F_new).dus - (|F_new|^2 - |F_old|^2)/(2 ks), with F_old the carried force
  (it equals mu Fn |dus| in steady sliding, which the "shear_stick_then_slide" case shows);
* parallel bond, §4.1-§4.6: kn_bar = E_bar/(R1+R2), ks_bar = kn_bar/kappa_bar, R_bar = lambda
  min(R1,R2), A = pi R^2, I = pi R^4/4, J = 2I; Fn -= kn A dun, Fs = carry(Fs) - ks A dus,
  Mt -= ks J dtt, Mb = carry(Mb) - kn I dtb; sigma = -Fn/A + beta |Mb| R/I, tau = |Fs|/A +
  beta |Mt| R/J, tau_c = c - min(-Fn/A, sigma_c) tan(phi); tensile break if sigma >= sigma_c,
  else shear break if tau >= tau_c; energy 1/2 [Fn^2/(kn A) + |Fs|^2/(ks A) + Mt^2/(ks J) +
  |Mb|^2/(kn I)];
* smooth joint, §5.3 (small strain, joint frame fixed in space): A = pi (lambda min(R1,R2))^2,
  Fn -= kn A du.nj, trial Fs = Fs - ks A (du - (du.nj) nj); bonded: tensile break if -Fn/A >=
  sigma_c (the joint then carries nothing), else shear break if |Fs*| >= (c + Fn/A tan phi) A,
  after which the same step continues unbonded; unbonded: no force while Fn <= 0 (the elastic
  Fn is still tracked, so the joint closes where its faces meet), else slip at mu Fn with slip
  ds = (|Fs*| - mu Fn)/(ks A), dilation Fn += kn A tan(psi) ds and dissipation mu Fn ds.
  A joint installed from a contact force F splits it into Fn = F.nj and Fs = F - Fn nj.

Where a sequence of steps is involved the script simply applies these formulas step by step;
the increments are chosen so that no strength criterion is met within round-off of a tie.
"""

import math

# ---------------------------------------------------------------------------------------------
# vectors


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def mul(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    return mul(a, 1.0 / norm(a))


def axis_angle(v, k, angle):
    """Rotate v about the unit axis k by angle (right hand), Rodrigues."""
    c, s = math.cos(angle), math.sin(angle)
    return add(add(mul(v, c), mul(cross(k, v), s)), mul(k, dot(k, v) * (1.0 - c)))


def carry(v, n_old, n, twist):
    """§1.5: tilt n_old -> n exactly, twist about n exactly, project onto the plane of n."""
    ax = cross(n_old, n)
    s = norm(ax)
    if s > 0.0:
        v = axis_angle(v, mul(ax, 1.0 / s), math.atan2(s, dot(n_old, n)))
    if twist != 0.0:
        v = axis_angle(v, n, twist)
    return sub(v, mul(n, dot(v, n)))


def away(value, limit):
    """No criterion may be met within round-off of a tie (the engine could decide otherwise)."""
    if limit != 0.0 and abs(value - limit) <= 1e-6 * abs(limit):
        raise ValueError(f"{value!r} is within 1e-6 of the limit {limit!r}: change the increment")


def rotated(n, axis, angle):
    return axis_angle(n, unit(axis), angle)


# ---------------------------------------------------------------------------------------------
# TOML output


def fmt(x):
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, str):
        return '"' + x + '"'
    if isinstance(x, list):
        return "[" + ", ".join(fmt(v) for v in x) + "]"
    if isinstance(x, int):
        return str(x)
    x = float(x)
    if x == 0.0:
        return "0.0"  # also maps -0.0 to 0.0
    return repr(x)


def table(lines, header, items):
    lines.append(header)
    for k, v in items:
        lines.append(f"{k} = {fmt(v)}")
    lines.append("")


def write(path, header_comment, top, params, cases):
    lines = ["# " + l if l else "#" for l in header_comment.strip("\n").split("\n")]
    lines.append("")
    for k, v in top:
        lines.append(f"{k} = {fmt(v)}")
    lines.append("")
    table(lines, "[floor]", FLOORS)
    table(lines, "[params]", params)
    for case in cases:
        table(lines, "[[case]]", case["head"])
        if "params" in case:
            table(lines, "[case.params]", case["params"])
        for step in case["steps"]:
            table(lines, "[[case.step]]", step)
    with open(path, "w") as f:
        f.write("\n".join(lines).rstrip("\n") + "\n")


FLOORS = [
    # absolute tolerance added to the relative one, 1e-12 of the typical size of each quantity
    # here, so that components that are zero up to round-off compare as zero
    ("force", 1e-12),  # N (forces of order 1 N)
    ("moment", 1e-16),  # N m (moments of order 1e-4 N m)
    ("stress", 1e-6),  # Pa (stresses of order 1 MPa)
    ("energy", 1e-18),  # J (energies of order 1e-6 J)
    ("length", 1e-18),  # m (slips of order 1e-6 m)
]

X = [1.0, 0.0, 0.0]
ZERO = [0.0, 0.0, 0.0]

# ---------------------------------------------------------------------------------------------
# linear model


def linear_file():
    r1, r2, emod, kratio, fric = 0.72e-3, 1.0e-3, 1.1e9, 3.0, 0.4

    def stiff(p):
        kn = math.pi * min(p["r1"], p["r2"]) ** 2 * p["emod"] / (p["r1"] + p["r2"])
        return kn, kn / p["kratio"]

    base = dict(r1=r1, r2=r2, emod=emod, kratio=kratio, fric=fric)

    def run(p, shear0, motions):
        kn, ks = stiff(p)
        fs = shear0
        steps = []
        for m in motions:
            n, n_old = m["n"], m.get("n_old", m["n"])
            twist, gap, du = m.get("twist", 0.0), m["gap"], m["du"]
            if gap >= 0.0:
                fs, fn, slip = ZERO, 0.0, 0.0
            else:
                fn = -kn * gap
                old = carry(fs, n_old, n, twist) if fs != ZERO else ZERO
                dus = sub(du, mul(n, dot(du, n)))
                trial = sub(old, mul(dus, ks))
                limit = p["fric"] * fn
                away(norm(trial), limit)
                if norm(trial) > limit:
                    new = mul(trial, limit / norm(trial)) if limit > 0.0 else ZERO
                    slip = -0.5 * dot(add(old, new), dus) - 0.5 * (dot(new, new) - dot(old, old)) / ks
                else:
                    new, slip = trial, 0.0
                fs = new
            step = [("n", n)]
            if n_old != n:
                step.append(("n_old", n_old))
            if twist != 0.0:
                step.append(("twist", twist))
            step += [("gap", gap), ("du", du), ("normal", fn), ("shear", fs), ("slip_energy", slip)]
            steps.append(step)
        return steps

    cases = []
    # 1. normal approach, unloading, separation, re-contact (absolute normal force)
    gaps = [-0.5e-6, -1e-6, -2e-6, -1e-6, 1e-7, -0.8e-6]
    motions, prev = [], 0.0
    for g in gaps:
        motions.append(dict(n=X, gap=g, du=[g - prev, 0.0, 0.0]))
        prev = g
    cases.append(
        dict(
            head=[("name", "normal_approach_and_separation"),
                  ("what", "Fn = kn x overlap while the balls overlap, zero once they separate")],
            steps=run(base, ZERO, motions),
        )
    )
    # 2. shear at constant overlap: sticks, then slides at mu Fn; steady slip energy mu Fn |dus|
    du = [0.0, 4e-7, 2e-7]
    motions = [dict(n=X, gap=-2e-6, du=du) for _ in range(8)]
    kn, ks = stiff(base)
    cases.append(
        dict(
            head=[("name", "shear_stick_then_slide"),
                  ("what", "elastic shear -ks dus per step until |Fs| reaches mu Fn, then sliding; "
                           f"steady slip energy mu Fn |dus| = {0.4 * kn * 2e-6 * norm(du)!r} J")],
            steps=run(base, ZERO, motions),
        )
    )
    # 3. unloading lowers the Coulomb limit: the stored shear is cut back to the new mu Fn
    fs0 = [0.0, -0.6, 0.3]  # below mu Fn at 2 um overlap
    motions = [dict(n=X, gap=-2e-6, du=ZERO), dict(n=X, gap=-1e-6, du=[1e-6, 0.0, 0.0]),
               dict(n=X, gap=-0.5e-6, du=[0.5e-6, 0.0, 0.0])]
    cases.append(
        dict(
            head=[("name", "unloading_cuts_the_shear_force"), ("shear0", fs0),
                  ("what", "a stored shear force above the falling limit mu Fn is scaled down to it")],
            steps=run(base, fs0, motions),
        )
    )
    # 4. the stored shear force follows the turning contact plane (tilt, then twist)
    n0 = unit([2.0, 3.0, 6.0])
    n1 = rotated(n0, [1.0, -2.0, 0.5], 0.01)
    n2 = rotated(n1, [0.3, 0.2, -1.0], 0.02)
    t0 = unit(cross(n0, [0.0, 0.0, 1.0]))
    motions = [
        dict(n=n0, gap=-1.5e-6, du=mul(t0, 3e-7)),
        dict(n=n1, n_old=n0, gap=-1.5e-6, du=ZERO),
        dict(n=n1, gap=-1.5e-6, du=ZERO, twist=2e-5),
        dict(n=n2, n_old=n1, gap=-1.6e-6, du=mul(unit(cross(n2, t0)), 2e-7), twist=-1.5e-5),
    ]
    cases.append(
        dict(
            head=[("name", "shear_force_follows_the_contact_plane"),
                  ("what", "the stored shear force is rotated with the normal (0.01 rad, 0.02 rad "
                           "tilts) and the frame twist, keeping its length, before the new increment")],
            steps=run(base, ZERO, motions),
        )
    )
    # 5. frictionless contact: no shear force at all
    p0 = dict(base, fric=0.0)
    motions = [dict(n=X, gap=-1e-6, du=[0.0, 1e-7, 0.0]) for _ in range(2)]
    cases.append(
        dict(head=[("name", "frictionless"), ("what", "mu = 0 carries no shear force")],
             params=list(p0.items()), steps=run(p0, ZERO, motions))
    )
    write(
        "linear.toml",
        HEADER.format(model="linear contact model (src/models/linear/)", sections="§1.3-§1.5, §3.2-§3.3"),
        [("model", "linear"), ("tolerance", 1e-12)],
        list(base.items()),
        cases,
    )


# ---------------------------------------------------------------------------------------------
# parallel bond


def bond_file():
    base = dict(emod=1.1e9, kratio=3.0, rmul=0.9, r1=0.72e-3, r2=1.0e-3, ten=7e6, coh=5e6,
                fa_deg=15.0, mcf=0.7)

    def geometry(p):
        kn = p["emod"] / (p["r1"] + p["r2"])
        ks = kn / p["kratio"]
        rb = p["rmul"] * min(p["r1"], p["r2"])
        a = math.pi * rb * rb
        i = math.pi * rb ** 4 / 4.0
        return kn, ks, rb, a, i, 2.0 * i

    def run(p, motions):
        kn, ks, rb, a, i, j = geometry(p)
        tan_fa = math.tan(math.radians(p["fa_deg"]))
        beta, ten, coh = p["mcf"], p["ten"], p["coh"]
        fn, fs, mt, mb = 0.0, ZERO, 0.0, ZERO
        broken = False
        steps = []
        for m in motions:
            if broken:
                break
            n, n_old = m["n"], m.get("n_old", m["n"])
            twist, du, dth = m.get("twist", 0.0), m["du"], m.get("dtheta", ZERO)
            dun = dot(du, n)
            dus = sub(du, mul(n, dun))
            dtt = dot(dth, n)
            dtb = sub(dth, mul(n, dtt))
            fn = fn - kn * a * dun
            fs = sub(carry(fs, n_old, n, twist), mul(dus, ks * a))
            mt = mt - ks * j * dtt
            mb = sub(carry(mb, n_old, n, twist), mul(dtb, kn * i))
            sigma = -fn / a + beta * norm(mb) * rb / i
            tau = norm(fs) / a + beta * abs(mt) * rb / j
            tau_c = coh - min(-fn / a, ten) * tan_fa
            energy = 0.5 * (fn * fn / (kn * a) + dot(fs, fs) / (ks * a) + mt * mt / (ks * j)
                            + dot(mb, mb) / (kn * i))
            away(sigma, ten)
            away(tau, tau_c)
            if sigma >= ten:
                outcome = "tensile"
            elif tau >= tau_c:
                outcome = "shear"
            else:
                outcome = "intact"
            step = [("n", n)]
            if n_old != n:
                step.append(("n_old", n_old))
            if twist != 0.0:
                step.append(("twist", twist))
            step += [("du", du), ("dtheta", dth), ("outcome", outcome), ("normal", fn),
                     ("shear", fs), ("twist_moment", mt), ("bend", mb), ("sigma", sigma),
                     ("tau", tau), ("tau_c", tau_c), ("energy", energy)]
            steps.append(step)
            if outcome != "intact":
                broken = True
        return steps

    kn, ks, rb, a, i, j = geometry(base)
    tan_fa = math.tan(math.radians(base["fa_deg"]))
    n = unit([2.0, 3.0, 6.0])
    t1 = unit(cross(n, [0.0, 0.0, 1.0]))
    t2 = cross(n, t1)
    cases = []
    # 1. opening and closing along n: Fn = -kn A (sum of dun); sigma = -Fn/A; tau_c moves with Fn
    motions = [dict(n=n, du=mul(n, d)) for d in [2e-6, 2e-6, -6e-6, 1e-6]]
    cases.append(dict(head=[("name", "normal_opening_and_closing"),
                            ("what", "normal force -kn A dun per step, tension and compression; "
                                     "tau_c = c - sigma_n tan(phi) follows the sign")],
                      steps=run(base, motions)))
    # 2. all four increments at once, no coupling between them
    motions = [dict(n=n, du=add(add(mul(n, -1e-6), mul(t1, 2e-6)), mul(t2, -1e-6)),
                    dtheta=add(add(mul(n, 2e-4), mul(t1, -1e-4)), mul(t2, 3e-4)))
               for _ in range(3)]
    cases.append(dict(head=[("name", "shear_twist_bend_combined"),
                            ("what", "normal, shear, twist and bending increments together")],
                      steps=run(base, motions)))
    # 3. stored shear force and bending moment follow the turning plane
    n1 = rotated(n, [1.0, 0.0, -0.4], 0.02)
    motions = [
        dict(n=n, du=add(mul(n, 1e-6), mul(t1, 2e-6)), dtheta=add(mul(t2, 2e-4), mul(n, 1e-4))),
        dict(n=n1, n_old=n, du=ZERO, dtheta=ZERO),
        dict(n=n1, du=ZERO, dtheta=ZERO, twist=1e-5),
        dict(n=n1, du=mul(unit(cross(n1, t1)), 1e-6), dtheta=mul(unit(cross(n1, t2)), 1e-4)),
    ]
    cases.append(dict(head=[("name", "carry_on_tilt_and_twist"),
                            ("what", "F_s and M_b are rotated with the normal (0.02 rad) and the frame "
                                     "twist; F_n and M_t need no rotation")],
                      steps=run(base, motions)))
    # 4. bending under tension breaks in tension (beta = 0.7 weights the moment)
    motions = [dict(n=X, du=[1e-6, 0.0, 0.0], dtheta=[0.0, 2.5e-3, 0.0]) for _ in range(6)]
    cases.append(dict(head=[("name", "tensile_break_by_bending"),
                            ("what", "sigma = -Fn/A + beta |Mb| R/I reaches sigma_c: tensile break; "
                                     "the last step lists the forces that broke the bond")],
                      steps=run(base, motions)))
    # 5. shear under compression breaks in shear at (c + |sigma_n| tan phi) A
    sigma_n = -10e6
    motions = [dict(n=X, du=[sigma_n / kn, 0.0, 0.0])]
    d = 5e-6
    motions += [dict(n=X, du=[0.0, 0.0, d]) for _ in range(8)]
    cases.append(dict(head=[("name", "shear_break_under_compression"),
                            ("what", "10 MPa mean compression raises tau_c to c + 10 MPa tan(phi) = "
                                     f"{base['coh'] + 10e6 * tan_fa!r} Pa")],
                      steps=run(base, motions)))
    # 6. shear under tension breaks earlier (sigma_n = +4 MPa)
    motions = [dict(n=X, du=[4e6 / kn, 0.0, 0.0])]
    motions += [dict(n=X, du=[0.0, -d, 0.0]) for _ in range(8)]
    cases.append(dict(head=[("name", "shear_break_under_tension"),
                            ("what", "4 MPa mean tension lowers tau_c to c - 4 MPa tan(phi)")],
                      steps=run(base, motions)))
    # 7. twist to failure (beta = 0.7 weights the twisting moment)
    motions = [dict(n=n, du=ZERO, dtheta=mul(n, -1.2e-2)) for _ in range(8)]
    cases.append(dict(head=[("name", "twist_break"),
                            ("what", "tau = beta |Mt| R/J reaches c: shear break")],
                      steps=run(base, motions)))
    write(
        "parallel_bond.toml",
        HEADER.format(model="linear parallel bond (src/models/parallel_bond/)",
                      sections="§1.3-§1.5, §4.1-§4.6"),
        [("model", "parallel_bond"), ("tolerance", 1e-12)],
        list(base.items()),
        cases,
    )


# ---------------------------------------------------------------------------------------------
# smooth joint


def joint_file():
    base = dict(kn=6e11, ks=2e11, rmul=1.0, r1=0.72e-3, r2=0.9e-3, ten=4e6, coh=6e6, fa_deg=20.0,
                fric=0.5, da_deg=8.0)

    def run(p, nj, force0, bonded, moves):
        rad = p["rmul"] * min(p["r1"], p["r2"])
        a = math.pi * rad * rad
        kna, ksa = p["kn"] * a, p["ks"] * a
        tan_fa, tan_da = math.tan(math.radians(p["fa_deg"])), math.tan(math.radians(p["da_deg"]))
        fn = dot(force0, nj)
        fs = sub(force0, mul(nj, fn))
        slip = 0.0
        steps = []
        for du in moves:
            dun = dot(du, nj)
            dus = sub(du, mul(nj, dun))
            fn = fn - kna * dun
            trial = sub(fs, mul(dus, ksa))
            broke, b_fn, b_fs, b_e = "none", 0.0, ZERO, 0.0
            out = None
            if bonded:
                away(-fn / a, p["ten"])
                away(norm(trial), (p["coh"] + fn / a * tan_fa) * a)
                if -fn / a >= p["ten"]:
                    broke = "tensile"
                elif norm(trial) >= (p["coh"] + fn / a * tan_fa) * a:
                    broke = "shear"
                if broke != "none":
                    b_fn, b_fs = fn, trial
                    b_e = 0.5 * (fn * fn / kna + dot(trial, trial) / ksa)
                    bonded = False
                else:
                    fs = trial
                    out = (fn, fs, 0.0)
            if out is None:
                if fn <= 0.0:
                    fs = ZERO
                    out = (0.0, ZERO, 0.0)
                else:
                    limit = p["fric"] * fn
                    mag = norm(trial)
                    away(mag, limit)
                    if mag > limit:
                        ds = (mag - limit) / ksa
                        fs = mul(trial, limit / mag)
                        e = limit * ds
                        slip += ds
                        fn = fn + kna * tan_da * ds
                    else:
                        fs, e = trial, 0.0
                    out = (fn, fs, e)
            step = [("du", du), ("normal", out[0]), ("shear", out[1]), ("slip_energy", out[2]),
                    ("broke", broke)]
            if broke != "none":
                step += [("break_normal", b_fn), ("break_shear", b_fs), ("break_energy", b_e)]
            step += [("normal_elastic", fn), ("slip", slip), ("bonded", bonded)]
            steps.append(step)
        return steps

    # joint normal from dip 60 deg and dip direction 30 deg (§5.1)
    dip, ddir = math.radians(60.0), math.radians(30.0)
    nj = [math.sin(dip) * math.sin(ddir), math.sin(dip) * math.cos(ddir), math.cos(dip)]
    s1 = unit(cross(nj, [0.0, 0.0, 1.0]))
    s2 = cross(nj, s1)
    rad = min(base["r1"], base["r2"])
    a = math.pi * rad * rad
    cases = []

    def case(name, what, force0, bonded, moves, params=None):
        p = dict(base, **(params or {}))
        c = dict(head=[("name", name), ("what", what), ("joint_normal", nj), ("force0", force0),
                       ("bonded", bonded)],
                 steps=run(p, nj, force0, bonded, moves))
        if params:
            c["params"] = list(p.items())
        cases.append(c)

    # 1. installation from a contact force, then elastic bonded motion
    f0 = add(mul(nj, 2.0), mul(s1, 0.5))
    case("installed_from_contact_force",
         "the joint starts from the contact force (no jolt), then bonded elastic increments along "
         "and across the joint; no moment",
         f0, True,
         [ZERO, mul(nj, -1e-7), add(mul(s1, 3e-7), mul(s2, -2e-7)), mul(nj, 3e-7),
          add(mul([1.0, 0.0, 0.0], 2e-7), mul([0.0, 0.0, 1.0], -1e-7))])
    # 2. bonded shear break under compression, slip and dilation in the same step, then sliding
    close = -5e6 / base["kn"]
    case("bonded_shear_break_then_slip",
         "5 MPa joint compression, shear until |Fs| >= (c + sigma_n tan(phi)) A; the broken joint "
         "slides at mu Fn and dilates (psi = 8 deg) within the same step, then keeps sliding",
         ZERO, True,
         [mul(nj, close)] + [mul(s1, 1.2e-5) for _ in range(5)] + [mul(s2, 5e-6), mul(s2, 5e-6)])
    # 3. bonded tensile break, open joint, closing again
    case("bonded_tensile_break_then_reclose",
         "opening until -Fn/A >= sigma_c: tensile break, the joint carries nothing while open and "
         "closes again where its faces meet (no tension)",
         ZERO, True,
         [mul(nj, 3e-6), mul(nj, 4e-6), mul(nj, 1e-6), mul(nj, -9e-6), mul(nj, -0.5e-6),
          add(mul(nj, -0.5e-6), mul(s1, 1e-6))])
    # 4. T11: unbonded slip with dilation, mu = tan 30 deg, psi = 10 deg
    case("unbonded_slip_with_dilation",
         "T11: mu = tan 30 deg, psi = 10 deg; after a slip ds, Fn rises by kn A tan(psi) ds",
         mul(nj, 3.0), False,
         [mul(s2, 4e-6), mul(s2, 4e-6), mul(s2, 1e-6), mul(s1, 3e-6), mul(nj, 2e-6)],
         params=dict(fric=math.tan(math.radians(30.0)), da_deg=10.0))
    # 5. a joint inclined to the contact normal: pure joint-plane motion never changes Fn
    case("sliding_along_the_plane_does_not_climb",
         "without dilation, motion in the joint plane leaves Fn unchanged however the balls move "
         "relative to their contact normal",
         mul(nj, 1.5), False,
         [mul(s1, 2e-6), mul(s1, 2e-6), mul(s1, 2e-6), mul(add(s1, s2), 1e-6)],
         params=dict(da_deg=0.0))
    write(
        "smooth_joint.toml",
        HEADER.format(model="smooth-joint model (src/models/smooth_joint/)",
                      sections="§5.1-§5.3"),
        [("model", "smooth_joint"), ("tolerance", 1e-12)],
        list(base.items()),
        cases,
    )

# ---------------------------------------------------------------------------------------------
# flat joint


def flat_joint_file():
    """Flat joint (docs/models/flat_joint.md): element geometry from the annular-sector area
    moments; bonded elements by those closed forms; unbonded elements by adaptive mpmath
    quadrature (30 digits) of min(g, 0) over the element, the angular range split wherever the
    compressed radial range changes form (located by bisection), so nothing here shares the
    engine's closed forms for partly open elements."""
    import mpmath

    mpmath.mp.dps = 30
    base = dict(emod=1.1e9, kratio=2.5, rmul=0.9, r1=0.72e-3, r2=0.9e-3, nr=2, nal=3, ten=6e6,
                coh=8e6, fa_deg=20.0, fric=0.5)

    def elements(p, radius):
        out = []
        nr, nal = p["nr"], p["nal"]
        for e in range(nr * nal):
            ring, sector = e // nal, e % nal
            r1, r2 = radius * ring / nr, radius * (ring + 1) / nr
            a1, a2 = 2 * math.pi * sector / nal, 2 * math.pi * (sector + 1) / nal
            area = 0.5 * (a2 - a1) * (r2 * r2 - r1 * r1)
            k3, k4 = (r2 ** 3 - r1 ** 3) / 3.0, (r2 ** 4 - r1 ** 4) / 4.0
            sx = k3 * (math.sin(a2) - math.sin(a1))
            sy = k3 * (math.cos(a1) - math.cos(a2))
            d = a2 - a1
            s2 = math.sin(2 * a2) - math.sin(2 * a1)
            iss, itt = k4 * (d / 2 + s2 / 4), k4 * (d / 2 - s2 / 4)
            ist = k4 * (math.sin(a2) ** 2 - math.sin(a1) ** 2) / 2
            out.append(dict(r1=r1, r2=r2, a1=a1, a2=a2, area=area, sx=sx, sy=sy, iss=iss,
                            itt=itt, ist=ist, cs=sx / area, ct=sy / area))
        return out

    def linear_integrals(gs, ws, wt, el):
        """(∫g, ∫g s, ∫g t, ∫g²) over the whole element, g = gs + ws s + wt t."""
        return (gs * el["area"] + ws * el["sx"] + wt * el["sy"],
                gs * el["sx"] + ws * el["iss"] + wt * el["ist"],
                gs * el["sy"] + ws * el["ist"] + wt * el["itt"],
                gs * gs * el["area"] + 2 * gs * (ws * el["sx"] + wt * el["sy"])
                + ws * ws * el["iss"] + 2 * ws * wt * el["ist"] + wt * wt * el["itt"])

    def compressed_integrals(gs, ws, wt, el):
        """The same over the part of the element where g < 0, numerically."""
        gs, ws, wt = mpmath.mpf(gs), mpmath.mpf(ws), mpmath.mpf(wt)
        r1, r2 = mpmath.mpf(el["r1"]), mpmath.mpf(el["r2"])

        def radial_range(al):
            c = ws * mpmath.cos(al) + wt * mpmath.sin(al)
            lo, hi = r1, r2
            if c > 0:
                hi = min(hi, -gs / c)
            elif c < 0:
                lo = max(lo, -gs / c)
            elif gs >= 0:
                return None
            return (lo, hi) if hi > lo else None

        def form(al):
            rr = radial_range(al)
            if rr is None:
                return 0
            return (1 if rr[0] == r1 else 2) + (3 if rr[1] == r2 else 5)

        # split the angular range where the form of the radial range changes
        a1, a2 = mpmath.mpf(el["a1"]), mpmath.mpf(el["a2"])
        grid = [a1 + (a2 - a1) * k / 720 for k in range(721)]
        cuts = [a1]
        for x, y in zip(grid, grid[1:]):
            if form(x) != form(y):
                lo, hi = x, y
                for _ in range(120):
                    m = (lo + hi) / 2
                    if form(m) == form(x):
                        lo = m
                    else:
                        hi = m
                cuts.append((lo + hi) / 2)
        cuts.append(a2)

        def ray(al, q):
            rr = radial_range(al)
            if rr is None:
                return 0
            ca, sa = mpmath.cos(al), mpmath.sin(al)
            def f(r):
                g = gs + (ws * ca + wt * sa) * r
                return [g, g * r * ca, g * r * sa, g * g][q] * r
            return mpmath.quad(f, [rr[0], rr[1]])

        return tuple(float(mpmath.quad(lambda al: ray(al, q), cuts)) for q in range(4))

    def perpendicular(n):
        ax = [abs(n[0]), abs(n[1]), abs(n[2])]
        if ax[0] <= ax[1] and ax[0] <= ax[2]:
            a = [1.0, 0.0, 0.0]
        elif ax[1] <= ax[2]:
            a = [0.0, 1.0, 0.0]
        else:
            a = [0.0, 0.0, 1.0]
        return unit(cross(n, a))

    def run(p, n0, gap_install, force0, bonded, motions):
        kn = p["emod"] / (p["r1"] + p["r2"])
        ks = kn / p["kratio"]
        radius = p["rmul"] * min(p["r1"], p["r2"])
        area = math.pi * radius * radius
        tan_fa = math.tan(math.radians(p["fa_deg"]))
        els = elements(p, radius)
        comp = max(dot(force0, n0), 0.0)
        gap0 = gap_install + comp / (kn * area)
        shear0 = sub(force0, mul(n0, dot(force0, n0)))
        shear = [mul(shear0, el["area"] / area) for el in els]
        bond = ["bonded" if bonded else "unbonded" for _ in els]
        axis = perpendicular(n0)
        bend = ZERO
        steps = []
        for m in motions:
            n, n_old = m["n"], m.get("n_old", m["n"])
            twist, gap = m.get("twist", 0.0), m["gap"]
            du, dth = m.get("du", ZERO), m.get("dtheta", ZERO)
            axis = unit(carry(axis, n_old, n, twist))
            dtt = dot(dth, n)
            bend = add(carry(bend, n_old, n, twist), sub(dth, mul(n, dtt)))
            gs = gap - gap0
            s_ax, t_ax = axis, cross(n, axis)
            w = cross(n, bend)
            ws, wt = dot(w, s_ax), dot(w, t_ax)
            dus = sub(du, mul(n, dot(du, n)))
            force, moment, slip, breaks = ZERO, ZERO, 0.0, []

            def normal(e, is_bonded):
                ints = (linear_integrals if is_bonded else compressed_integrals)(gs, ws, wt, els[e])
                fn = kn * ints[0]
                mom = add(mul(cross(s_ax, n), -kn * ints[1]), mul(cross(t_ax, n), -kn * ints[2]))
                return fn, mom, 0.5 * kn * ints[3]

            for e, el in enumerate(els):
                pc = add(mul(s_ax, el["cs"]), mul(t_ax, el["ct"]))
                ksa = ks * el["area"]
                old = carry(shear[e], n_old, n, twist) if shear[e] != ZERO else ZERO
                due = add(dus, mul(cross(n, pc), dtt))
                trial = sub(old, mul(due, ksa))
                is_bonded = bond[e] == "bonded"
                was_bonded = is_bonded
                fn, mom, en = normal(e, is_bonded)
                new = trial
                if is_bonded:
                    sigma = fn / el["area"]
                    tau = norm(trial) / el["area"]
                    away(sigma, p["ten"])
                    mode = None
                    if sigma >= p["ten"]:
                        mode = "tensile"
                    else:
                        away(tau, p["coh"] - sigma * tan_fa)
                        if tau >= p["coh"] - sigma * tan_fa:
                            mode = "shear"
                    if mode:
                        before = en + 0.5 * dot(trial, trial) / ksa
                        bond[e] = "broken_" + mode
                        is_bonded = False
                        b_normal = -fn
                        fn, mom, en = normal(e, False)
                        limit = p["fric"] * max(-fn, 0.0)
                        if norm(trial) > limit:
                            new = mul(trial, limit / norm(trial)) if norm(trial) > 0 else ZERO
                        after = en + 0.5 * dot(new, new) / ksa
                        breaks.append((e, mode, b_normal, trial, max(before - after, 0.0)))
                if not was_bonded:
                    limit = p["fric"] * max(-fn, 0.0)
                    if dot(trial, trial) > limit * limit:
                        away(norm(trial), limit)
                        new = mul(trial, limit / norm(trial))
                        slip += (-0.5 * dot(add(old, new), due)
                                 - 0.5 * (dot(new, new) - dot(old, old)) / ksa)
                shear[e] = new
                force = add(force, sub(new, mul(n, fn)))
                moment = add(moment, add(mom, cross(pc, new)))
            energy = 0.0
            for e, el in enumerate(els):
                en = normal(e, bond[e] == "bonded")[2]
                energy += en + 0.5 * dot(shear[e], shear[e]) / (ks * el["area"])
            step = [("n", n)]
            if "n_old" in m:
                step.append(("n_old", n_old))
            step += [("twist", twist), ("gap", gap), ("du", du), ("dtheta", dth),
                     ("force", force), ("moment", moment), ("slip_energy", slip),
                     ("broken", [b[0] for b in breaks]), ("modes", [b[1] for b in breaks]),
                     ("break_normal", [b[2] for b in breaks]),
                     ("break_shear", [b[3] for b in breaks]),
                     ("break_energy", [b[4] for b in breaks]),
                     ("surface_gap", gs), ("bend", bend), ("bonds", list(bond)),
                     ("energy", energy)]
            steps.append(step)
        return steps

    kn = base["emod"] / (base["r1"] + base["r2"])
    rad = base["rmul"] * min(base["r1"], base["r2"])
    cases = []

    def case(name, what, n0, gap_install, force0, bonded, motions):
        cases.append(dict(head=[("name", name), ("what", what), ("n0", n0),
                                ("gap0", gap_install), ("force0", force0), ("bonded", bonded)],
                          steps=run(base, n0, gap_install, force0, bonded, motions)))

    # 1. installed from a contact force, then bonded motion with a tilting normal and twist
    n1 = rotated(X, [0.0, 0.3, 1.0], 0.012)
    n2 = rotated(n1, [0.2, 1.0, -0.4], 0.02)
    g0 = -2e-6
    case("bonded_from_contact_force_tilt_twist",
         "starts from the contact force (no jolt); then every kind of increment at once while the "
         "normal tilts and the frame twists, so the axis, the bend rotation and every element's "
         "shear force are carried; all elements stay bonded",
         X, g0, [1.8, 0.3, -0.2], True,
         [dict(n=X, gap=g0),
          dict(n=n1, n_old=X, twist=4e-5, gap=g0 - 3e-7, du=[0.0, 4e-7, -2e-7],
               dtheta=[2e-4, -3e-4, 1.5e-4]),
          dict(n=n2, n_old=n1, twist=-3e-5, gap=g0 + 2e-7, du=mul(cross(n2, X), 5e-7),
               dtheta=[-1e-4, 2e-4, 2.5e-4])])
    # 2. bending breaks elements one by one; the broken ones are partly open
    bend_step = [0.0, 6e-3, 2.5e-3]
    case("bending_breaks_elements_then_partial_contact",
         "a compressed bonded joint bent about an in-plane axis: elements break in tension one "
         "after another; broken elements press only where their gap is negative (partly open "
         "elements, no tension)",
         X, 0.0, ZERO, True,
         [dict(n=X, gap=-1.5e-6)] + [dict(n=X, gap=-1.5e-6, dtheta=bend_step) for _ in range(7)])
    # 3. unbonded, tilted, sliding
    case("unbonded_tilted_sliding",
         "an unbonded joint pressed together and tilted so that part of it is open; shear "
         "increments make the loaded elements slide at mu times their own compression",
         X, 0.0, ZERO, False,
         [dict(n=X, gap=-0.4e-6, dtheta=[0.0, 1.5e-3, 0.0])]
         + [dict(n=X, gap=-0.4e-6, du=[0.0, 0.0, 3e-7]) for _ in range(5)]
         + [dict(n=X, gap=-0.4e-6, du=[0.0, 2e-7, -1e-7], dtheta=[1e-4, 0.0, 0.0])])
    # 4. shear break under compression, then friction
    sigma = -6e6
    case("shear_break_under_compression_then_slide",
         "6 MPa compression raises the element shear strength to c - sigma tan(phi); every element "
         "breaks in shear in the same step and then slides at mu times its compression",
         X, 0.0, ZERO, True,
         [dict(n=X, gap=sigma / kn)]
         + [dict(n=X, gap=sigma / kn, du=[0.0, 7e-6, 0.0]) for _ in range(6)])
    write(
        "flat_joint.toml",
        HEADER.format(model="flat-joint model (src/models/flat_joint/)",
                      sections="§1.3-§1.5, §6 and docs/models/flat_joint.md"),
        [("model", "flat_joint"), ("tolerance", 1e-12)],
        list(base.items()),
        cases,
    )



HEADER = """
Golden values for the {model}.

Derived independently of the Rust code by tests/data/derive_golden.py (run once by hand), which
applies the formulas of physics.md {sections} step by step in plain IEEE-double Python, with
exact axis-angle rotations for the contact-plane carry; see that script's docstring for every
formula. The test tests/suite/golden.rs feeds each step's inputs to the model function and
compares each output with |actual - expected| <= tolerance * |expected| + floor, where floor is
the absolute allowance of that kind of quantity in [floor] (1e-12 of its typical size here, for
components that are zero up to round-off); vectors compare by the length of the difference.

Units SI: m, N, N m, Pa, J; angles in degrees only in *_deg keys. Kinematic inputs of a step:
n (unit contact normal now), n_old (the normal of the previous step, default n), twist (rotation
of the contact plane about n during the step, rad), gap (m), du (relative displacement increment
of ball 2 at the contact point, m), dtheta (relative rotation increment, rad). Forces are the
forces on ball 2, normal forces positive in compression (physics.md §1.4).
"""

if __name__ == "__main__":
    linear_file()
    bond_file()
    joint_file()
    flat_joint_file()
