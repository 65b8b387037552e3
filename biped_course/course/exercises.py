"""Autograded exercises: ``check_...()`` functions the chapter notebooks call.

Each check prints what is right or wrong in the student's answer, with a hint, and
returns True or False.  The solutions (``notebooks/solutions/``) run through the same
checks in CI.
"""
from __future__ import annotations

import numpy as np

from ..errors import DesignError

OK, NO = "\u2714", "\u2718"


def _report(ok, msg):
    print(f"{OK if ok else NO} {msg}")
    return bool(ok)


def _array(answer, shape, name):
    try:
        a = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return None, _report(False, f"{name} must be numbers, got {answer!r}")
    if a.shape != shape:
        return None, _report(False, f"{name} has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        return None, _report(False, f"{name} contains NaN or inf")
    return a, None


def _scalar(answer, name, kind=float):
    """(value, None), or (None, False) after telling the student what is wrong."""
    try:
        v = kind(answer)
    except (TypeError, ValueError):
        kind_name = "a whole number" if kind is int else "a number"
        return None, _report(False, f"{name} must be {kind_name}, got {answer!r}")
    if not np.isfinite(v):
        return None, _report(False, f"{name} must be finite, got {answer!r}")
    return v, None


def _check_scalar(answer, name, ref, tol, right, wrong):
    """Compare a number with the reference; ``right``/``wrong`` are the messages."""
    v, bad = _scalar(answer, name)
    if v is None:
        return bad
    return _report(True, right) if abs(v - ref) < tol else _report(False, wrong)


def _angles_equal(a, b, tol):
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))).max() < tol


# -- chapter 1: coordinates ---------------------------------------------------------
def check_shape_to_relative(q_shape, q_rel):
    """Chapter 1: q_rel are the DH relative coordinates of the dof-5 pose q_shape.

    Accepts five relative angles and compares them, modulo 2 pi, with
    ``shape2rel(q_shape)``; the feedback names the wrong entries, with a hint for
    the swing knee and a reminder of q_rel = R q_shape + phi (2.25).

    Parameters
    ----------
    q_shape : array_like, shape (5,)
        The pose in shape coordinates [rad].
    q_rel : array_like, shape (5,)
        The student's relative (DH) coordinates of that pose [rad].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..model.kinematics import shape2rel
    q_rel, bad = _array(q_rel, (5,), "q_rel")
    if q_rel is None:
        return bad
    ref = shape2rel(q_shape)
    if _angles_equal(q_rel, ref, 1e-6):
        return _report(True, "right: these DH angles give the same robot (angles are equal "
                             "modulo 2 pi)")
    wrong = [i + 1 for i in range(5) if not _angles_equal(q_rel[i], ref[i], 1e-6)]
    hint = " Look at the swing knee: its DH angle is -q4 (errata 8)." if wrong == [4] else ""
    return _report(False, f"q_rel{wrong} are off.{hint} Recall q_rel = R q_shape + phi (2.25).")


def check_hip_position(p_hip, dof=3, q=None):
    """Chapter 1: the hip position of the thesis's dof-3 initial pose (2.22).

    Accepts an (x, y) point and compares it with the hip of the thesis model
    (preset ``thesis3``, thesis convention); the feedback spots a flipped sign or
    points back to (2.22).

    Parameters
    ----------
    p_hip : array_like, shape (2,)
        The student's hip position (x, y) [m], with the stance foot at the origin.
    dof : int, optional
        Not used: the reference is always the dof-3 thesis model.
    q : array_like, shape (3,), optional
        The pose [rad] in shape coordinates; None takes the thesis's initial pose.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..model.loader import numeric_model
    from ..model.presets import preset
    p_hip, bad = _array(p_hip, (2,), "p_hip")
    if p_hip is None:
        return bad
    th = preset("thesis3")
    m = numeric_model(3, th["params"], convention="thesis")
    ref = m.positions(th["q0"] if q is None else q)[1]
    if np.allclose(p_hip, ref, atol=1e-6):
        return _report(True, f"right: the hip is at ({ref[0]:.4f}, {ref[1]:.4f}) m")
    if np.allclose(p_hip, -ref, atol=1e-6):
        return _report(False, "the sign is flipped: p1 = l1 [cos(-pi/2 - q1 - q3), "
                              "sin(-pi/2 - q1 - q3)] points from the foot up to the hip")
    return _report(False, f"not quite: check (2.22) with q1 + q3 = {th['q0'][0] + th['q0'][2]:.4f}")


#: dof-5 poses check_shape_to_dh and check_swing_foot try (hidden tests use others)
_POSES_5 = ((0.1, 2.9, 3.4, 0.5, 0.2), (0.3, 2.6, 3.7, 0.9, -0.1), (-0.2, 3.3, 2.8, 0.4, 0.35))


def check_shape_to_dh(shape_to_dh):
    """Chapter 1: a function converting dof-5 shape coordinates to DH angles (2.25).

    Calls ``shape_to_dh(q_shape)`` at a few poses and compares each result with
    :func:`~biped_course.model.kinematics.shape2rel` modulo 2 pi (through
    :func:`check_shape_to_relative`, whose feedback names the wrong entries and spots
    the swing knee's sign, erratum 8).

    Parameters
    ----------
    shape_to_dh : callable
        ``shape_to_dh(q_shape) -> q_rel``, both arrays of shape (5,) [rad].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    if not callable(shape_to_dh):
        return _report(False, f"pass your function itself, shape_to_dh, not {shape_to_dh!r}")
    for q in _POSES_5:
        try:
            q_rel = shape_to_dh(np.array(q))
        except NotImplementedError:
            return _report(False, "not implemented yet: write the body of shape_to_dh")
        except Exception as err:          # noqa: BLE001 -- the student's code may raise anything
            return _report(False, f"shape_to_dh({q}) raised {type(err).__name__}: {err}")
        print(f"q_shape = {q}:", end=" ")
        if not check_shape_to_relative(q, q_rel):
            return False
    return _report(True, f"right at all {len(_POSES_5)} poses")


def _rabbit_like(l):
    """Rabbit's parameters with the link lengths l (5,) [m]; centres of mass kept inside."""
    from ..model.presets import preset
    p = dict(preset("rabbit")["params"])
    for i, li in enumerate(l, start=1):
        p[f"c{i}"] = p[f"c{i}"] * li / p[f"l{i}"]
        p[f"l{i}"] = float(li)
    return p


#: link lengths check_swing_foot tries: Rabbit's, and all five different
_LENGTHS_5 = ((0.4, 0.4, 0.4, 0.4, 0.625), (0.45, 0.5, 0.35, 0.3, 0.6))


def check_swing_foot(swing_foot):
    """Chapter 1: forward kinematics of the dof-5 swing foot in shape coordinates.

    Calls ``swing_foot(q, l)`` at a few poses and two sets of link lengths (all five
    different in the second) and compares with the package's compiled kinematics.
    The feedback spots a mirrored x (the angles turn clockwise), a foot placed from
    the wrong end of the chain, a knee angle left out, and lengths mixed up.

    Parameters
    ----------
    swing_foot : callable
        ``swing_foot(q, l) -> (x, y)`` with q the shape coordinates (5,) [rad] and l the
        link lengths [l1, ..., l5] [m] (stance shin, stance thigh, swing thigh, swing
        shin, torso); the stance foot is at the origin.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..model.loader import numeric_model
    if not callable(swing_foot):
        return _report(False, f"pass your function itself, swing_foot, not {swing_foot!r}")
    for l in _LENGTHS_5:
        m = numeric_model(5, _rabbit_like(l))
        for q0 in _POSES_5:
            q = np.array(q0)
            try:
                p = swing_foot(q.copy(), list(l))
            except NotImplementedError:
                return _report(False, "not implemented yet: write the body of swing_foot")
            except Exception as err:      # noqa: BLE001 -- the student's code may raise anything
                return _report(False, f"swing_foot({q0}, {l}) raised "
                                      f"{type(err).__name__}: {err}")
            p, bad = _array(p, (2,), "the swing foot")
            if p is None:
                return bad
            pts = m.positions(q)
            ref = pts[4]
            if np.allclose(p, ref, atol=1e-9):
                continue
            where = f"at q = {q0} with l = {l}"
            if np.allclose(p, [-ref[0], ref[1]], atol=1e-9):
                return _report(False, f"x is mirrored {where}: shape angles turn clockwise from "
                                      "the upward vertical, so a link at angle psi points along "
                                      "[sin psi, cos psi]")
            if np.allclose(p, -ref, atol=1e-9):
                return _report(False, f"the sign is flipped {where}: walk from the stance foot "
                                      "up to the hip (against the stance links' direction), "
                                      "then down the swing leg (along its links)")
            if np.allclose(p, pts[3], atol=1e-9):
                return _report(False, f"that is the swing knee {where}: add the swing shin, "
                                      "l4 along psi4 = q3 + q4 + q5")
            hip = pts[2]
            err_hip = np.abs(p - ref).max()
            return _report(False, f"the foot is off by {err_hip:.4f} m {where} (should be "
                                  f"({ref[0]:.4f}, {ref[1]:.4f})). Check the hip first: it "
                                  f"should be at ({hip[0]:.4f}, {hip[1]:.4f}); the link "
                                  "directions are psi = [q1 + q2 + q5, q2 + q5, q3 + q5, "
                                  "q3 + q4 + q5, q5], each link with its own length")
    return _report(True, f"right at {len(_POSES_5)} poses and {len(_LENGTHS_5)} sets of link "
                         "lengths")


# -- chapter 2: Lagrange --------------------------------------------------------------
#: D(1,1) of the physical dof-3 model, term by term: (symbol, its coefficient as a
#: string in the model's symbols, what the term is).  c1 is measured from the hip, so
#: the stance leg's centre of mass is l1 - c1 from the foot it turns about.
_D11_TERMS = (
    ("J1", "1", "the stance leg turns at dq1 when only q1 moves: J1 dq1^2 / 2, so J1 "
                "counts once"),
    ("m1", "(l1 - c1)**2", "the stance leg's centre of mass circles the foot at radius "
                           "l1 - c1 (c1 is measured from the hip, so it is l1 - c1 from "
                           "the foot)"),
    ("m2", "l1**2", "the swing leg rides on the hip, which circles the foot at radius l1; "
                    "it translates without turning (q2 is its angle from the torso, and "
                    "the torso angle q3 is held), so its whole mass counts at l1"),
    ("m3", "l1**2", "the torso rides on the hip too (q3 is held, so it does not turn): "
                    "its whole mass counts at l1"),
    ("J2", "0", "the swing leg does not turn when only q1 moves (its absolute angle is "
                "q2 + q3, and q2 is measured from the torso, not from the stance leg): "
                "no J2 term"),
    ("J3", "0", "the torso does not turn when only q1 moves (its angle is q3, absolute): "
                "no J3 term. The whole robot turns rigidly with q3, not with q1"),
)
_D11_RIGHT = "J1 + m1 (l1 - c1)^2 + (m2 + m3) l1^2"


def _read_model_expr(expr, P):
    """The student's expression with its symbols replaced by the model's (same names).

    Returns (expression, None), or (None, message) when it cannot be read."""
    import sympy as sp
    if expr is None:
        return None, "no answer yet: replace None by your expression, e.g. P['J1'] + ..."
    try:
        e = sp.sympify(expr, locals=dict(P)) if isinstance(expr, str) else sp.sympify(expr)
    except (sp.SympifyError, TypeError, SyntaxError):
        return None, f"could not read {expr!r} as a sympy expression"
    if not isinstance(e, sp.Expr):
        return None, f"could not read {expr!r} as a sympy expression"
    # a Symbol("m1") without the model's assumptions is still the student's m1
    e = e.subs({s: P[s.name] for s in e.free_symbols if s.name in P and s != P[s.name]})
    return e, None


def check_D11_physical(expr):
    """Chapter 2: D[0, 0] of the physical dof-3 model.

    The right answer is J1 + m1 (l1 - c1)^2 + (m2 + m3) l1^2 (c1 is measured from the
    hip, as everywhere in the package): when only q1 turns, the stance leg rotates
    about the foot and the swing leg and torso translate with the hip.  The check
    accepts a sympy expression (or a string sympy can read) in the model's symbols,
    compares it with the derived ``derive(3).D[0, 0]`` (by expanding the difference, a
    polynomial: D[0, 0] does not depend on q), and the feedback states the right
    expression and names each term that is missing, extra or wrong: the coefficient of
    every mass and inertia is compared with the terms of the right answer.

    Parameters
    ----------
    expr : sympy.Expr or str
        The student's D[0, 0] [kg m^2], a sympy expression in the model's symbols
        (``m1``, ``c1``, ``J1``, ``l1``, ...).  Symbols of the same names without the
        model's assumptions are accepted.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    import sympy as sp

    from ..model.symbolic import derive
    sym = derive(3)
    P = sym.params
    e, bad = _read_model_expr(expr, P)
    if e is None:
        return _report(False, bad)
    unknown = sorted(s.name for s in e.free_symbols if s.name not in P)
    if unknown:
        return _report(False, f"unknown symbols {unknown}: write D(1,1) in l1, m1, J1, c1, "
                              "m2, m3 (P = ph.params), with no q or dq: D(1,1) does not "
                              "depend on the pose")
    ref = sym.D[0, 0]
    if sp.expand(e - ref) == 0:
        return _report(True, f"right: D(1,1) = {_D11_RIGHT}. When only q1 turns, the stance "
                             "leg rotates about the foot (its centre of mass l1 - c1 from "
                             "it), and the swing leg and torso ride on the hip without "
                             "turning")
    gens = [P[name] for name, _, _ in _D11_TERMS]
    problems = []
    try:
        poly = sp.Poly(sp.expand(e), *gens)
    except sp.PolynomialError:
        poly = None
    if poly is not None:
        for (name, right, why), s in zip(_D11_TERMS, gens):
            have = sp.expand(poly.coeff_monomial(s))
            want = sp.expand(sp.sympify(right, locals=dict(P)))
            if sp.expand(have - want) == 0:
                continue
            if want == 0:
                problems.append(f"extra term {sp.factor(have * s)}: {why}")
            elif have == 0:
                problems.append(f"missing term {want * s}: {why}")
            elif name == "m1" and sp.expand(have - P["c1"] ** 2) == 0:
                problems.append("the m1 term is c1**2*m1, i.e. the stance leg's centre of "
                                "mass at c1 from the foot; c1 is measured from the hip, so "
                                "it is (l1 - c1)**2*m1 (with c1 = l1/2, as in the presets, "
                                "the two agree, which is why a check at the preset's "
                                "values cannot catch it)")
            else:
                problems.append(f"the {name} term is ({sp.factor(have)})*{name}, it should "
                                f"be ({right})*{name}: {why}")
        rest = sp.expand(e - sum((poly.coeff_monomial(s) * s for s in gens), sp.S.Zero))
        if rest != 0:
            problems.append(f"{rest} is not (length)^2 times one mass or an inertia: every "
                            "term of D(1,1) is a mass times a squared distance, or a J")
    if not problems:
        return _report(False, f"off by {sp.factor(sp.expand(e - ref))}; the right "
                              f"expression is {_D11_RIGHT}")
    return _report(False, "not yet: " + "; ".join(problems) + f". The right expression is "
                          f"{_D11_RIGHT}")


