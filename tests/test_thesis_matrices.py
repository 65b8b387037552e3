"""The printed dof-3 matrices of the thesis, entry by entry (convention='thesis')."""
import pytest
import sympy as sp

import biped_course as bc

cos, sin = sp.cos, sp.sin
R = sp.Rational


@pytest.fixture(scope="module")
def m():
    return bc.derive(3, convention="thesis", coords="shape")


def syms(m):
    P = m.params
    q1, q2, q3 = m.q
    dq1, dq2, dq3 = m.dq
    return (q1, q2, q3, dq1, dq2, dq3, P["l1"], P["m1"], P["J1"], P["l3"], P["m3"],
            P["J3"], P["g"])


def printed_D(m):
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    return {
        (0, 0): J1 + l1**2 * m1 / 2 + l1**2 * m3 / 4,                                  # (2.36)
        (0, 1): -l1**2 * m1 * cos(q1 - q2) / 4,                                         # (2.37)
        (0, 2): l1 * (2 * l1 * m1 + l1 * m3 - l3 * m3 * cos(q1) - l1 * m1 * cos(q1 - q2)) / 4,  # (2.38)
        (1, 1): m1 * l1**2 / 4 + J1,                                                    # (2.39)
        (1, 2): -l1**2 * m1 * (cos(q1 - q2) - 1) / 4,                                   # (2.40)
        (2, 2): (J3 + 3 * l1**2 * m1 / 4 + l1**2 * m3 / 4 + l3**2 * m3 / 4               # (2.41)
                 - l1**2 * m1 * cos(q1 - q2) / 2 - l1 * l3 * m3 * cos(q1) / 2),
    }


def printed_C(m):
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    return {
        (0, 1): -R(1, 4) * l1**2 * sin(q1 - q2) * m1 * (dq2 + dq3),                     # (2.42)
        (0, 2): -R(1, 4) * l1 * (dq3 * l3 * m3 * sin(q1) + dq2 * l1 * m1 * sin(q1 - q2)  # (2.43)
                                  + dq3 * l1 * m1 * sin(q1 - q2)),
        (1, 2): R(1, 4) * l1**2 * m1 * sin(q1 - q2) * (dq1 + dq3),                      # (2.44)
        (2, 2): R(1, 4) * l1 * (dq1 * l3 * m3 * sin(q1) + dq1 * l1 * m1 * sin(q1 - q2)   # (2.45)
                                 - dq2 * l1 * m1 * sin(q1 - q2)),
    }


def printed_G(m):
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    return [
        g * l1 * m1 * sin(q1 + q3) + g * l1 * m3 * sin(q1 + q3) / 2,                      # (2.46)
        -g * l1 * m1 * sin(q2 + q3) / 2,                                                  # (2.47)
        (g * m1 * (l1 * sin(q1 + q3) / 2 - l1 * sin(q2 + q3) / 2)                         # (2.48)
         + g * m3 * (l1 * sin(q1 + q3) / 2 - l3 * sin(q3) / 2) + g * l1 * m1 * sin(q1 + q3) / 2),
    ]


def printed_Di(m):
    q1, q2, q3, dq1, dq2, dq3, l1, m1, J1, l3, m3, J3, g = syms(m)
    d = dict(printed_D(m))                                                               # (2.76)-(2.78), (2.81), (2.82), (2.85)
    d.update({
        (0, 3): -l1 * cos(q1 + q3) * (2 * m1 + m3) / 2,                                   # (2.79)
        (0, 4): l1 * sin(q1 + q3) * (2 * m1 + m3) / 2,                                    # (2.80)
        (1, 3): l1 * m1 * cos(q2 + q3) / 2,                                               # (2.83)
        (1, 4): -l1 * m1 * sin(q2 + q3) / 2,                                              # (2.84)
        (2, 3): (l3 * m3 * cos(q3) / 2 - l1 * m1 * cos(q1 + q3)                          # (2.86)
                 + l1 * m1 * cos(q2 + q3) / 2 - l1 * m3 * cos(q1 + q3) / 2),
        (2, 4): (l1 * m1 * sin(q1 + q3) - l3 * m3 * sin(q3) / 2                          # (2.87)
                 - l1 * m1 * sin(q2 + q3) / 2 + l1 * m3 * sin(q1 + q3) / 2),
        (3, 3): 2 * m1 + m3,                                                              # (2.88)
        (4, 4): 2 * m1 + m3,                                                              # (2.89)
    })
    return d


def same(a, b):
    return sp.simplify(sp.expand_trig(sp.expand(a - b))) == 0


@pytest.mark.parametrize("ij", list(range(6)))
def test_D_printed(m, ij):
    key, val = list(printed_D(m).items())[ij]
    assert same(m.D[key], val), (key, m.D[key], val)