def compass_reference(q, dq, p):
    """The compass gait's D, C and G (Goswami, Thuilot and Espiau 1998).

    Angles from the vertical, q = [theta_ns, theta_s] (swing leg, stance leg), legs of
    mass m with the mass a from the foot and b from the hip, hip mass m_H; the same
    model as :func:`~biped_course.sim.compass.compass_gait`.

    Parameters
    ----------
    q, dq : array_like, shape (2,)
        Leg angles [rad] and rates [rad/s].
    p : dict
        ``m``, ``m_H`` [kg], ``a``, ``b`` [m] and ``g`` [m/s^2].

    Returns
    -------
    D : ndarray, shape (2, 2)
        Mass matrix [kg m^2].
    C : ndarray, shape (2, 2)
        Christoffel Coriolis matrix [kg m^2/s].
    G : ndarray, shape (2,)
        Gravity vector [N m].
    """
    tn, ts = q
    dn, ds = dq
    m, mH, a, b, g = (p[k] for k in ("m", "m_H", "a", "b", "g"))
    l = a + b
    c, s = np.cos(ts - tn), np.sin(ts - tn)
    D = np.array([[m * b * b, -m * l * b * c], [-m * l * b * c, (mH + m) * l * l + m * a * a]])
    C = np.array([[0.0, m * l * b * s * ds], [-m * l * b * s * dn, 0.0]])
    G = np.array([m * b * g * np.sin(tn), -(mH * l + m * a + m * l) * g * np.sin(ts)])
    return D, C, G


#: the parameter sets and poses check_compass_D_G tries (hidden tests use others)
_COMPASS_CASES = (
    ({"m": 5.0, "m_H": 10.0, "a": 0.5, "b": 0.5, "g": 9.8}, (-0.32, 0.22)),
    ({"m": 5.0, "m_H": 10.0, "a": 0.5, "b": 0.5, "g": 9.8}, (0.4, -0.1)),
    ({"m": 2.0, "m_H": 7.0, "a": 0.6, "b": 0.3, "g": 9.81}, (0.25, -0.35)),
)


def check_compass_D_G(compass_D_G):
    """Chapter 2: the compass gait's mass matrix D and gravity vector G.

    Calls ``compass_D_G(q, p)`` at a few poses and two parameter sets (one with the
    leg's mass off its middle, a != b) and compares with :func:`compass_reference`.
    The feedback names the first wrong entry and says what it should contain: the
    swing leg turning about the hip, the hip and both legs riding on the stance leg,
    the sign of the coupling, the sign of gravity, a and b swapped.

    Parameters
    ----------
    compass_D_G : callable
        ``compass_D_G(q, p) -> (D, G)`` with q = [theta_ns, theta_s] [rad] and p a dict
        with ``m``, ``m_H``, ``a``, ``b``, ``g``; D (2, 2) [kg m^2], G (2,) [N m].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    if not callable(compass_D_G):
        return _report(False, f"pass your function itself, compass_D_G, not {compass_D_G!r}")
    for p, q in _COMPASS_CASES:
        try:
            out = compass_D_G(np.array(q), dict(p))
            D_s, G_s = out
        except NotImplementedError:
            return _report(False, "not implemented yet: write the body of compass_D_G")
        except Exception as err:          # noqa: BLE001 -- the student's code may raise anything
            return _report(False, f"compass_D_G(q={q}, p={p}) raised {type(err).__name__}: {err}")
        D_s, bad = _array(D_s, (2, 2), "D")
        if D_s is None:
            return bad
        G_s, bad = _array(G_s, (2,), "G")
        if G_s is None:
            return bad
        D, _, G = compass_reference(q, (0.0, 0.0), p)
        where = f"at q = {q} with m={p['m']}, m_H={p['m_H']}, a={p['a']}, b={p['b']}"
        tol = 1e-9 * (1 + np.abs(D).max())
        if abs(D_s[0, 1] - D_s[1, 0]) > tol:
            return _report(False, f"D is not symmetric {where}: D[0,1] = {D_s[0, 1]:.4f} but "
                                  f"D[1,0] = {D_s[1, 0]:.4f}. Read D off K = dq^T D dq / 2 and "
                                  "split the cross term evenly")
        if abs(D_s[0, 0] - D[0, 0]) > tol:
            hint = (" You used a where the swing leg's mass is b from the hip." if
                    abs(D_s[0, 0] - p["m"] * p["a"] ** 2) < tol else "")
            return _report(False, f"D[0,0] is {D_s[0, 0]:.4f}, should be {D[0, 0]:.4f} {where}: "
                                  "with the stance leg held, the swing leg turns about the hip, "
                                  f"its mass b from the pivot.{hint}")
        if abs(D_s[0, 1] - D[0, 1]) > tol:
            hint = (" The sign is flipped: the velocities of hip and swing mass add with "
                    "-cos(theta_s - theta_ns) (write both velocity vectors out)."
                    if abs(D_s[0, 1] + D[0, 1]) < tol else
                    " It is -m l b cos(theta_s - theta_ns): the cross term of the swing "
                    "mass's speed, the hip's velocity (length l) dotted with the swing "
                    "leg's turning (length b).")
            return _report(False, f"D[0,1] is {D_s[0, 1]:.4f}, should be {D[0, 1]:.4f} {where}.{hint}")
        if abs(D_s[1, 1] - D[1, 1]) > tol:
            return _report(False, f"D[1,1] is {D_s[1, 1]:.4f}, should be {D[1, 1]:.4f} {where}: "
                                  "when only the stance leg turns, its own mass circles the foot "
                                  "at radius a, and the hip mass and the whole swing leg ride on "
                                  "the hip at radius l = a + b")
        gtol = 1e-9 * (1 + np.abs(G).max())
        if np.allclose(G_s, -G, atol=gtol):
            return _report(False, f"G has the wrong sign {where}: G = dV/dq, and V grows when "
                                  "a mass rises (g points down)")
        for i, name in enumerate(("swing", "stance")):
            if abs(G_s[i] - G[i]) > gtol:
                return _report(False, f"G[{i}] ({name} leg) is {G_s[i]:.4f}, should be "
                                      f"{G[i]:.4f} {where}: differentiate V = g * (sum of mass "
                                      "times height) by this angle; every mass above the "
                                      "joint counts")
    return _report(True, "right: D and G agree with the compass-gait model at every pose and "
                         "both parameter sets (also with a != b)")


def _christoffel_reference(D_fun, q, dq, eps=1e-6):
    """Christoffel C of a numeric mass matrix by central differences (the reference)."""
    q, dq = np.asarray(q, float), np.asarray(dq, float)
    n = len(q)
    dD = np.empty((n, n, n))                   # dD[i] = dD/dq_i
    for i in range(n):
        e = np.zeros(n)
        e[i] = eps
        dD[i] = (np.asarray(D_fun(q + e)) - np.asarray(D_fun(q - e))) / (2 * eps)
    # C_kj = sum_i (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) dq_i / 2
    return 0.5 * (np.einsum("ikj,i->kj", dD, dq) + np.einsum("jki,i->kj", dD, dq)
                  - np.einsum("kij,i->kj", dD, dq))


def check_christoffel(christoffel_C, model=None, states=None):
    """Chapter 2: C from the Christoffel symbols of a numeric mass matrix.

    Calls ``christoffel_C(D, q, dq)`` with ``D`` the compiled dof-3 model's mass matrix
    (a function of q only) at a few states and compares with the model's own C (2.33).
    The feedback tells apart the usual mistakes: C transposed (indices of the
    Christoffel symbol mixed up), C = Ddot / 2 (skew property true, C dq wrong), a C
    with the right product C dq but not the Christoffel one, and a finite-difference
    step too large or too small.

    Parameters
    ----------
    christoffel_C : callable
        ``christoffel_C(D, q, dq) -> C`` with D a callable q -> (n, n) array, q and dq
        arrays of shape (n,); C (n, n) [kg m^2/s].
    model : NumericModel, optional
        The model whose D is handed over and whose C is the reference; None takes the
        physical dof-3 model (preset ``physical3``).
    states : sequence of (q, dq), optional
        The states to test; None takes three fixed random states.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..model.loader import numeric_model
    from ..model.presets import preset
    if not callable(christoffel_C):
        return _report(False, f"pass your function itself, christoffel_C, not {christoffel_C!r}")
    if model is None:
        model = numeric_model(3, preset("physical3")["params"])
    n = model.dof
    if states is None:
        rng = np.random.default_rng(20)
        states = [(rng.uniform(-np.pi, np.pi, n), rng.normal(size=n)) for _ in range(3)]
    for q, dq in states:
        q, dq = np.asarray(q, float), np.asarray(dq, float)
        try:
            C_s = christoffel_C(model.D, q.copy(), dq.copy())
        except NotImplementedError:
            return _report(False, "not implemented yet: write the body of christoffel_C")
        except Exception as err:          # noqa: BLE001 -- the student's code may raise anything
            return _report(False, f"christoffel_C raised {type(err).__name__}: {err}")
        C_s, bad = _array(C_s, (n, n), "C")
        if C_s is None:
            return bad
        C = np.asarray(model.C(q, dq))
        scale = 1 + np.abs(C).max()
        if np.abs(C_s - C).max() < 1e-6 * scale:
            continue
        where = f"at q = {np.round(q, 3)}, dq = {np.round(dq, 3)}"
        eps = 1e-6
        Ddot = (np.asarray(model.D(q + eps * dq)) - np.asarray(model.D(q - eps * dq))) / (2 * eps)
        if np.abs(C_s - C.T).max() < 1e-6 * scale:
            return _report(False, f"you return C transposed {where}: in C_kj = sum_i c_ijk dq_i "
                                  "the row k is the equation and j multiplies dq_j; check which "
                                  "index the minus term dD_ij/dq_k differentiates by")
        if np.abs(C_s - Ddot / 2).max() < 1e-6 * scale:
            return _report(False, f"your C is Ddot/2 {where}: Ddot - 2C = 0 is skew, but C dq "
                                  "misses the term -(1/2) d(dq^T D dq)/dq from dK/dq; use all "
                                  "three terms of the Christoffel symbol")
        err = np.abs(C_s - C).max() / scale
        if err < 1e-2:
            return _report(False, f"close but not accurate {where} (relative error {err:.1e}): "
                                  "use central differences (D(q + h e_i) - D(q - h e_i)) / 2h "
                                  "with h about 1e-6 (a larger h leaves truncation error, "
                                  "a much smaller one rounding error)")
        if np.abs(C_s @ dq - C @ dq).max() < 1e-6 * scale:
            return _report(False, f"C dq is right but C is not the Christoffel matrix {where}: "
                                  "the equations of motion are fine, but Ddot - 2C is not "
                                  "skew-symmetric. Split the terms as c_ijk dq_i, not another way")
        return _report(False, f"C is off {where} (largest error {np.abs(C_s - C).max():.3g}): "
                              "C_kj = sum_i (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) dq_i / 2, "
                              "with dD/dq_i from a central difference of D")
    return _report(True, f"right: your C agrees with the model's at {len(states)} states, so "
                         "Ddot - 2C is skew-symmetric and an unforced swing conserves energy")


# -- chapter 3: impact ----------------------------------------------------------------
def impact_case():
    """Chapter 3's impact case: a three-link biped just before its swing foot lands.

    The three-link biped (presets.THREE_LINK) just before its swing foot lands
    0.59 m ahead, falling at 0.3 m/s.

    Returns
    -------
    model : NumericModel
        The compiled dof-3 model with the ``threelink`` parameters.
    q : ndarray, shape (3,)
        The pre-impact pose [rad], in shape coordinates.
    dq : ndarray, shape (3,)
        The pre-impact velocities [rad/s].
    """
    from ..model.loader import numeric_model
    from ..model.presets import preset
    m = numeric_model(3, preset("threelink")["params"])
    a = 0.3
    q = np.array([np.pi + a - 0.2, np.pi - a - 0.2, 0.2])
    dq = np.array([0.8, 0.2, 0.0])
    return m, q, dq


#: relative tolerance of :func:`check_friction` (exercise 3.2 asks for four significant digits)
FRICTION_RTOL = 1e-3


def check_friction(mu):
    """Chapter 3: the smallest friction coefficient at which the impact does not slip.

    The smallest friction coefficient for which the impact of the chapter's case
    does not slip (2.64).  Accepts a number and compares it with |F_x / F_y| of the
    impact impulse to within :data:`FRICTION_RTOL` (0.1 %, relative), the precision
    the exercise's statement asks for (four significant digits); the feedback says to
    compare the two impulse components.

    Parameters
    ----------
    mu : float
        The student's friction coefficient (dimensionless).

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    m, q, dq = impact_case()
    r = m.impact(q, dq)
    return _check_scalar(mu, "mu", r.friction_ratio, FRICTION_RTOL * r.friction_ratio,
                         f"right: mu > |F_x / F_y| = {r.friction_ratio:.4f}",
                         "compare the two components of the impulse F: mu must exceed |Fx/Fy| "
                         "(give four significant digits: the check accepts 0.1 %)")


def impact_cases(which="visible"):
    """Pre-impact states for exercise 3.2: (model, q, dq) tuples.

    Parameters
    ----------
    which : {"visible", "hidden"}
        "visible": RABBIT (dof 5, ``rabbit`` constants) at three states, seed 3;
        "hidden": RABBIT at other states (seed 2026) and the three-link biped of
        :func:`impact_case` at other half angles.

    Returns
    -------
    list of tuple
        ``(model, q, dq)``: the model, the pre-impact pose [rad] (shape
        coordinates, swing foot ahead) and velocities [rad/s].

    Raises
    ------
    DesignError
        For an unknown ``which``.
    """
    from ..gait import build
    from ..gait.rabbit5 import pose
    if which not in ("visible", "hidden"):
        raise DesignError(f"impact_cases: which must be 'visible' or 'hidden', got {which!r}")
    rng = np.random.default_rng(3 if which == "visible" else 2026)
    m5 = build("rabbit5").model
    cases = []
    for _ in range(3 if which == "visible" else 4):
        q = m5.Q @ pose(rng.uniform(0.15, 0.35), rng.uniform(0.0, 0.3)) + m5.Pi
        q[[0, 3]] += rng.uniform(-0.1, 0.1, 2)               # knees slightly bent
        cases.append((m5, q, rng.normal(size=5) + np.array([1.0, 0, 0, 0, 0])))
    if which == "hidden":
        m3, _, _ = impact_case()
        for a in (0.15, 0.45):
            q = np.array([np.pi + a - 0.1, np.pi - a - 0.1, 0.1])
            cases.append((m3, q, rng.normal(size=3)))
    return cases


def check_impact_map(fn, cases=None):
    """Chapter 3, exercise 3.2: a student's impact map (2.66)-(2.67) with the relabelling.

    Calls ``fn(model, q, dq)`` at the states of :func:`impact_cases` and compares the
    post-impact pose, velocities and impulse with ``model.impact``; the feedback
    recognizes a missing relabelling (of q or of dq), the impulse with the wrong
    sign, the old velocities only relabelled, and the extended velocities returned
    whole.

    Parameters
    ----------
    fn : callable
        ``fn(model, q, dq)`` returning ``(q_plus, dq_plus, F)``: the relabelled
        post-impact pose [rad] and velocities [rad/s], shape (n,), and the
        impulse [N s], shape (2,).
    cases : list of tuple, optional
        ``(model, q, dq)``; the visible cases of :func:`impact_cases` by default.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    if not callable(fn):
        return _report(False, f"pass your function itself, not {fn!r}")
    cases = impact_cases("visible") if cases is None else cases
    for model, q, dq in cases:
        n = len(q)
        where = f"dof {n}, q = {np.round(q, 3)}"
        try:
            out = fn(model, q.copy(), dq.copy())
            q_plus, dq_plus, F = out
        except NotImplementedError:
            return _report(False, "the function is not written yet (it raises "
                                  "NotImplementedError)")
        except (TypeError, ValueError) as e:
            return _report(False, f"return (q_plus, dq_plus, F), three arrays ({e})")
        except Exception as e:                      # noqa: BLE001 -- the student's code
            return _report(False, f"your function raised {type(e).__name__}: {e} ({where})")
        q_plus, bad = _array(q_plus, (n,), "q_plus")
        if q_plus is None:
            return bad
        F, bad = _array(F, (2,), "F")
        if F is None:
            return bad
        dq_arr = np.asarray(dq_plus, dtype=float) if np.size(dq_plus) == n + 2 else dq_plus
        if np.size(dq_arr) == n + 2:
            return _report(False, f"dq_plus has n + 2 = {n + 2} entries: keep the n joint "
                                  "rates of dq_e+ and relabel them")
        dq_plus, bad = _array(dq_plus, (n,), "dq_plus")
        if dq_plus is None:
            return bad
        r = model.impact(q, dq)
        if np.allclose(F, -r.F, atol=1e-8) and not np.allclose(F, r.F, atol=1e-8):
            return _report(False, f"F has the wrong sign ({where}): (2.66) has -E2' in the "
                                  "top right block, so the ground pushes up, F_y > 0")
        if not np.allclose(F, r.F, rtol=1e-8, atol=1e-8):
            return _report(False, f"F = {np.round(F, 4)} N s, expected {np.round(r.F, 4)} "
                                  f"({where}): solve [[D_e, -E2'], [E2, 0]] [dq_e+; F] = "
                                  "[D_e [dq; 0; 0]; 0]")
        if not _angles_equal(q_plus, r.q, 1e-8):
            if _angles_equal(q_plus, q, 1e-8):
                return _report(False, f"q_plus is the old pose: relabel it, Q q + Pi ({where})")
            return _report(False, f"q_plus is not Q q + Pi ({where})")
        if np.allclose(dq_plus, r.dq, atol=1e-8):
            continue
        if np.allclose(dq_plus, r.dq_extended[:n], atol=1e-8):
            return _report(False, f"dq_plus is dq_e+ before the relabelling: apply Q (2.72) "
                                  f"({where})")
        if np.allclose(dq_plus, model.Q @ dq, atol=1e-8):
            return _report(False, "that is only the relabelling of dq-: the impact changes "
                                  "the velocities")
        return _report(False, f"dq_plus = {np.round(dq_plus, 4)}, expected "
                              f"{np.round(r.dq, 4)} ({where})")
    return _report(True, f"right: q+, dq+ and F at all {len(cases)} states")


#: the design case of exercise 3.3: torso lean [rad] and pre-impact rates [rad/s]
STEP_DESIGN = {"lean": 0.2, "dq": (0.6, 1.0, -0.2), "mu": 0.6}


def _step_impact(step_length, scale=1.0):
    """Exercise 3.3: the impact of the three-link biped at one step length.

    The robot of :func:`impact_case` lands with its torso leaning
    ``STEP_DESIGN["lean"]`` forward and the pre-impact rates ``STEP_DESIGN["dq"]``
    times ``scale``; its legs are spread so that the feet are ``step_length`` apart.

    Parameters
    ----------
    step_length : float
        Distance between the feet at the impact [m], 0 < step_length < 2 l.
    scale : float, optional
        Factor on the pre-impact rates (the speed at the impact).

    Returns
    -------
    dict
        ``friction`` (|F_x / F_y|), ``lift_off`` (the trailing foot's vertical
        velocity after the impact [m/s]), ``Fy`` [N s] and ``feasible`` (F_y > 0,
        friction below ``STEP_DESIGN["mu"]`` and lift_off > 0).

    Raises
    ------
    DesignError
        If the step length is not between 0 and twice the leg length.
    """
    m, _, _ = impact_case()
    leg = m.params["l1"]
    if not 0.0 < step_length < 2 * leg:
        raise DesignError(f"step_length must lie in (0, {2 * leg}) m, got {step_length!r}")
    a, lean = np.arcsin(step_length / (2 * leg)), STEP_DESIGN["lean"]
    r = m.impact([np.pi + a - lean, np.pi - a - lean, lean], scale * np.asarray(STEP_DESIGN["dq"]))
    fr, up = r.friction_ratio, r.dq_extended[-1]
    return {"friction": fr, "lift_off": up, "Fy": r.F[1],
            "feasible": bool(r.F[1] > 0 and fr < STEP_DESIGN["mu"] and up > 0)}


def _feasible_step_range(points=400):
    """Exercise 3.3's answer, by a grid and bisection: the feasible step lengths [m].

    Parameters
    ----------
    points : int, optional
        Grid points over (0, 2 l) before the bisection of each end.

    Returns
    -------
    tuple of float
        (L_min, L_max) [m], the ends of the interval of feasible step lengths.

    Raises
    ------
    DesignError
        If no step length is feasible.
    """
    Ls = np.linspace(0.01, 1.6, points)
    ok = np.array([_step_impact(L)["feasible"] for L in Ls])
    if not ok.any():
        raise DesignError("no feasible step length for STEP_DESIGN")
    i, j = np.flatnonzero(ok)[[0, -1]]

    def edge(lo, hi):                  # lo feasible, hi not
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _step_impact(mid)["feasible"] else (lo, mid)
        return lo
    return edge(Ls[i], Ls[i - 1]) if i > 0 else Ls[0], edge(Ls[j], Ls[j + 1])


def check_step_range(L_range, coverage=0.9):
    """Chapter 3, exercise 3.3: a range of step lengths whose impacts are feasible.

    Accepts (L_min, L_max) [m] and tests the impacts of ``_step_impact``
    on 41 step lengths across it: every one must need friction below 0.6, push
    up and lift the trailing foot off; the range must also cover ``coverage`` of
    the whole feasible interval.  The feedback names the first failing step length
    and which condition fails, or how much of the interval is missing.

    Parameters
    ----------
    L_range : array_like, shape (2,)
        The student's (L_min, L_max) [m].
    coverage : float, optional
        The fraction of the feasible interval's width the range must cover.

    Returns
    -------
    bool
        True if the range is right, False otherwise (the verdict is also printed).
    """
    L, bad = _array(L_range, (2,), "L_range")
    if L is None:
        return bad
    lo, hi = L
    if not 0 < lo < hi < 2.0:
        return _report(False, f"give 0 < L_min < L_max < 2 m (twice the leg), got {list(L)}; "
                              "step lengths are in metres, not half angles in radians")
    a_lo, a_hi = _feasible_step_range()
    if np.allclose([lo, hi], np.arcsin(np.array([a_lo, a_hi]) / 2), atol=0.02):
        return _report(False, "those look like half angles between the legs [rad]: the "
                              "exercise asks for the distance between the feet, 2 l sin(a) [m]")
    for Lk in np.linspace(lo, hi, 41):
        s = _step_impact(Lk)
        if s["feasible"]:
            continue
        why = []
        if s["friction"] >= STEP_DESIGN["mu"]:
            why.append(f"needs friction {s['friction']:.3f} >= 0.6")
        if s["lift_off"] <= 0:
            why.append(f"pushes the trailing foot into the ground ({s['lift_off']:.3f} m/s)")
        return _report(False, f"at L = {Lk:.3f} m the impact {' and '.join(why)}: shrink "
                              "the range")
    a, b = a_lo, a_hi
    if hi - lo < coverage * (b - a):
        return _report(False, f"every step in the range is feasible, but it covers only "
                              f"{100 * (hi - lo) / (b - a):.0f} % of the feasible interval "
                              f"(at least {100 * coverage:.0f} %): widen it at both ends")
    return _report(True, f"right: feasible from {lo:.3f} m to {hi:.3f} m "
                         f"({100 * (hi - lo) / (b - a):.0f} % of the interval)")


# -- chapter 4: Lie derivatives ------------------------------------------------------
def _lie_cases():
    """The small systems of the visible checks 4.1 and 4.2: (h, f, g, x, r)."""
    import sympy as sp
    x1, x2, x3 = sp.symbols("x1:4")
    th, w = sp.symbols("theta omega")
    X3, X2 = sp.Matrix([x1, x2, x3]), sp.Matrix([th, w])
    chain = sp.Matrix([x2, x3, 0]), sp.Matrix([0, 0, 1])
    pend = sp.Matrix([w, -sp.sin(th)]), sp.Matrix([0, 1])
    trig = sp.Matrix([x2, -x1]), sp.Matrix([sp.sin(x2)**2 + sp.cos(x2)**2 - 1, 1])
    X12 = sp.Matrix([x1, x2])
    return [(x1, *chain, X3, 3), (x2, *chain, X3, 2), (th, *pend, X2, 2),
            (w, *pend, X2, 1), (sp.sin(th), *pend, X2, 2), (x1, *trig, X12, 2), (x1**2 + x2, *trig, X12, 1),
            (x1, sp.Matrix([x1, 0]), sp.Matrix([0, 1]), X12, None)]


def _as_scalar_expr(value, name):
    """A sympy scalar from a scalar or a 1 x 1 matrix, or None after a message."""
    import sympy as sp
    if isinstance(value, sp.MatrixBase):
        if value.shape != (1, 1):
            _report(False, f"{name} returned a {value.shape[0]} x {value.shape[1]} matrix: "
                           "for a scalar h, L_f h is one expression (sum the products)")
            return None
        value = value[0, 0]
    try:
        return sp.sympify(value)
    except (sp.SympifyError, TypeError):
        _report(False, f"{name} must return a sympy expression, got {value!r}")
        return None