@pytest.mark.parametrize("ij", list(range(4)))
def test_C_printed(m, ij):
    key, val = list(printed_C(m).items())[ij]
    assert same(m.C[key], val), (key, m.C[key], val)


def test_C_unprinted_diagonal_is_zero(m):
    # the thesis prints C11 and C22 nowhere: they vanish
    assert same(m.C[0, 0], 0) and same(m.C[1, 1], 0)


def test_C_is_not_symmetric(m):
    # errata 2: the thesis calls C symmetric; it is not
    assert not same(m.C[0, 1], m.C[1, 0])


@pytest.mark.parametrize("i", range(3))
def test_G_printed(m, i):
    assert same(m.G[i], printed_G(m)[i])


def test_B_printed(m):                                                                    # (2.49)
    assert m.B == sp.Matrix([[0, 0], [1, 0], [0, 1]])


@pytest.mark.parametrize("ij", list(range(14)))
def test_Di_printed(m, ij):
    key, val = list(printed_Di(m).items())[ij]
    assert same(m.Di[key], val), (key, m.Di[key], val)


def test_Di_unprinted_is_zero_and_symmetric(m):
    assert same(m.Di[3, 4], 0)
    assert m.Di == m.Di.T


def test_Di_is_the_hessian_of_the_extended_kinetic_energy(m):
    """Every entry of Di against the Hessian (in the extended velocities) of the kinetic
    energy written from the CoMs shifted by the stance foot's position [x, y]: the
    CoM velocities by the chain rule in q_I, the thesis's rotation terms J_i dq_i^2 / 2
    (2.3)-(2.6)."""
    x, y = m.qI[-2], m.qI[-1]
    Ek = 0
    for lk, pg, (l, mass, J, c) in zip(m.chain.links, m.pg, m.link_symbols):
        v = (pg + sp.Matrix([x, y])).jacobian(m.qI) * m.dqI
        Ek += mass * (v.T * v)[0, 0] / 2 + J * m.dq[lk.index - 1] ** 2 / 2
    H = sp.hessian(Ek, list(m.dqI))
    for i in range(5):
        for j in range(5):
            assert same(m.Di[i, j], H[i, j]), ((i, j), m.Di[i, j], H[i, j])
    # the translation block is the total mass
    total = sum(s[1] for s in m.link_symbols)
    assert same(m.Di[3, 3], total) and same(m.Di[4, 4], total)


@pytest.mark.parametrize("ij", list(range(4)))
def test_Ci_printed(m, ij):                                                               # (2.90)-(2.93)
    key, val = list(printed_C(m).items())[ij]
    assert same(m.Ci[key], val)


def test_Gi_printed(m):                                                                   # (2.94)
    G = printed_G(m)
    g, m1, m3 = m.params["g"], m.params["m1"], m.params["m3"]
    expected = G + [0, 2 * g * m1 + g * m3]
    for i in range(5):
        assert same(m.Gi[i], expected[i]), i


def test_Bi_printed(m):                                                                   # (2.95)
    assert m.Bi == sp.Matrix([[0, 0], [1, 0], [0, 1], [0, 0], [0, 0]])


def test_relabelling_printed(m):                                                          # (2.73)-(2.74)
    assert m.Q == sp.Matrix([[0, 1, 0], [1, 0, 0], [0, 0, 1]])
    assert m.Pi == sp.zeros(3, 1)


def test_shape_endpoints_printed(m):                                                      # (2.22)
    q1, q2, q3 = m.q
    l1, l3 = m.params["l1"], m.params["l3"]
    p1 = sp.Matrix([l1 * cos(-sp.pi / 2 - q1 - q3), l1 * sin(-sp.pi / 2 - q1 - q3)])
    p2 = sp.Matrix([l1 * sin(q2 + q3), l1 * cos(q2 + q3)]) + p1
    p3 = sp.Matrix([l3 * sin(q3), l3 * cos(q3)]) + p1
    for mine, printed in zip(m.p[1:], (p1, p2, p3)):
        assert sp.simplify(mine - printed) == sp.zeros(2, 1)


def test_literal_lagrange_route_agrees(m):
    """(2.28)-(2.33) done literally give the same D, C, G as derive()."""
    from biped_course.model.lagrange import lagrange_equations
    M = sp.symbols("M2 M3")
    A = M[0] * m.q[1] + M[1] * m.q[2]                                                      # (2.14)
    out = lagrange_equations(m.Ek, m.Ep, m.q, m.dq, A=A, M=M)
    for name in ("D", "C", "G", "B"):
        diff = (out[name] - getattr(m, name)).applyfunc(lambda e: sp.simplify(sp.expand(e)))
        assert diff == sp.zeros(*diff.shape), name