def check_lie_derivative(fn):
    """Chapter 4, exercise 4.1: a student's Lie derivative L_f h = (dh/dx) f (2.98).

    Calls ``fn(h, f, x)`` on the small systems of the chapter (the chain of
    integrators, the pendulum, a system whose terms cancel) and compares the result
    with the definition; the feedback recognizes the gradient without f, the product
    with g instead of f, and a result that is not a scalar.

    Parameters
    ----------
    fn : callable
        ``fn(h, f, x)``: h a sympy expression, f and x sympy column matrices of
        length n; returns L_f h as a sympy expression.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    import sympy as sp
    if not callable(fn):
        return _report(False, f"pass your function itself, not {fn!r}")
    for h, f, g, x, _ in _lie_cases():
        try:
            got = _as_scalar_expr(fn(h, f, x), "your function")
        except NotImplementedError:
            return _report(False, "the function is not written yet (it raises "
                                  "NotImplementedError)")
        except Exception as e:                      # noqa: BLE001 -- the student's code
            return _report(False, f"your function raised {type(e).__name__}: {e} "
                                  f"for h = {h}, f = {list(f)}")
        if got is None:
            return False
        ref = sum(sp.diff(h, xi) * fi for xi, fi in zip(x, f))
        if sp.simplify(got - ref) == 0:
            continue
        if sp.simplify(got - sum(sp.diff(h, xi) for xi in x)) == 0:
            return _report(False, f"for h = {h} you summed dh/dx_i without multiplying "
                                  "each by f_i")
        if sp.simplify(got - sum(sp.diff(h, xi) * gi for xi, gi in zip(x, g))) == 0:
            return _report(False, f"for h = {h} that is L_g h: use the drift f, not g")
        return _report(False, f"for h = {h}, f = {list(f)}: expected {sp.simplify(ref)}, "
                              f"got {got} (L_f h = sum_i dh/dx_i f_i)")
    return _report(True, "right: L_f h is the gradient of h times f, on every test system")


def check_relative_degree_fn(fn):
    """Chapter 4, exercise 4.2: a student's relative degree of a single-input system.

    Calls ``fn(h, f, g, x)`` on the chapter's small systems and compares the result
    with the smallest r for which L_g L_f^(r-1) h is not identically zero (None
    when there is none up to the state dimension); the feedback names the failing
    system and recognizes a missing ``simplify`` (a term that vanishes only after
    sin^2 + cos^2 = 1) and an answer off by one.

    Parameters
    ----------
    fn : callable
        ``fn(h, f, g, x)``: h a sympy expression, f, g and x sympy columns of
        length n; returns the relative degree as an int, or None.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    import sympy as sp
    if not callable(fn):
        return _report(False, f"pass your function itself, not {fn!r}")
    for h, f, g, x, r in _lie_cases():
        try:
            got = fn(h, f, g, x)
        except NotImplementedError:
            return _report(False, "the function is not written yet (it raises "
                                  "NotImplementedError)")
        except Exception as e:                      # noqa: BLE001 -- the student's code
            return _report(False, f"your function raised {type(e).__name__}: {e} for h = {h}")
        case = f"h = {h}, f = {list(f)}, g = {list(g)}"
        if r is None:
            if got is not None:
                return _report(False, f"{case}: u never reaches y (L_g L_f^k h = 0 for every "
                                      f"k < n), so return None, not {got!r}")
            continue
        if got is None or isinstance(got, bool) or not isinstance(got, (int, np.integer)):
            return _report(False, f"{case}: return a whole number, got {got!r}")
        if got == r:
            continue
        if got < r and any(t.has(sp.sin) for t in g):
            return _report(False, f"{case}: L_g L_f^{got - 1} h only looks nonzero: simplify "
                                  "it before testing (sin^2 + cos^2 - 1 = 0)")
        return _report(False, f"{case}: expected {r}, got {got} (off by {got - r}: r is the "
                              "number of derivatives of y until u appears, counting from 1)")
    return _report(True, "right on every test system, including the one without a relative "
                         "degree")


def io_cases(which="visible"):
    """States for exercise 4.3: (model, outputs, q, dq, v) tuples.

    Parameters
    ----------
    which : {"visible", "hidden"}
        "visible": the thesis dof-3 model with its outputs (2.113) and walk3's
        Bezier constraints, seed 4; "hidden": other seeds, the physical dof-3
        convention and RABBIT (dof 5).

    Returns
    -------
    list of tuple
        ``(model, outputs, q, dq, v)``; q, dq [rad, rad/s], v [rad/s^2].

    Raises
    ------
    DesignError
        For an unknown ``which``.
    """
    from ..gait import build
    from ..model.loader import numeric_model
    from ..model.presets import preset
    from ..control.outputs import thesis_outputs
    if which == "visible":
        th = preset("thesis3")
        setups = [(numeric_model(3, th["params"], convention="thesis"), thesis_outputs(3))]
        w = build("walk3")
        setups.append((w.model, w.outputs))
        seed = 4
    elif which == "hidden":
        setups = [(numeric_model(3, preset("physical3")["params"]), thesis_outputs(3))]
        for name in ("walk3", "rabbit5"):
            w = build(name)
            setups.append((w.model, w.outputs))
        seed = 2026
    else:
        raise DesignError(f"io_cases: which must be 'visible' or 'hidden', got {which!r}")
    rng = np.random.default_rng(seed)
    cases = []
    for model, out in setups:
        n = len(model.B)
        for _ in range(3):
            q = np.pi * np.ones(n) + rng.uniform(-0.4, 0.4, n)
            q[-1] = rng.uniform(-0.3, 0.3)
            cases.append((model, out, q, rng.normal(size=n), rng.normal(size=out.m) * 3))
    return cases


def yddot(model, outputs, q, dq, u):
    """The outputs' accelerations y'' = H q'' + (dH/dt) dq under the torques u.

    Parameters
    ----------
    model : NumericModel
        The swing-phase model.
    outputs : OutputFamily
        The outputs y = h(q).
    q, dq : array_like, shape (n,)
        The state [rad, rad/s].
    u : array_like, shape (m,)
        The torques [N m].

    Returns
    -------
    ndarray, shape (m,)
        y'' [rad/s^2].
    """
    _, _, H, curv = outputs.evaluate(q, dq)
    return H @ model.accel(q, dq, u) + curv


def check_io_law(fn, cases=None):
    """Chapter 4, exercise 4.3: a student's input-output linearizing law (2.107).

    Calls ``fn(model, outputs, q, dq, v)`` at the states of :func:`io_cases` and
    checks that the torques give y'' = v through the model's own dynamics, to 1e-8;
    the feedback recognizes a law without L_f^2 h, one without the curvature
    (dH/dt) dq, and the sign of L_f^2 h.

    Parameters
    ----------
    fn : callable
        ``fn(model, outputs, q, dq, v)`` returning the torques u, shape (m,) [N m].
    cases : list of tuple, optional
        ``(model, outputs, q, dq, v)``; the visible cases of :func:`io_cases` by default.

    Returns
    -------
    bool
        True if y'' = v at every state, False otherwise (the verdict is also printed).
    """
    from ..control.controller import Controller
    if not callable(fn):
        return _report(False, f"pass your function itself, not {fn!r}")
    cases = io_cases("visible") if cases is None else cases
    for model, out, q, dq, v in cases:
        where = f"{len(q)}-link model, outputs {type(out).__name__}, q = {np.round(q, 3)}"
        try:
            u = fn(model, out, q.copy(), dq.copy(), v.copy())
        except NotImplementedError:
            return _report(False, "the function is not written yet (it raises "
                                  "NotImplementedError)")
        except Exception as e:                      # noqa: BLE001 -- the student's code
            return _report(False, f"your function raised {type(e).__name__}: {e} ({where})")
        u, bad = _array(u, (out.m,), "u")
        if u is None:
            return bad
        err = yddot(model, out, q, dq, u) - v
        if np.abs(err).max() < 1e-8 * (1 + np.abs(v).max()):
            continue
        _, _, A, Lf2 = Controller(model, out, np.zeros((out.m, 2 * out.m))).lie(q, dq)
        curv = out.evaluate(q, dq)[3]
        guesses = {"v - L_f^2 h is missing L_f^2 h: u = A^-1 v cancels nothing":
                   np.linalg.solve(A, v),
                   "the sign of L_f^2 h: u = A^-1 (v - L_f^2 h), not A^-1 (v + L_f^2 h)":
                   np.linalg.solve(A, v + Lf2),
                   "L_f^2 h misses the curvature (dH/dt) dq (the 4th value of "
                   "outputs.evaluate)": np.linalg.solve(A, v - (Lf2 - curv))}
        for hint, guess in guesses.items():
            if np.allclose(u, guess, rtol=1e-6, atol=1e-8):
                return _report(False, f"{hint} ({where})")
        return _report(False, f"y'' - v = {np.round(err, 4)} at {where}: build A = H D^-1 B "
                              "and L_f^2 h = curvature - H D^-1 (C dq + G), then solve")
    return _report(True, f"right: y'' = v at all {len(cases)} states")


# -- chapter 5: LQR -------------------------------------------------------------------
def check_lqr_gain(K, z_max, v_max):
    """Chapter 5: the LQR gain for the thesis's linear replacement and given bounds.

    Accepts a 2 x 4 gain and compares it with the LQR design for two outputs of
    relative degree 2; the feedback recalls Bryson's weights (2.131) and the
    double-integrator form of each block.

    Parameters
    ----------
    K : array_like, shape (2, 4)
        The student's gain.
    z_max : sequence of float
        Bounds on the four states of z (Bryson's rule (2.131)) [rad, rad/s].
    v_max : sequence of float
        Bounds on the two inputs v [rad/s^2].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..control.lqr import design
    K, bad = _array(K, (2, 4), "K")
    if K is None:
        return bad
    ref = design([2, 2], z_max, v_max).K
    if np.allclose(K, ref, rtol=1e-6, atol=1e-8):
        return _report(True, "right: K = R^-1 B' P (2.130)")
    return _report(False, "use Q = diag(1/z_max^2), R = diag(1/v_max^2) (2.131) and solve "
                          "(2.129); each block is the double-integrator gain "
                          "[sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))]")


def check_poles(poles, K):
    """Chapter 5: the closed-loop poles of Az - Bz K (2.135)-(2.136).

    Accepts the poles in any order and compares them with the eigenvalues of
    Az - Bz K to within 1e-3; the feedback says how many poles are expected.

    Parameters
    ----------
    poles : array_like of complex
        The student's closed-loop poles [1/s].
    K : array_like, shape (2, 4)
        The gain of the closed loop.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..control.lqr import linear_replacement_numeric
    Az, Bz, _, _ = linear_replacement_numeric([2, 2])
    ref = np.sort_complex(np.linalg.eigvals(Az - Bz @ np.asarray(K, float)))
    try:
        got = np.sort_complex(np.asarray(poles, complex).ravel())
    except (TypeError, ValueError):
        return _report(False, "poles must be numbers")
    if got.shape == ref.shape and np.allclose(got, ref, atol=1e-3):
        return _report(True, "right: the roots of |sI - (Az - Bz K)| = 0 (2.136)")
    return _report(False, f"expected {len(ref)} poles, the eigenvalues of Az - Bz K")


# -- chapter 5: LQR (design and implement) ----------------------------------------------
SETTLING_SPEC = {"y0": (0.1, 0.2), "T_s": (0.25, 0.35), "v_bound": 40.0, "band": 0.02}


def closed_loop_response(K, z0, T=1.5, dt=1e-3):
    """Response of the linear closed loop z' = (Az - Bz K) z, v = -K z (2.119), (2.135).

    Exact in the sampling (a matrix exponential per step), so it serves as the
    reference for the settling-time exercise.

    Parameters
    ----------
    K : array_like, shape (2, 4)
        The gain.
    z0 : array_like, shape (4,)
        Initial error [rad, rad/s, rad, rad/s].
    T : float, optional
        Horizon [s].
    dt : float, optional
        Sample time [s].

    Returns
    -------
    t : ndarray, shape (n,)
        Sample times [s].
    z : ndarray, shape (n, 4)
        The states at the samples.
    v : ndarray, shape (n, 2)
        The inputs -K z [rad/s^2].
    """
    from scipy.linalg import expm
    from ..control.lqr import linear_replacement_numeric
    Az, Bz, _, _ = linear_replacement_numeric([2, 2])
    K = np.asarray(K, float)
    n = int(round(T / dt)) + 1
    E = expm((Az - Bz @ K) * dt)
    z = np.empty((n, 4))
    z[0] = np.asarray(z0, float)
    for i in range(1, n):
        z[i] = E @ z[i - 1]
    return np.arange(n) * dt, z, -z @ K.T


def settling_time(t, y, band=0.02):
    """The 2 % settling time: the first time after which |y| stays within band |y(0)|.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s].
    y : array_like, shape (n,)
        The output, with the reference at 0.
    band : float, optional
        The band as a fraction of |y(0)|.

    Returns
    -------
    float
        The settling time [s]; inf if the output is still outside the band at t[-1].
    """
    t, y = np.asarray(t, float), np.abs(np.asarray(y, float))
    outside = np.nonzero(y > band * y[0])[0]
    if outside.size == 0:
        return float(t[0])
    if outside[-1] == len(t) - 1:
        return float("inf")
    return float(t[outside[-1] + 1])


def check_lqr_settling(z_max, v_max, spec=None):
    """Chapter 5: Bryson bounds whose LQR meets a settling-time and an effort spec.

    Designs the LQR of the bounds (2.129)-(2.131), starts the linear closed loop from
    an error y_i(0) = spec["y0"][i] in each output (at rest), and asks that each
    output settle within 2 % by spec["T_s"][i] and that |v_i(t)| stay below
    spec["v_bound"].  The feedback gives each output's settling time, peak effort,
    omega_n and zeta, and says which way to move the bounds.

    Parameters
    ----------
    z_max : sequence of float, length 4
        Bounds [rad, rad/s, rad, rad/s].
    v_max : sequence of float, length 2
        Bounds [rad/s^2].
    spec : dict, optional
        Keys "y0" (two initial errors [rad]), "T_s" (two settling times [s]),
        "v_bound" [rad/s^2] and "band"; SETTLING_SPEC by default.

    Returns
    -------
    bool
        True if the spec is met, False otherwise (the verdict is also printed).
    """
    from ..control.lqr import design
    from ..errors import DesignError
    spec = dict(SETTLING_SPEC if spec is None else spec)
    z_max, bad = _array(z_max, (4,), "z_max")
    if z_max is None:
        return bad
    v_max, bad = _array(v_max, (2,), "v_max")
    if v_max is None:
        return bad
    try:
        K = design([2, 2], z_max, v_max).K
    except DesignError as e:
        return _report(False, str(e))
    ok, lines = True, []
    for i, name in enumerate(("torso y1", "swing leg y2")):
        z0 = np.zeros(4)
        z0[2 * i] = spec["y0"][i]
        t, z, v = closed_loop_response(K, z0)
        ts = settling_time(t, z[:, 2 * i], spec["band"])
        vpk = float(np.abs(v[:, i]).max())
        k1, k2 = K[i, 2 * i], K[i, 2 * i + 1]
        wn, zeta = np.sqrt(k1), k2 / (2 * np.sqrt(k1))
        msg = (f"{name}: settles in {ts:.3f} s (spec {spec['T_s'][i]} s), peak |v| = "
               f"{vpk:.1f} (limit {spec['v_bound']}); omega_n = {wn:.2f} rad/s, zeta = {zeta:.3f}")
        if ts > spec["T_s"][i] and vpk > spec["v_bound"] * (1 + 1e-9):
            msg += (" -- too slow AND too much effort: speed alone cannot fix it; lower zeta "
                    "(raise the rate bound) so a smaller omega_n settles in time")
        elif ts > spec["T_s"][i]:
            msg += " -- too slow: raise omega_n = sqrt(v_max/y_max), or bring zeta nearer 0.8"
        elif vpk > spec["v_bound"] * (1 + 1e-9):
            msg += (" -- too much effort: the peak is omega_n^2 y0 at t = 0, so lower "
                    "omega_n (v_max/y_max)")
        ok &= ts <= spec["T_s"][i] and vpk <= spec["v_bound"] * (1 + 1e-9)
        lines.append(msg)
    return _report(ok, ("spec met" if ok else "spec not met") + ":\n  " + "\n  ".join(lines))


def check_double_integrator_lqr(func):
    """Chapter 5: a closed-form LQR (K, P) for one double-integrator block.

    Calls ``func(q1, q2, r)`` for the block y'' = v with cost
    q1 y^2 + q2 y'^2 + r v^2 and compares (K, P) with the Riccati solution (2.129)
    and the gain (2.130); the feedback names the typical slips (a missing square
    root, a P that is not the stabilizing root, K = P B instead of R^-1 B' P).

    Parameters
    ----------
    func : callable
        ``func(q1, q2, r) -> (K, P)`` with K of shape (2,) and P of shape (2, 2).

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..control.lqr import lqr
    q1, q2, r = 100.0, 1.0, 1 / 400
    try:
        out = func(q1, q2, r)
        K, P = out
    except NotImplementedError:
        return _report(False, "double_integrator_lqr is not implemented yet")
    except Exception as e:       # the student's code: say what it raised
        return _report(False, f"func({q1}, {q2}, {r}) raised {type(e).__name__}: {e}")
    K, bad = _array(np.ravel(np.asarray(K, dtype=object)).tolist(), (2,), "K")
    if K is None:
        return bad
    P, bad = _array(P, (2, 2), "P")
    if P is None:
        return bad
    A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    ref = lqr(A, B, np.diag([q1, q2]), [[r]])
    if np.allclose(K, -ref.K.ravel(), rtol=1e-6):
        return _report(False, "K has the wrong sign: the law is v = -K z, so K is positive")
    if np.allclose(K, [q1 / r, np.sqrt(q2 / r + 2 * q1 / r)], rtol=1e-6):
        return _report(False, "k1 = sqrt(q1/r): the (1,1) Riccati entry gives p12^2 = q1 r")
    res = A.T @ P + P @ A - P @ B @ B.T @ P / r + np.diag([q1, q2])
    if not np.allclose(P, P.T):
        return _report(False, "P must be symmetric")
    if np.abs(res).max() > 1e-6 * np.abs(P).max() * max(1.0, 1 / r):
        return _report(False, f"P does not solve (2.129): residual {np.round(res, 4).tolist()}")
    if np.any(np.linalg.eigvalsh(P) <= 0):
        return _report(False, "P solves (2.129) but is not positive definite: take the "
                              "positive roots (the stabilizing solution)")
    if np.allclose(K, [P[0, 1], P[1, 1]], rtol=1e-6):
        return _report(False, "K = R^-1 B' P (2.130): divide the last row of P by r")
    if not np.allclose(K, ref.K.ravel(), rtol=1e-6):
        return _report(False, "P is right but K is not R^-1 B' P = [p12, p22] / r (2.130)")
    return _report(True, f"right at q = ({q1}, {q2}), r = {r}: K = {np.round(K, 4).tolist()}")


# -- chapter 6: simulation ------------------------------------------------------------
def check_rk4_limit(Ts_max, lam=-100.0):
    """Chapter 6: the largest RK4 step that is stable for a mode lam (1/s).

    Accepts a step and compares it with the RK4 stability limit to a relative 1e-3;
    the feedback recognizes explicit Euler's limit 2/|lam| and recalls the RK4
    stability polynomial.

    Parameters
    ----------
    Ts_max : float
        The student's largest stable step [s].
    lam : float or complex, optional
        Eigenvalue of the mode [1/s].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..sim.walker import rk4_max_step
    ref = rk4_max_step(lam)
    Ts_max, bad = _scalar(Ts_max, "Ts_max")
    if Ts_max is None:
        return bad
    if abs(Ts_max - ref) < 1e-3 * ref:
        return _report(True, f"right: |R(lam Ts)| = 1 at lam Ts = {lam * ref:.4f}")
    if abs(Ts_max - 2 / abs(lam)) < 1e-3 * ref:
        return _report(False, "that is explicit Euler's limit 2/|lam|; RK4 reaches further")
    return _report(False, "find Ts with |1 + z + z^2/2 + z^3/6 + z^4/24| = 1 for z = lam Ts")


def check_step_period(T, gait_name="walk3"):
    """Chapter 6: the converged step period of a gait preset (within 1 ms).

    Accepts a time and compares it with the period after a 30-step walk of the
    gait; the feedback says to walk until the steps converge and read the last
    step time.

    Parameters
    ----------
    T : float
        The student's step period [s].
    gait_name : str, optional
        The registered gait to walk.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..gait import walk
    r = walk(gait_name, 30)
    return _check_scalar(T, "T", r.period, 1e-3, f"right: {r.period:.4f} s",
                         "walk long enough for the steps to converge, then read the last "
                         "step time (result.step_times[-1])")


# -- chapter 6: simulation (implement and design) ------------------------------------
def _rk4_reference(f, t, x, dt):
    """One classical RK4 step, written out here so the check does not trust the student."""
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def check_rk4_step(func):
    """Chapter 6: an implementation of one classical Runge-Kutta step.

    Calls ``func(f, t, x, dt)`` on a forced, time-varying pendulum and compares the
    result with the classical RK4 step; the feedback recognizes explicit Euler, the
    midpoint rule, stages that forget to advance the time, and wrong weights.

    Parameters
    ----------
    func : callable
        ``func(f, t, x, dt) -> x_next`` for dx/dt = f(t, x).

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    def f(t, x):
        return np.array([x[1], -9.81 * np.sin(x[0]) - 0.3 * x[1] + 2.0 * np.cos(3.0 * t)])

    t, x, dt = 0.4, np.array([0.7, -0.2]), 0.05
    try:
        got = func(f, t, x.copy(), dt)
    except NotImplementedError:
        return _report(False, "the RK4 step is not implemented yet")
    except Exception as e:       # the student's code: say what it raised
        return _report(False, f"func(f, {t}, {x.tolist()}, {dt}) raised {type(e).__name__}: {e}")
    got, bad = _array(got, (2,), "the new state")
    if got is None:
        return bad
    ref = _rk4_reference(f, t, x, dt)
    if np.allclose(got, ref, rtol=1e-12, atol=1e-14):
        return _report(True, f"right: one RK4 step from t = {t} gives {np.round(got, 6).tolist()}")
    k1 = f(t, x)
    if np.allclose(got, x + dt * k1, rtol=1e-12):
        return _report(False, "that is explicit Euler, x + dt f(t, x): add the stages k2, k3, k4")
    if np.allclose(got, x + dt * f(t + dt / 2, x + dt / 2 * k1), rtol=1e-12):
        return _report(False, "that is the midpoint rule (second order): RK4 has four stages")
    frozen = _rk4_reference(lambda _t, y: f(t, y), t, x, dt)
    if np.allclose(got, frozen, rtol=1e-12):
        return _report(False, "the stages must be evaluated at t + dt/2, t + dt/2 and t + dt, "
                              "not all at t: the forcing depends on time")
    return _report(False, "not the classical step x + dt/6 (k1 + 2 k2 + 2 k3 + k4), with "
                          "k2 = f(t + dt/2, x + dt/2 k1), k3 = f(t + dt/2, x + dt/2 k2), "
                          "k4 = f(t + dt, x + dt k3)")


TORSO_TARGET_SPEED = 0.9


def torso_walk(torso, steps):
    """Walk ``walk3`` with its torso lean changed, from the design's start.

    Parameters
    ----------
    torso : float
        Torso lean the virtual constraints hold [rad].
    steps : int
        The most steps to walk.

    Returns
    -------
    WalkResult
        The walk.
    """
    from ..gait.registry import build, spec
    g = spec("walk3").gait(torso=float(torso))
    return build(g).walk(steps, g["q0"], g["dq0"], progress=False)


def check_torso_speed(torso, target=TORSO_TARGET_SPEED, steps=None):
    """Chapter 6: a torso lean for ``walk3`` that walks at a target speed within 5 %.

    Walks ``walk3`` with the lean changed (20 steps; 12 under ``bc.FAST``) and
    compares the speed of the last step (its length over its duration) with the
    target; the feedback says whether the robot fell and which way to lean.

    Parameters
    ----------
    torso : float
        The student's torso lean [rad], between 0 and 0.6.
    target : float, optional
        Target speed [m/s].
    steps : int, optional
        Steps to walk.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    import os
    FAST = os.environ.get("BIPED_COURSE_FAST") == "1"      # bc.FAST, read without importing upwards
    torso, bad = _scalar(torso, "torso")
    if torso is None:
        return bad
    if not 0.0 <= torso <= 0.6:
        return _report(False, f"torso = {torso} rad: choose a lean between 0 and 0.6 rad "
                              "(is it in degrees?)")
    steps = (12 if FAST else 20) if steps is None else int(steps)
    r = torso_walk(torso, steps)
    if r.n_steps < steps:
        return _report(False, f"with torso = {torso} rad the walk stops after {r.n_steps} "
                              f"steps ({r.stop_reason}); a lean too far back cannot walk")
    v = float(r.step_lengths[-1] / r.step_times[-1])
    err = v / target - 1
    if abs(err) <= 0.05:
        return _report(True, f"right: {v:.3f} m/s in step {steps}, {100 * err:+.1f} % off "
                             f"{target} m/s")
    way = "further forward (larger)" if v < target else "further back (smaller)"
    return _report(False, f"the last step walks at {v:.3f} m/s, {100 * err:+.1f} % off {target} "
                          f"m/s: lean the torso {way}")


# -- chapter 7: Poincare ----------------------------------------------------------------
# -- chapter 7 (graded): finite differences, Newton, a wheel designed for a speed ---------
def _henon(a, b):
    """The Henon map x -> (1 - a x1^2 + x2, b x1) and one of its fixed points."""
    x1 = (-(1 - b) + np.sqrt((1 - b) ** 2 + 4 * a)) / (2 * a)

    def P(x):
        x = np.asarray(x, float)
        return np.array([1 - a * x[0] ** 2 + x[1], b * x[0]])
    J = np.array([[-2 * a * x1, 1.0], [b, 0.0]])
    return P, np.array([x1, b * x1]), J


def stability_cases(hidden=False):
    """The maps of exercise 7.1: ``[(name, P, x_star, J), ...]`` with the exact Jacobian.

    Parameters
    ----------
    hidden : bool, optional
        False: the cases the check shows the student (a linear map with a complex pair
        just outside the unit circle, and a contracting Henon map).  True: other maps
        (a different Henon map, an unstable one, a 3-d map with a real eigenvalue
        below -1, and the rimless wheel's closed-form return map).

    Returns
    -------
    list of tuple
        ``(name, P, x_star, J)``: a label, the map ``P(x) -> ndarray``, the fixed
        point and dP/dx there.
    """
    cases = []
    if not hidden:
        A = np.array([[0.4, -0.95], [0.95, 0.4]])
        b = np.array([0.3, -0.2])
        xs = np.linalg.solve(np.eye(2) - A, b)
        cases.append(("linear map with eigenvalues 0.4 +- 0.95i", lambda x: A @ np.asarray(x, float) + b, xs, A))
        P, xs, J = _henon(0.2, 0.3)
        cases.append(("Henon map a=0.2, b=0.3", P, xs, J))
        return cases
    P, xs, J = _henon(0.35, -0.4)
    cases.append(("Henon map a=0.35, b=-0.4", P, xs, J))
    P, xs, J = _henon(1.4, 0.3)
    cases.append(("Henon map a=1.4, b=0.3 (chaotic)", P, xs, J))
    A3 = np.array([[-0.6, 0.5, 0.0], [0.4, -0.3, 0.2], [0.1, 0.0, 0.5]])
    c = np.array([0.1, 0.0, -0.1])

    def P3(x):
        x = np.asarray(x, float)
        return A3 @ x + c + 0.2 * np.sin(x - xs3)
    xs3 = np.linalg.solve(np.eye(3) - A3, c)
    cases.append(("3-d map", P3, xs3, A3 + 0.2 * np.eye(3)))
    from ..sim import rimless
    a, s = np.pi / 10, 0.12
    w = rimless.fixed_point(a, s)
    cases.append(("rimless wheel, 10 spokes, slope 0.12",
                  lambda x: np.atleast_1d(rimless.return_map(float(np.asarray(x).ravel()[0]), a, s)),
                  np.array([w]), np.array([[rimless.map_slope(w, a, s)]])))
    return cases


def check_fd_stability(fd_stability, hidden=False):
    """Chapter 7: the student's finite-difference stability verdict of a map.

    Calls ``fd_stability(P, x_star)`` on the maps of :func:`stability_cases` and
    compares the returned spectral radius with that of the exact Jacobian (to 1e-5
    relative) and the verdict with rho < 1; the feedback recognizes the real part
    taken for the modulus, the Jacobian of P(x) - x, and a verdict that contradicts
    the radius.

    Parameters
    ----------
    fd_stability : callable
        ``fd_stability(P, x_star) -> (rho, stable)``.
    hidden : bool, optional
        Use the cases the student has not seen.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    if not callable(fd_stability):
        return _report(False, f"fd_stability must be a function, got {fd_stability!r}")
    for name, P, xs, J in stability_cases(hidden):
        try:
            out = fd_stability(P, np.array(xs, float))
            rho, stable = out
            rho = float(rho)
        except NotImplementedError:
            return _report(False, "fd_stability is not implemented yet")
        except Exception as e:          # noqa: BLE001 -- the student's code may raise anything
            return _report(False, f"fd_stability raised {type(e).__name__}: {e} on the {name}; "
                                  "it must return a pair (rho, stable)")
        ev = np.linalg.eigvals(J)
        ref = float(np.abs(ev).max())
        if not np.isfinite(rho) or abs(rho - ref) > 1e-5 * max(1.0, ref):
            if abs(rho - np.abs(ev.real).max()) < 1e-5 or abs(rho - ev.real.max()) < 1e-5:
                return _report(False, f"{name}: rho = {rho:.5f} is the largest real part; the "
                                      "spectral radius is the largest MODULUS |lambda| "
                                      "(np.abs of the complex eigenvalues)")
            if abs(rho - np.abs(np.linalg.eigvals(J - np.eye(len(xs)))).max()) < 1e-5:
                return _report(False, f"{name}: you differentiated P(x) - x; stability is "
                                      "decided by the eigenvalues of dP/dx itself")
            return _report(False, f"{name}: rho = {rho:.6g}, but the spectral radius of dP/dx "
                                  f"at x* is {ref:.6g}; column i of the Jacobian is "
                                  "(P(x* + h e_i) - P(x* - h e_i)) / (2 h)")
        if not isinstance(stable, (bool, np.bool_)) or bool(stable) != (ref < 1):
            return _report(False, f"{name}: rho = {rho:.4f} is right but the verdict "
                                  f"{stable!r} is not: stable means rho < 1 (a bool)")
    return _report(True, "right: your finite-difference Jacobian gives every spectral radius "
                         "and verdict")


def _counting(P):
    calls = [0]

    def Pc(w):
        calls[0] += 1
        return P(w)
    return Pc, calls


def newton_cases(hidden=False):
    """The maps of exercise 7.2: ``[(name, P, w0, w_star), ...]``.

    Parameters
    ----------
    hidden : bool, optional
        False: two rimless wheels (8 spokes on the slope 0.08 rad, 6 spokes on
        0.3 rad).  True: wheels the student has not seen (other spoke counts, slopes,
        leg lengths), started far from the fixed point, and a scalar map whose fixed
        point is unstable (slope 2.5), which plain iteration of P cannot find.

    Returns
    -------
    list of tuple
        ``(name, P, w0, w_star)``: a label, the scalar map, the start and the exact
        fixed point.
    """
    from ..sim import rimless
    wheels = ([(8, 0.08, 1.0, 2.0), (6, 0.3, 1.0, 2.5)] if not hidden else
              [(10, 0.1, 1.0, 3.0), (5, 0.5, 0.8, 2.5), (12, 0.05, 1.3, 2.5), (7, 0.2, 1.0, 1.0)])
    cases = []
    for n, s, l, w0 in wheels:
        a = rimless.half_angle(n)
        w_star = rimless.fixed_point(a, s, l)
        if w0 <= rimless.minimum_speed(a, s, l):
            w0 = 1.05 * w_star
        cases.append((f"rimless wheel, {n} spokes, slope {s} rad, l = {l} m",
                      (lambda w, a=a, s=s, l=l: rimless.return_map(w, a, s, l)), w0, w_star))
    if hidden:
        cases.append(("map P(w) = 2.5 w - 1.5 + 0.1 (w - 1)^2 (fixed point 1, slope 2.5)",
                      lambda w: 2.5 * w - 1.5 + 0.1 * (w - 1) ** 2, 1.4, 1.0))
    return cases


def check_newton_fixed_point(newton_fixed_point, hidden=False):
    """Chapter 7: the student's Newton iteration on P(w) - w.

    Calls ``newton_fixed_point(P, w0)`` on the maps of :func:`newton_cases` and
    compares the result with the exact fixed point (to 1e-8); it also counts the
    calls to P (at most 60: Newton converges in a handful of iterations, three calls
    each).  The feedback recognizes the untouched start, a single application of P,
    plain iteration w <- P(w) (too many calls, or lost on an unstable fixed point)
    and the derivative P' used instead of P' - 1.

    Parameters
    ----------
    newton_fixed_point : callable
        ``newton_fixed_point(P, w0) -> float``.
    hidden : bool, optional
        Use the cases the student has not seen.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    if not callable(newton_fixed_point):
        return _report(False, f"newton_fixed_point must be a function, got {newton_fixed_point!r}")
    for name, P, w0, w_star in newton_cases(hidden):
        Pc, calls = _counting(P)
        try:
            w = float(np.asarray(newton_fixed_point(Pc, w0)).ravel()[0])
        except NotImplementedError:
            return _report(False, "newton_fixed_point is not implemented yet")
        except Exception as e:          # noqa: BLE001
            return _report(False, f"newton_fixed_point raised {type(e).__name__}: {e} on the "
                                  f"{name} (start {w0})")
        if np.isfinite(w) and abs(w - w_star) < 1e-8:
            if calls[0] > 60:
                return _report(False, f"{name}: right, but P was called {calls[0]} times; "
                                      "that is plain iteration w <- P(w), not Newton on "
                                      "F(w) = P(w) - w")
            continue
        if np.isfinite(w) and abs(w - w0) < 1e-12:
            return _report(False, f"{name}: you returned the start {w0}; iterate "
                                  "w <- w - F(w) / F'(w) until |F(w)| < tol")
        if np.isfinite(w) and abs(w - P(w0)) < 1e-12:
            return _report(False, f"{name}: that is P(w0), one step of the map, not its "
                                  "fixed point")

        def wrong_newton(w=w0):
            h = 1e-6
            for _ in range(50):
                d = (P(w + h) - P(w - h)) / (2 * h)
                w = w - (P(w) - w) / d
            return w
        with np.errstate(all="ignore"):
            try:
                ww = wrong_newton()
            except Exception:           # noqa: BLE001
                ww = np.nan
        if np.isfinite(w) and np.isfinite(ww) and abs(w - ww) < 1e-6:
            return _report(False, f"{name}: the derivative of F(w) = P(w) - w is P'(w) - 1, "
                                  "not P'(w)")
        return _report(False, f"{name}: got {w!r}, the fixed point is {w_star:.10f} (start "
                              f"{w0}); Newton's step is w <- w - F(w) / F'(w) with F(w) = P(w) - w "
                              "and F'(w) = P'(w) - 1 from a central difference; it converges "
                              "here (on an unstable fixed point too, where w <- P(w) does not)")
    return _report(True, "right: Newton finds every fixed point, stable or not, in a few "
                         "iterations")


#: the goal of exercise 7.3: the 8-spoke wheel's average speed [m/s]
EXERCISE_7_3_SPEED = 1.2


def rimless_speed(alpha, gamma, l=1.0, g=9.81):
    """The average speed of the rimless wheel's rolling gait: 2 l sin(alpha) / T(omega*).

    Parameters
    ----------
    alpha : float
        Half the angle between neighbouring spokes [rad].
    gamma : float
        Slope [rad].
    l : float, optional
        Spoke length [m].
    g : float, optional
        Gravity [m/s^2].

    Returns
    -------
    float
        Step length / step time at the fixed point [m/s].

    Raises
    ------
    ModelError
        For bad parameters.
    NoImpactError
        When the wheel has no rolling gait on this slope.
    """
    from ..sim import rimless
    w = rimless.fixed_point(alpha, gamma, l, g)
    return 2 * l * np.sin(alpha) / rimless.step_time(w, alpha, gamma, l, g)


def check_wheel_slope(gamma, speed=EXERCISE_7_3_SPEED, tol=0.01):
    """Chapter 7: a slope on which the 8-spoke wheel rolls at a target average speed.

    Accepts a slope [rad] and compares the average speed of the wheel's rolling gait
    (step length 2 l sin(alpha) over the step time at omega*) with the target, to
    ``tol`` relative; the feedback recognizes degrees, a slope too shallow for a
    gait, and omega* = target (the rate taken for the speed).

    Parameters
    ----------
    gamma : float
        The student's slope [rad].
    speed : float, optional
        The target speed [m/s].
    tol : float, optional
        Relative tolerance on the speed.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..errors import BipedCourseError
    from ..sim import rimless
    v, bad = _scalar(gamma, "gamma")
    if v is None:
        return bad
    a = rimless.half_angle(8)
    if v >= a:
        return _report(False, f"gamma = {v} rad is not below alpha = pi/8 = {a:.4f} rad"
                              + (" (is it in degrees? use radians)" if v > 1 else ""))
    try:
        vs = rimless_speed(a, v)
    except BipedCourseError as e:
        return _report(False, f"gamma = {v} rad has no rolling gait: {e}")
    if abs(vs - speed) <= tol * speed:
        return _report(True, f"right: on {v:.4f} rad the wheel rolls at {vs:.4f} m/s "
                             f"(omega* = {rimless.fixed_point(a, v):.4f} rad/s)")
    if abs(rimless.fixed_point(a, v) - speed) < 0.02 * speed:
        return _report(False, f"on {v:.4f} rad omega* = {speed} rad/s, the post-impact RATE; the "
                              f"goal is the average SPEED step length / step time, here {vs:.4f} m/s")
    return _report(False, f"on {v:.4f} rad the wheel rolls at {vs:.4f} m/s, "
                          f"{'too slow: steepen' if vs < speed else 'too fast: flatten'} the "
                          f"slope (the goal is {speed} m/s within {100 * tol:.0f} %)")


# -- chapter 8 (graded): Bezier polynomials, delta_zero^2 from the impact, an HZD design --
def bezier_cases(hidden=False):
    """The coefficient sets and arguments of exercise 8.1: ``[(alpha, s), ...]``.

    Parameters
    ----------
    hidden : bool, optional
        False: walk3's own coefficients at s = 0.3 and a cubic at s = 0.8.  True:
        random coefficients of degrees 1 to 7, at the ends and at random s.

    Returns
    -------
    list of tuple
        ``(alpha, s)`` with alpha of shape (m, M + 1).
    """
    if not hidden:
        from ..gait import walk3
        return [(walk3.outputs().alpha, 0.3), (np.array([[0.0, 1.0, -1.0, 2.0]]), 0.8)]
    rng = np.random.default_rng(81)
    cases = []
    for M in range(1, 8):
        a = rng.normal(size=(int(rng.integers(1, 4)), M + 1))
        for s in (0.0, 1.0, float(rng.uniform()), float(rng.uniform())):
            cases.append((a, s))
    return cases


def check_bezier(bezier_fn, hidden=False):
    """Chapter 8: the student's Bezier polynomial and its derivative in s.

    Calls ``bezier_fn(alpha, s)`` on :func:`bezier_cases` and compares both returned
    arrays with :func:`~biped_course.control.outputs.bezier` to 1e-10; the feedback
    recognizes the missing binomial coefficients, the missing factor M of the
    derivative and a swapped s and 1 - s.

    Parameters
    ----------
    bezier_fn : callable
        ``bezier_fn(alpha, s) -> (b, db)``, arrays of shape (m,).
    hidden : bool, optional
        Use the cases the student has not seen.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    from ..control.outputs import bezier
    if not callable(bezier_fn):
        return _report(False, f"bezier_fn must be a function, got {bezier_fn!r}")
    for alpha, s in bezier_cases(hidden):
        alpha = np.asarray(alpha, float)
        M = alpha.shape[1] - 1
        b_ref, d_ref, _ = bezier(alpha, s)
        try:
            b, d = bezier_fn(alpha.copy(), s)
            b = np.asarray(b, float).reshape(alpha.shape[0])
            d = np.asarray(d, float).reshape(alpha.shape[0])
        except NotImplementedError:
            return _report(False, "the Bezier function is not implemented yet")
        except Exception as e:          # noqa: BLE001
            return _report(False, f"bezier raised {type(e).__name__}: {e} for degree {M} at "
                                  f"s = {s}; return a pair (b, db) of arrays of shape (m,)")
        where = f"degree {M} at s = {s:.3f}"
        if not np.allclose(b, b_ref, atol=1e-10):
            k = np.arange(M + 1)
            if np.allclose(b, alpha @ (s ** k * (1 - s) ** (M - k)), atol=1e-10):
                return _report(False, f"{where}: the binomial coefficients C(M, k) are missing")
            if np.allclose(b, bezier(alpha, 1 - s)[0], atol=1e-10):
                return _report(False, f"{where}: s and 1 - s are swapped: alpha_0 is the value "
                                      "at s = 0, the start of the step")
            return _report(False, f"{where}: b = {np.round(b, 6)}, expected {np.round(b_ref, 6)}; "
                                  "b(s) = sum_k alpha_k C(M,k) s^k (1-s)^(M-k)")
        if not np.allclose(d, d_ref, atol=1e-10):
            if M > 1 and np.allclose(M * d, d_ref, atol=1e-10):
                return _report(False, f"{where}: the derivative lacks the factor M = {M}")
            return _report(False, f"{where}: db/ds = {np.round(d, 6)}, expected "
                                  f"{np.round(d_ref, 6)}; db/ds = M sum_k (alpha_(k+1) - "
                                  "alpha_k) C(M-1,k) s^k (1-s)^(M-1-k)")
    return _report(True, "right: b(s) and db/ds match on every case")


def delta_zero_cases(hidden=False):
    """The designs of exercise 8.2: ``[(name, model, outputs), ...]``.

    Parameters
    ----------
    hidden : bool, optional
        False: walk3_hzd's constraints at the step angle 0.26 rad.  True: walk3_hzd at
        (0.32, 0.3, 0.1) and (0.28, 0.35, 0.0), and RABBIT's five-link constraints.

    Returns
    -------
    list of tuple
        ``(name, model, outputs)``: a label, the compiled model, invariant outputs.
    """
    from ..gait import walk3_hzd
    m = walk3_hzd.model()
    if not hidden:
        return [("walk3_hzd, step angle 0.26 rad", m, walk3_hzd.outputs(step_angle=0.26))]
    from ..gait import rabbit5_hzd
    return [("walk3_hzd (0.32, 0.3, 0.1)", m, walk3_hzd.outputs(0.32, 0.3, 0.1)),
            ("walk3_hzd (0.28, 0.35, 0.0)", m, walk3_hzd.outputs(0.28, 0.35, 0.0)),
            ("rabbit5_hzd", rabbit5_hzd.model(), rabbit5_hzd.outputs())]


def check_delta_zero_fn(delta_zero_sq_fn, hidden=False):
    """Chapter 8: the student's delta_zero^2 from the impact of the surface.

    Calls ``delta_zero_sq_fn(model, out)`` on :func:`delta_zero_cases` and compares
    it with :func:`~biped_course.control.hzd.zero_dynamics`'s delta_zero^2 to 1e-9;
    the feedback recognizes delta_zero unsquared, the inverted ratio and the wrong
    row of D (sigma is the last, unactuated row).

    Parameters
    ----------
    delta_zero_sq_fn : callable
        ``delta_zero_sq_fn(model, out) -> float``.
    hidden : bool, optional
        Use the designs the student has not seen.

    Returns
    -------
    bool
        True if every case is right, False otherwise (the verdict is also printed).
    """
    from ..control import hzd
    if not callable(delta_zero_sq_fn):
        return _report(False, f"delta_zero_sq_fn must be a function, got {delta_zero_sq_fn!r}")
    for name, m, out in delta_zero_cases(hidden):
        try:
            v = float(delta_zero_sq_fn(m, out))
        except NotImplementedError:
            return _report(False, "the delta_zero^2 function is not implemented yet")
        except Exception as e:          # noqa: BLE001
            return _report(False, f"{name}: raised {type(e).__name__}: {e}")
        imp = hzd.surface_impact(m, out)
        d = hzd.impact_gain(m, out, imp)
        ref = d * d
        if np.isfinite(v) and abs(v - ref) < 1e-9:
            continue
        if abs(v - d) < 1e-9:
            return _report(False, f"{name}: that is delta_zero = sigma+/sigma-; the map acts on "
                                  "zeta = sigma^2 / 2, so square it")
        if abs(v - 1 / ref) < 1e-9:
            return _report(False, f"{name}: the ratio is inverted: delta_zero = sigma+ / sigma-, "
                                  "after over before")
        r0 = (m.D(imp["q_plus"])[0] @ imp["dq_plus"]) / (m.D(imp["q_minus"])[0] @ imp["dq_minus"])
        if abs(v - r0 * r0) < 1e-9:
            return _report(False, f"{name}: sigma is the LAST row of D times dq, the momentum "
                                  "conjugate to the unactuated coordinate")
        return _report(False, f"{name}: got {v!r}, expected {ref:.6f}; sigma = D(q)[n-1] @ dq "
                              "before and after the impact of hzd.surface_impact")
    return _report(True, "right: delta_zero^2 matches on every design")


#: the goal of exercise 8.3: the largest delta_zero^2, and the steps to walk
EXERCISE_8_3 = {"delta_zero_sq": 0.69, "steps": 20}


def check_hzd_design(design, steps=None):
    """Chapter 8: a walk3_hzd design whose gait contracts faster than walk3_hzd's own.

    ``design = (step_angle, torso, lead)`` of :func:`biped_course.gait.walk3_hzd.outputs`.
    The check makes the constraints impact invariant, needs a periodic orbit of the
    hybrid zero dynamics with delta_zero^2 below ``EXERCISE_8_3["delta_zero_sq"]``
    and walks the full robot from it for ``steps`` steps without a fall.  The feedback
    names which goal fails, with the number.

    Parameters
    ----------
    design : sequence of 3 float
        step_angle [rad], torso [rad], lead [rad].
    steps : int, optional
        Steps to walk (default ``EXERCISE_8_3["steps"]``).

    Returns
    -------
    bool
        True if the design meets the goals, False otherwise (the verdict is also printed).
    """
    from ..control import hzd
    from ..errors import BipedCourseError
    from ..gait import build, walk3_hzd
    from ..sim.walker import Walker
    steps = EXERCISE_8_3["steps"] if steps is None else int(steps)
    d, bad = _array(design, (3,), "design (step_angle, torso, lead)")
    if d is None:
        return bad
    name = "(" + ", ".join(f"{x:g}" for x in d) + ")"
    m = walk3_hzd.model()
    try:
        out = walk3_hzd.outputs(*d)
        zd = hzd.zero_dynamics(m, out)
    except BipedCourseError as e:
        return _report(False, f"design {name}: the constraints cannot be made invariant: {e}")
    if not zd.exists:
        return _report(False, f"design {name}: the zero dynamics has no periodic orbit "
                              "(the stance phase cannot get over the top or the impact "
                              "stops it; try a smaller step angle)")
    goal = EXERCISE_8_3["delta_zero_sq"]
    if not zd.delta_zero_sq < goal:
        return _report(False, f"design {name}: delta_zero^2 = {zd.delta_zero_sq:.4f}, not "
                              f"below {goal}; it depends on the pre-impact pose and velocity "
                              "direction: a longer step or more lead lowers it")
    wb = build("walk3_hzd")
    w = Walker(m, out, wb.K, u_max=wb.gait.get("u_max"),
               impact_rule=wb.gait.get("impact_rule", "crossing"))
    x = zd.state()
    try:
        r = w.walk(steps, x[:3], x[3:])
    except BipedCourseError as e:
        return _report(False, f"design {name}: the robot does not walk: {e}")
    if r.fell or r.n_steps < steps:
        return _report(False, f"design {name}: delta_zero^2 = {zd.delta_zero_sq:.4f} is fine "
                              f"but the robot falls after {r.n_steps} of {steps} steps (the swing "
                              "foot or the torque limit); stay closer to walk3_hzd's design")
    return _report(True, f"right: delta_zero^2 = {zd.delta_zero_sq:.4f} < {goal}, {steps} steps "
                         f"walked, period {zd.summary()['period']:.3f} s")


# -- chapter 9: five links -------------------------------------------------------------
def check_mass_and_cog(mass_and_cog, cases=None):
    """Chapter 9: a function for a five-link robot's total mass and centre of mass.

    Calls ``mass_and_cog(params, q)`` on the RABBIT preset at its mid-stance pose (and
    on ``cases``, if given) and compares with the compiled model's ``total_mass`` and
    ``cog(q)`` to within 1e-9 kg and 1e-9 m; the feedback recognizes a sum without
    the division by the total mass, an unweighted mean of the links' centres, and a
    total mass that leaves links out.

    Parameters
    ----------
    mass_and_cog : callable
        The student's function ``(params, q) -> (M, [x, y])``: the total mass [kg] and
        the centre of mass [m], in the stance-foot frame.
    cases : list of tuple, optional
        More ``(params, q)`` cases to try.

    Returns
    -------
    bool
        True if the function is right on every case, False otherwise (the verdict is
        also printed).
    """
    from ..model.loader import numeric_model
    from ..model.presets import RABBIT
    todo = [(dict(RABBIT["params"]), np.array(RABBIT["q0"], float))] + list(cases or [])
    for k, (params, q) in enumerate(todo):
        got, bad = _call(mass_and_cog, "mass_and_cog", dict(params), np.array(q, float))
        if bad is not None:
            return bad
        try:
            M, c = got
        except (TypeError, ValueError):
            return _report(False, f"mass_and_cog must return two things, (M, [x, y]), "
                                  f"got {got!r}")
        M, bad = _scalar(M, "M")
        if M is None:
            return bad
        c, bad = _array(c, (2,), "the centre of mass")
        if c is None:
            return bad
        m = numeric_model(5, params)
        where = "RABBIT" if k == 0 else f"case {k}"
        if abs(M - m.total_mass) > 1e-9:
            links = ", ".join(f"m{i}" for i in range(1, 6))
            return _report(False, f"{where}: M = {M:g} kg, but the five links ({links}) "
                                  f"weigh {m.total_mass:g} kg together")
        ref = m.cog(q)
        links = m.com(q)
        if np.abs(c - ref).max() < 1e-9:
            continue
        if np.abs(c - ref * m.total_mass).max() < 1e-6:
            return _report(False, f"{where}: that is sum_i m_i c_i: divide by the total mass")
        if np.abs(c - links.mean(axis=0)).max() < 1e-6:
            return _report(False, f"{where}: that is the mean of the links' centres: weight "
                                  "each by its mass")
        return _report(False, f"{where}: the centre of mass is {np.round(c, 4)} m, not "
                              "right: c = sum_i m_i c_i / M, c_i the rows of model.com(q)")
    return _report(True, f"right on {len(todo)} robot(s)")


def knee_outputs(knee_peak):
    """``rabbit5``'s virtual constraints with the swing knee's profile scaled to a peak.

    The Bezier coefficients of the swing knee's output are scaled so that the largest
    is ``knee_peak``; the rest of the gait is unchanged (step angle and torso 0.25 rad).

    Parameters
    ----------
    knee_peak : float
        The peak swing-knee bend [rad].

    Returns
    -------
    VirtualConstraints
        The outputs, for :func:`biped_course.gait.clearance`.

    Raises
    ------
    DesignError
        For a peak that is not a positive, finite number.
    """
    from ..errors import DesignError
    from ..gait import spec
    try:
        k = float(knee_peak)
    except (TypeError, ValueError):
        raise DesignError(f"knee_peak = {knee_peak!r}: must be a number [rad]") from None
    if not (np.isfinite(k) and k > 0):
        raise DesignError(f"knee_peak = {knee_peak!r}: must be a positive, finite bend [rad]")
    out = spec("rabbit5").outputs(step_angle=0.25, torso=0.25)
    out.alpha[2] = out.alpha[2] / out.alpha[2].max() * k
    return out


#: exercise 9.2: the clearance asked for [m], the part of the swing, the samples of s
KNEE_CLEARANCE, KNEE_MID, KNEE_SAMPLES = 0.01, (0.25, 0.75), 201


def mid_swing_clearance(knee_peak, samples=KNEE_SAMPLES):
    """The lowest swing-foot height over the middle half of the swing, for a knee peak.

    Parameters
    ----------
    knee_peak : float
        The peak swing-knee bend [rad] (:func:`knee_outputs`).
    samples : int, optional
        Number of values of s in [0, 1].

    Returns
    -------
    float
        The lowest foot height [m] for s in :data:`KNEE_MID`.

    Raises
    ------
    DesignError
        For a peak that is not a positive, finite number.
    """
    from ..gait import clearance
    from ..model.loader import numeric_model
    _, prof = clearance(numeric_model(5), knee_outputs(knee_peak), -np.inf, samples=samples)
    s, y = prof[:, 0], prof[:, 2]
    return float(y[(s >= KNEE_MID[0]) & (s <= KNEE_MID[1])].min())


def check_knee_design(knee_peak, tol=0.01):
    """Chapter 9: the smallest peak knee bend that keeps the swing foot 1 cm up mid-swing.

    The foot must stay at least :data:`KNEE_CLEARANCE` above the floor over the middle
    half of the swing with ``knee_peak``, and dip below it with ``knee_peak - tol``;
    the feedback gives the clearance in mm and says whether to bend more or less.

    Parameters
    ----------
    knee_peak : float
        The student's peak swing-knee bend [rad].
    tol : float, optional
        How close to the smallest bend the answer must be [rad].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    k, bad = _scalar(knee_peak, "knee_peak")
    if k is None:
        return bad
    if k <= tol or k > 1.5:
        return _report(False, f"knee_peak = {k:g} rad: look between {tol:g} and 1.5 rad")
    low = mid_swing_clearance(k)
    goal = 1000 * KNEE_CLEARANCE
    if low < KNEE_CLEARANCE:
        return _report(False, f"with a peak of {k:g} rad the foot comes down to "
                              f"{1000 * low:.1f} mm mid-swing, under {goal:g} mm: bend more")
    below = mid_swing_clearance(k - tol)
    if below >= KNEE_CLEARANCE:
        return _report(False, f"{k - tol:g} rad still keeps {1000 * below:.1f} mm: the "
                              "smallest bend is lower")
    return _report(True, f"right: {k:.3f} rad keeps {1000 * low:.1f} mm, {k - tol:.3f} rad "
                         f"only {1000 * below:.1f} mm")


#: exercise 9.3: the gait, the steps it must walk and the answer's tolerance [N m]
TORQUE_GAIT, TORQUE_STEPS, TORQUE_TOL = "rabbit5", 10, 1.0


def check_rabbit_torque_limit(u_limit):
    """Chapter 9: the smallest torque limit at which rabbit5 still walks.

    :func:`check_torque_limit` for :data:`TORQUE_GAIT`: it must walk
    :data:`TORQUE_STEPS` steps with every motor saturated at ``u_limit`` and fall
    with ``u_limit - TORQUE_TOL``.

    Parameters
    ----------
    u_limit : float
        The student's torque limit [N m].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    return check_torque_limit(u_limit, TORQUE_GAIT, TORQUE_STEPS, TORQUE_TOL)


# -- chapter 10: is the gait physically possible? ---------------------------------------
def reaction_case():
    """Chapter 10's ground-reaction case: RABBIT early in a step, motors working.

    RABBIT (the ``rabbit5`` gait's model) right after an impact, on its gait's
    initial state, with a fixed set of hip and knee torques.

    Returns
    -------
    model : NumericModel
        The compiled dof-5 model with the RABBIT parameters.
    q : ndarray, shape (5,)
        The pose [rad], in shape coordinates.
    dq : ndarray, shape (5,)
        The velocities [rad/s].
    u : ndarray, shape (4,)
        The torques [N m].
    """
    from ..gait import spec
    from ..model.loader import numeric_model
    from ..model.presets import RABBIT
    g = spec("rabbit5").gait()
    m = numeric_model(5, RABBIT["params"])
    return m, np.array(g["q0"], float), np.array(g["dq0"], float), \
        np.array([40.0, -60.0, 30.0, 10.0])


#: exercise 10.3's gait and walk: an optimized gait the chapter does not walk
FRICTION_GAIT, FRICTION_STEPS = "rabbit5_v100", 4

_WALK_FORCES = {}


def walk_forces_of(gait_name, steps):
    """The contact forces of a registered gait's walk, walked once and kept.

    Parameters
    ----------
    gait_name : str
        The registered gait.
    steps : int
        Number of steps to walk.

    Returns
    -------
    dict
        What :func:`biped_course.sim.analysis.walk_forces` returns for the walk.
    """
    key = (gait_name, int(steps))
    if key not in _WALK_FORCES:
        from ..gait import walk
        from ..sim.analysis import walk_forces
        _WALK_FORCES[key] = walk_forces(walk(gait_name, int(steps), progress=False))
    return _WALK_FORCES[key]


def _call(fn, name, *args):
    """(result, None), or (None, False) after reporting what the student's function raised."""
    if not callable(fn):
        return None, _report(False, f"{name} must be a function, got {fn!r}")
    try:
        return fn(*args), None
    except NotImplementedError:
        return None, _report(False, f"{name} is not implemented yet")
    except Exception as e:                  # noqa: BLE001 -- the student's code, any error
        return None, _report(False, f"{name} raised {type(e).__name__}: {e}")


def check_ground_reaction_function(ground_reaction_fn, states=None):
    """Chapter 10: a function for the ground's force on the stance foot, F = m a_com + [0, m g].

    Calls ``ground_reaction_fn(model, q, dq, ddq)`` on :func:`reaction_case` (and on
    ``states``, if given) and compares with the extended model's pin force
    (:func:`biped_course.model.forces.ground_reaction`) to within 0.02 N; the
    feedback recognizes a force without the weight, with the wrong sign, the weight
    alone, or a centre of mass without the link masses.

    Parameters
    ----------
    ground_reaction_fn : callable
        The student's function ``(model, q, dq, ddq) -> [F_x, F_y]`` [N].
    states : list of tuple, optional
        More ``(model, q, dq, ddq)`` cases to try.

    Returns
    -------
    bool
        True if the function is right on every case, False otherwise (the verdict is
        also printed).
    """
    from ..model.forces import ground_reaction
    m, q, dq, u = reaction_case()
    cases = [(m, q, dq, m.accel(q, dq, u))] + list(states or [])
    for k, (mod, qk, dqk, ddqk) in enumerate(cases):
        F, bad = _call(ground_reaction_fn, "ground_reaction", mod, np.array(qk, float),
                       np.array(dqk, float), np.array(ddqk, float))
        if bad is not None:
            return bad
        F, bad = _array(F, (2,), "F")
        if F is None:
            return bad
        ref = ground_reaction(mod, qk, dqk, ddqk)
        W = np.array([0.0, mod.total_mass * mod.params["g"]])
        close = lambda a: np.abs(F - a).max() < 2e-2       # noqa: E731
        where = "the exercise's case" if k == 0 else f"case {k}"
        if close(ref):
            continue
        if close(ref - W):
            return _report(False, f"{where}: that is m a_com alone: the ground also carries "
                                  "the weight, F = m a_com + [0, m g]")
        if close(-ref):
            return _report(False, f"{where}: the sign: F is the force of the ground on the "
                                  "foot (F_y > 0 pushes up)")
        if close(W):
            return _report(False, f"{where}: that is the weight alone: add the rate of "
                                  "change of the momentum, sum_i m_i a_ci")
        if close((ref - W) / mod.total_mass * len(mod.masses) + W) or \
                close((ref - W) / mod.total_mass + W):
            return _report(False, f"{where}: weight each link's acceleration by its own "
                                  "mass, sum_i m_i a_ci (model.masses)")
        return _report(False, f"{where}: F = {np.round(F, 3)} N is not right: "
                              "F = sum_i m_i a_ci + [0, m g], a_ci the second time "
                              "derivative of model.com along q + t dq + t^2/2 ddq")
    return _report(True, f"right on {len(cases)} state(s): F = sum_i m_i a_ci + [0, m g]")


def contact_ok_reference(f, mu):
    """Whether a walk keeps its contact with the floor: the verdict of exercise 10.2.

    The ground pushes (F_y > 0) and the force lies in the friction cone,
    |F_x| <= mu F_y (2.64), at every sample and for every impact impulse, and the
    trailing foot lifts off (a positive upward velocity) after every impact.

    Parameters
    ----------
    f : dict
        What :func:`biped_course.sim.analysis.walk_forces` returns (``F``,
        ``impulses``, ``liftoff``).
    mu : float
        The friction coefficient.

    Returns
    -------
    bool
        True if every contact condition holds.
    """
    def cone(F):
        F = np.atleast_2d(np.asarray(F, float)).reshape(-1, 2)
        return bool(np.all((F[:, 1] > 0) & (np.abs(F[:, 0]) <= mu * F[:, 1])))
    return cone(f["F"]) and cone(f["impulses"]) and bool(np.all(np.asarray(f["liftoff"]) > 0))


def contact_cases():
    """Small made-up walks for exercise 10.2, each with the verdict the cone gives.

    Returns
    -------
    list of tuple
        ``(description, forces, mu, verdict)``; ``forces`` has the keys ``F``
        (N, 2), ``impulses`` (k, 2) and ``liftoff`` (k,) of
        :func:`biped_course.sim.analysis.walk_forces`.
    """
    good_F = np.array([[10.0, 300.0], [-50.0, 250.0], [80.0, 320.0]])
    good_I = np.array([[-6.0, 15.0], [-7.0, 16.0]])
    lift = np.array([0.4, 0.5])
    def f(F=good_F, imp=good_I, lo=lift):        # noqa: E306
        return {"F": np.array(F, float), "impulses": np.array(imp, float),
                "liftoff": np.array(lo, float)}
    return [
        ("a walk inside the cone", f(), 0.6, True),
        ("a sample that slides forward, |F_x| > mu F_y", f(F=[[10, 300], [200, 250]]), 0.6,
         False),
        ("a sample that slides backward, F_x < -mu F_y", f(F=[[10, 300], [-200, 250]]), 0.6,
         False),
        ("a pin that pulls, F_y < 0, with a small F_x", f(F=[[10, 300], [1.0, -20]]), 0.6,
         False),
        ("an impact impulse outside the cone", f(imp=[[-6, 15], [-12, 16]]), 0.6, False),
        ("an impulse that pulls", f(imp=[[-6, 15], [0.5, -1]]), 0.6, False),
        ("a trailing foot that does not lift off", f(lo=[0.4, -0.1]), 0.6, False),
        ("the same walk on a floor of mu = 0.2", f(), 0.2, False),
    ]


def check_contact_verdict(contact_ok, cases=None):
    """Chapter 10: a verdict on a walk's contact, the friction cone and lift-off.

    Calls ``contact_ok(forces, mu)`` on small made-up walks (:func:`contact_cases`)
    and on the contact forces of a real walk at two friction coefficients, and
    compares with :func:`contact_ok_reference`; the feedback names the first case the
    verdict gets wrong.

    Parameters
    ----------
    contact_ok : callable
        The student's function ``(forces, mu) -> bool``.
    cases : list of tuple, optional
        Other ``(description, forces, mu)`` cases to try instead.

    Returns
    -------
    bool
        True if every verdict is right, False otherwise (the verdict is also printed).
    """
    if cases is None:
        real = walk_forces_of("rabbit5", 2)
        cases = [c[:3] for c in contact_cases()]
        cases += [("rabbit5's walk on mu = 1", real, 1.0), ("rabbit5's walk on mu = 0.3",
                                                             real, 0.3)]
    for what, f, mu in cases:
        v, bad = _call(contact_ok, "contact_ok", f, mu)
        if bad is not None:
            return bad
        if not isinstance(v, (bool, np.bool_)):
            return _report(False, f"contact_ok must return True or False, got {v!r}")
        ref = contact_ok_reference(f, mu)
        if bool(v) != ref:
            return _report(False, f"{what}: the verdict is {bool(v)}, it should be {ref}")
    return _report(True, f"right on {len(cases)} walks")


def check_friction_design(mu_min, contact_ok=None, gait_name=None, steps=None, tol=2e-3):
    """Chapter 10: the smallest friction coefficient on which a gait keeps its contact.

    The contact conditions (:func:`contact_ok_reference`) must hold on ``mu_min`` and
    fail on ``mu_min - tol``.  The feedback says whether to look higher or lower, and
    whether the student's own ``contact_ok`` disagrees at the answer.

    Parameters
    ----------
    mu_min : float
        The student's friction coefficient (dimensionless).
    contact_ok : callable, optional
        The student's verdict of exercise 10.2, to compare.
    gait_name : str, optional
        The registered gait; default :data:`FRICTION_GAIT`.
    steps : int, optional
        Steps of its walk; default :data:`FRICTION_STEPS`.
    tol : float, optional
        How close to the smallest coefficient the answer must be.

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    gait_name = gait_name or FRICTION_GAIT
    steps = steps or FRICTION_STEPS
    v, bad = _scalar(mu_min, "mu_min")
    if v is None:
        return bad
    if v <= tol:
        return _report(False, f"mu_min = {v:g}: a floor without friction holds no walk, "
                              "look higher")
    f = walk_forces_of(gait_name, steps)
    if not contact_ok_reference(f, v):
        return _report(False, f"on mu = {v:g} {gait_name} slips or loses contact: look higher")
    if contact_ok_reference(f, v - tol):
        return _report(False, f"{gait_name} still holds on mu = {v - tol:g}: look lower")
    if contact_ok is not None:
        mine, bad = _call(contact_ok, "contact_ok", f, v)
        if bad is not None:
            return bad
        if not mine:
            return _report(False, f"your contact_ok says {gait_name} fails on mu = {v:g}, "
                                  "but it holds: check exercise 10.2")
    return _report(True, f"right: {gait_name} holds on mu = {v:.3f} and slips on "
                         f"mu = {v - tol:.3f}")


# -- chapter 11: dashboard ------------------------------------------------------------------
#: exercise 11.1 opens the dashboard on this design: walk3 with its torso leaning 0.05 rad
#: (instead of 0.2) falls in its third step
DASHBOARD_START = {"torso": 0.05}


def check_dashboard_walk(dash, steps=10, start=None):
    """Chapter 11: the last walk completed ``steps`` steps, from changed settings.

    The settings must differ from the falling ones the exercise opened the dashboard
    with (:data:`DASHBOARD_START`).

    Accepts a dashboard and looks at its last walk and the settings that walk used; the
    feedback asks for a walk first, gives the reason the walk stopped, says when the
    settings are still those the dashboard opened with (or the dashboard was not opened
    as the exercise opens it), or reports the steps, the speed and what was changed.

    Parameters
    ----------
    dash : Dashboard
        The student's dashboard (its ``result`` is the last walk, ``result_settings``
        what it was walked with, ``start_settings`` what it opened with).
    steps : int, optional
        The fewest steps the walk must complete.
    start : dict, optional
        The design the exercise opens the dashboard with; default
        :data:`DASHBOARD_START`.

    Returns
    -------
    bool
        True if the last walk completed the steps without a fall and with settings other than the ones the dashboard opened with, False otherwise (the verdict is also printed).
    """
    start = DASHBOARD_START if start is None else start
    opened = getattr(dash, "start_settings", None) or {}
    how = "Dashboard(\"walk3\", design=ex.DASHBOARD_START)"
    if any(opened.get(k) != v for k, v in start.items()):
        return _report(False, f"open the dashboard as the exercise does, {how}: it starts "
                              f"from a setting that falls ({start})")
    r = getattr(dash, "result", None)
    if r is None:
        return _report(False, "press Walk first")
    if r.fell or r.n_steps < steps:
        return _report(False, f"the last walk: {r.stop_reason}. Change a slider (torso lean, "
                              "step angle, ...) and walk again")
    used = getattr(dash, "result_settings", None) or {}
    if used.get("gait") != opened.get("gait"):
        return _report(False, f"the exercise is about {opened.get('gait')}: walk it, not "
                              f"{used.get('gait')}")
    changed = {k: (opened.get(k), v) for k, v in used.items() if opened.get(k) != v}
    if not changed:
        return _report(False, "that walk used the settings the dashboard opened with; "
                              "change them until the robot walks")
    what = ", ".join(f"{k} {a!r} -> {b!r}" for k, (a, b) in changed.items())
    return _report(True, f"right: {r.n_steps} steps at {r.speed:.2f} m/s after changing {what}")


def check_torque_limit(u_limit, gait_name="walk3", steps=10, tol=5.0):
    """Chapter 11: the smallest torque limit u_max at which the gait still walks.

    The smallest torque limit u_max (N m, to within ``tol``) at which the gait
    still walks ``steps`` steps: it must walk at u_limit and fall at
    u_limit - tol.  Accepts a limit and walks the gait at both; the feedback says
    whether to look higher or lower.

    Parameters
    ----------
    u_limit : float
        The student's torque limit [N m].
    gait_name : str, optional
        The registered gait to walk.
    steps : int, optional
        Number of steps the gait must walk.
    tol : float, optional
        How close to the smallest limit the answer must be [N m].

    Returns
    -------
    bool
        True if the answer is right, False otherwise (the verdict is also printed).
    """
    from ..gait import build
    u, bad = _scalar(u_limit, "u_limit")
    if u is None:
        return bad
    if u <= tol:
        return _report(False, f"at {u:g} N m the motors cannot hold the torso: look higher")
    w = build(gait_name)
    q0, dq0 = w.gait["q0"], w.gait["dq0"]
    walks = lambda lim: w.with_(u_max=lim).walk(steps, q0, dq0).n_steps == steps  # noqa: E731
    if not walks(u):
        return _report(False, f"at u_max = {u:g} N m the robot does not walk {steps} steps: "
                              "raise the limit")
    if walks(u - tol):
        return _report(False, f"it still walks at {u - tol:g} N m: the limit is lower")
    return _report(True, f"right: it walks at {u:g} N m and not at {u - tol:g} N m")
