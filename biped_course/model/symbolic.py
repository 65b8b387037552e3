"""derive(): the symbolic model of the biped, cached in memory and on disk.

This is the thesis's ModelGenerator2 (chapter 3.2): one call derives the swing
model (2.27)-(2.49) and the extended impact model (2.51)-(2.95); ``numeric(params)``
turns it into compiled functions; ``generate(folder)`` writes them as standalone
modules, and ``latex()`` exports the matrices.
"""
from __future__ import annotations

import pickle
import time
from pathlib import Path

import sympy as sp

from . import cache, codegen
from .impact import extended_model
from .checks import check_convention, check_dof
from .lagrange import joint_neighbours, kinetic_energy_direct, swing_model

_MEMORY = {}
model_key = cache.model_key


class SymbolicModel:
    """The symbolic model.  Attributes use the thesis's names:

    q, dq          joint coordinates and velocities (sympy column matrices)
    params         dict name -> Symbol (l_i, m_i, J_i, c_i, g)
    D, C, G, B     the swing model (2.27); h = C dq + G
    Ek, Ep         kinetic and potential energy (2.3)-(2.6)
    p              endpoints p_0..p_n (2.22)-(2.24) as 2x1 matrices; pg the link CoMs
    qI, dqI        extended coordinates [q; x; y] (2.51)
    Di, Ci, Gi, Bi the extended model (2.76)-(2.95); J_end the swing-foot Jacobian (2.61)
    Q, Pi          the relabelling q+ = Q q + Pi (2.71)-(2.74)
    S              joint-rate matrix: the relative joint rates qd_j = S qd (hips, knees)
    R, Bd, dR      with ``losses``: the Rayleigh dissipation R = 1/2 qd_j' diag(b) qd_j,
                   the damping matrix Bd = S' diag(b) S and dR/dqd = Bd qd; the swing
                   model is then D qdd + C qd + G + dR/dqd = B u

    Use :func:`derive`, which caches the model, rather than the constructor.

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Coordinate system.
    convention : {"physical", "thesis"}
        Model convention.
    losses : bool, optional
        Add joint damping (parameters b1.., one per joint).
    """

    def __init__(self, dof, coords, convention, losses=False):
        self.dof, self.coords, self.convention = dof, coords, convention
        self.losses = bool(losses)
        t0 = time.perf_counter()
        sw = swing_model(dof, coords, convention, losses=self.losses)
        ex = extended_model(sw)
        self.chain = sw["chain"]
        self.q, self.dq, self.params = sw["q"], sw["dq"], sw["params"]
        self.D, self.C, self.G, self.B = sw["D"], sw["C"], sw["G"], sw["B"]
        self.Ep = sw["Ep"]
        self.S = sw["S"]
        self.R = sw.get("R", sp.S.Zero)
        self.Bd = sw.get("Bd", sp.zeros(dof, dof))
        self.dR = sw.get("dR", sp.zeros(dof, 1))
        self.structure = sw["structure"]
        self._h_fast, self._D_fast = sw["h_fast"], sw["D_fast"]
        self.link_symbols = sw["link_symbols"]     # (l, m, J, c) per link
        self.Ek = kinetic_energy_direct(self.chain, sw["pg"], sw["link_symbols"],
                                        convention, self.q, self.dq)
        self.p, self.pg = sw["p"], sw["pg"]
        for k in ("qI", "dqI", "Di", "Ci", "Gi", "Bi", "J_end", "p_end", "Q", "Pi"):
            setattr(self, k, ex[k])
        self.derive_seconds = time.perf_counter() - t0

    # -- convenience -------------------------------------------------------
    @property
    def key(self):
        return model_key(self.dof, self.coords, self.convention, self.losses)

    @property
    def h(self):
        """h(q, qd) = C qd + G (+ dR/dqd with losses), the right-hand side terms of (2.50)."""
        h = self.C * self.dq + self.G
        return h + self.dR if self.losses else h

    @property
    def damping_names(self):
        """Names of the damping coefficients, b1.. in the order of the joints (none
        without losses)."""
        return [k for k in self.params if k.startswith("b")] if self.losses else []

    @property
    def n_inputs(self):
        return self.B.shape[1]

    @property
    def param_names(self):
        return list(self.params)

    @property
    def link_names(self):
        return [lk.name for lk in self.chain.links]

    @property
    def point_names(self):
        return list(self.chain.point_names)

    @property
    def cog(self):
        """Centre of gravity (3.3): sum m_i p_gi / sum m_i."""
        ms = [s[1] for s in self.link_symbols]
        return sum((m * pg for m, pg in zip(ms, self.pg)), sp.zeros(2, 1)) / sum(ms)

    def subs_params(self, expr, values):
        """Substitute numeric parameter values.

        Parameters
        ----------
        expr : sympy.Expr or sympy.Matrix
            Expression in the model's parameter symbols.
        values : dict
            Parameter name -> number; names the model does not have are ignored.

        Returns
        -------
        sympy.Expr or sympy.Matrix
            ``expr`` with the values substituted.
        """
        return expr.subs({self.params[k]: v for k, v in values.items() if k in self.params})

    def __repr__(self):
        return (f"<SymbolicModel dof={self.dof} coords={self.coords!r} "
                f"convention={self.convention!r}{' losses' if self.losses else ''} "
                f"params={self.param_names}>")

    # -- code generation ---------------------------------------------------
    def _meta(self):
        return dict(dof=self.dof, coords=self.coords, convention=self.convention,
                    param_names=tuple(self.param_names))

    def part_sources(self, cse=True):
        """Source code of the generated modules, one per part (3.2).

        Parameters
        ----------
        cse : bool, optional
            Eliminate common subexpressions.

        Returns
        -------
        dict
            Part ("dynamics", "kinematics", "impact") -> module source.
        """
        q, dq = list(self.q), list(self.dq)
        P = list(self.params.values())
        aq, adq, ap = ("q", q), ("dq", dq), ("p", P)
        mo = codegen.matrix_output
        fs = codegen.function_source
        meta = self._meta()
        n = self.dof
        vel = [pg.jacobian(self.q) * self.dq for pg in self.pg]
        omega = [sum((sp.diff(lk.psi, qi) * dqi for qi, dqi in zip(q, dq)), sp.S.Zero)
                 for lk in self.chain.links]
        pos = sp.Matrix([[pi[0], pi[1]] for pi in self.p])
        com = sp.Matrix([[pg[0], pg[1]] for pg in self.pg])
        cvel = sp.Matrix([[v[0], v[1]] for v in vel])
        masses = [sym[1] for sym in self.link_symbols]
        inertias = [sym[2] for sym in self.link_symbols]
        dyn = [
            fs("D", [aq, ap], [mo(self._D_fast)],
               "Mass matrix D(q) (2.30), (2.36)-(2.41), as A' M(psi) A + D0.", cse),
            fs("C", [aq, adq, ap], [mo(self.C)], "Coriolis matrix C(q, dq) (2.33).", cse),
            fs("G", [aq, ap], [mo(self.G)], "Gravity vector G(q) (2.31).", cse),
            fs("h", [aq, adq, ap], [mo(self._h_fast)],
               "h(q, dq) = C dq + G + dR/ddq (the damping Bd dq, with losses), C dq + G "
               "in the form A' f of lagrange.planar_structure." if self.losses else
               "h(q, dq) = C dq + G, in the form A' f of lagrange.planar_structure.", cse,
               addend=list(self.dR) if self.losses else None),
            fs("B", [ap], [mo(self.B)], "Input matrix B (2.32).", cse),
            fs("energy", [aq, adq, ap], [((), [self.Ek]), ((), [self.Ep])],
               "(Ek, Ep) (2.3)-(2.6).", cse),
            fs("masses", [ap], [((n,), masses)], "Link masses.", cse),
            fs("inertias", [ap], [((n,), inertias)], "Link moments of inertia J_i.", cse),
            self._structure_source(cse),
        ]
        if self.losses:
            dyn += [
                fs("R", [adq, ap], [((), [self.R])],
                   "Rayleigh dissipation R = 1/2 dq_j' diag(b) dq_j, dq_j = S dq [W/2].", cse),
                fs("damping_matrix", [ap], [mo(self.Bd)],
                   "Damping matrix Bd = S' diag(b) S: dR/ddq = Bd dq.", cse),
            ]
        joints = [f"{self.link_names[i - 1]} vs {self.link_names[nb - 1]}"
                  for i, nb in joint_neighbours(self.chain)]
        kin = [
            fs("positions", [aq, ap], [mo(pos)], "Endpoints p_0..p_n, one row each (2.22)-(2.24).", cse),
            fs("com", [aq, ap], [mo(com)], "Link centres of mass, one row each.", cse),
            fs("cog", [aq, ap], [mo(self.cog)], "Centre of gravity (3.3).", cse),
            fs("com_velocity", [aq, adq, ap], [mo(cvel)], "Link CoM velocities.", cse),
            fs("omega", [aq, adq], [((n,), omega)],
               "Absolute angular velocity of each link, clockwise positive.", cse),
        ]
        imp = [
            fs("Di", [aq, ap], [mo(self.Di)], "Extended mass matrix D_I (2.76)-(2.89).", cse),
            fs("J_end", [aq, ap], [mo(self.J_end[:, :])],
               "Swing-foot Jacobian d p_end / d q_I (2.61).", cse),
        ]
        kin_meta = (f"POINT_NAMES = {self.point_names!r}\nLINK_NAMES = {self.link_names!r}\n"
                    f"HIP = {self.chain.hip}\nSWING_FOOT = {self.chain.swing_foot}\n")
        Q = [[float(v) for v in row] for row in self.Q.tolist()]
        Pi = [float(v) for v in self.Pi]
        return {
            "dynamics": codegen.module_source(
                "Swing-phase dynamics D qdd + C qd + G + dR/dqd = B u (2.27), with joint "
                "damping." if self.losses else
                "Swing-phase dynamics D qdd + C qd + G = B u (2.27).", meta, dyn,
                {**self._structure_constants(),
                 "JOINT_RATES": [[float(v) for v in row] for row in self.S.tolist()]},
                what="derive()") + f"\nN_INPUTS = {self.n_inputs}\n"
                + f"LOSSES = {self.losses}\nDAMPING_NAMES = {self.damping_names!r}\n"
                + f"JOINT_NAMES = {joints!r}\n",
            "kinematics": codegen.module_source(
                "Forward kinematics (2.21)-(2.24) and centre of gravity (3.3).", meta, kin,
                what="derive()") + "\n" + kin_meta,
            "impact": codegen.module_source(
                "Impact model (2.51)-(2.74).", meta, imp, {"Q": Q, "PI": Pi},
                what="derive()"),
        }

    def _structure_constants(self):
        st = self.structure
        return {"PSI_A": [[float(v) for v in row] for row in st["A"].tolist()],
                "PSI_B": [float(v) for v in st["b"]]}

    def _structure_source(self, cse=True):
        """``structure(p)``: the parameter-dependent arrays of the planar structure
        (:func:`lagrange.planar_structure`) that the one compiled kernel of every model
        evaluates D, h and the positions from: mu, D0, g gamma and Lambda (p_i =
        sum_j Lambda_ij u(psi_j))."""
        from .kinematics import point_terms
        st = self.structure
        n = self.dof
        psis = [lk.psi for lk in self.chain.links]
        pts = point_terms(self.chain, [s[0] for s in self.link_symbols])
        lam = sp.zeros(len(pts), n)
        for i, terms in enumerate(pts):
            for c, psi in terms:
                lam[i, psis.index(psi)] += c
        g = self.params["g"]
        return codegen.function_source(
            "structure", [("p", list(self.params.values()))],
            [codegen.matrix_output(st["mu"]), codegen.matrix_output(st["D0"]),
             ((n,), list(g * st["gamma"])), codegen.matrix_output(lam),
             codegen.matrix_output(st["kappa"])],
            "(mu, D0, g gamma, Lambda, kappa) of the planar structure, for the compiled "
            "kernel and for positions of many samples at once.",
            cse)

    def outputs_source(self, outputs, cse=True):
        """Source of a standalone ``outputs.py`` (the thesis's y and lin modules).

        The module holds y(q), H(q) = dy/dq, curvature(q, dq) = (dH/dt) dq, and
        lie(q, dq, D, h, B) giving (y, dy, L_g L_f h, L_f^2 h) from D, h and B
        evaluated by dynamics.py.

        Parameters
        ----------
        outputs : OutputFamily
            The outputs to write.
        cse : bool, optional
            Eliminate common subexpressions.

        Returns
        -------
        str
            The module's source.
        """
        q, dq = list(self.q), list(self.dq)
        y = outputs.symbolic(self.q)
        H = y.jacobian(self.q)
        curv = (H * self.dq).jacobian(self.q) * self.dq
        mo, fs = codegen.matrix_output, codegen.function_source
        fns = [fs("y", [("q", q)], [mo(y)], "Outputs y = H0 q - h_d(theta) (2.113), (2.116).", cse),
               fs("H", [("q", q)], [mo(H)], "dy/dq.", cse),
               fs("curvature", [("q", q), ("dq", dq)], [mo(curv)], "(dH/dt) dq.", cse)]
        lie = ('def lie(q, dq, D, h, B):\n'
               '    """(y, dy, L_g L_f h, L_f^2 h) (2.100)-(2.105), by one linear solve."""\n'
               '    X = np.linalg.solve(D, np.column_stack([B, h]))\n'
               '    Hq = H(q)\n'
               '    return (y(q), Hq @ np.asarray(dq, float), Hq @ X[:, :-1],\n'
               '            curvature(q, dq) - Hq @ X[:, -1])\n')
        return codegen.module_source("Outputs and their Lie derivatives (2.98)-(2.107).",
                                     self._meta(), fns + [lie], what="derive()") + \
            f"\nOUTPUT_NAMES = {list(outputs.names)!r}\n"

    def generate(self, folder, cse=True, prefix="", outputs=None):
        """Write the model as standalone modules, like the thesis's m-files (3.2).

        Parameters
        ----------
        folder : path
            Where to write; created if missing.
        cse : bool
            Eliminate common subexpressions (``False`` writes every expression in full).
        prefix : str
            Prepended to every file name.
        outputs : OutputFamily, optional
            Outputs to write as ``outputs.py`` (y, H, curvature and the Lie
            derivatives), e.g. ``ThesisOutputs.default(dof)`` for (2.113)/(2.116).

        Returns
        -------
        list of Path
            ``dynamics.py``, ``kinematics.py``, ``impact.py``, ``outputs.py`` (when
            ``outputs`` is given) and ``model.tex`` (the matrices in LaTeX).

        Raises
        ------
        OSError
            Naming the path: before anything is written when the disk has no room for
            it all; when a write fails, after removing the files this call created.
        """
        folder = Path(folder)
        sources = {f"{prefix}{part}.py": src for part, src in self.part_sources(cse=cse).items()}
        if outputs is not None:
            sources[f"{prefix}outputs.py"] = self.outputs_source(outputs, cse=cse)
        sources[f"{prefix}model.tex"] = self.latex_document()
        cache.check_free_space(folder, sum(len(s.encode()) for s in sources.values()))
        written, created = [], []
        try:
            for name, src in sources.items():
                path = folder / name
                if not path.exists():
                    created.append(path)
                cache.write_atomic(path, src)
                written.append(path)
        except OSError:
            for path in created:                 # ours: a half-written model is no model
                path.unlink(missing_ok=True)
            raise
        return written

    # -- LaTeX ---------------------------------------------------------------
    def latex(self):
        """Export the model's matrices as LaTeX.

        Returns
        -------
        dict
            Name -> LaTeX of D, C, G, B, Di, Ci, Gi, Bi, Q, Pi; with losses also S
            (joint rates), R (the dissipation) and Bd (the damping matrix).
        """
        names = ("D", "C", "G", "B", "Di", "Ci", "Gi", "Bi", "Q", "Pi")
        if self.losses:
            names += ("S", "R", "Bd")
        return {k: sp.latex(getattr(self, k)) for k in names}

    def latex_document(self):
        """The model's matrices as a LaTeX snippet, one display equation each.

        Returns
        -------
        str
            A comment line naming the model, then one ``\\[ name = ... \\]`` line
            per matrix of :meth:`latex`.
        """
        body = [f"% biped_course model dof={self.dof} coords={self.coords} "
                f"convention={self.convention}" + (" losses" if self.losses else "")]
        for k, v in self.latex().items():
            body.append(f"\\[ {k} = {v} \\]")
        return "\n".join(body) + "\n"

    # -- numeric -------------------------------------------------------------
    def numeric(self, params=None):
        """Compile the model with a parameter set.

        Parameters are arguments of the generated code, so changing them never
        re-derives.

        Parameters
        ----------
        params : dict, optional
            Parameter set; missing c_i default to l_i/2; None takes the preset of this
            dof and convention.

        Returns
        -------
        NumericModel
            The compiled model.

        Raises
        ------
        ModelError
            For a bad parameter set.
        """
        from .numeric import PARTS, NumericModel
        return NumericModel(cache.cached_modules(self.key, PARTS, self.part_sources), params)


def derive(dof, convention="physical", coords="shape", losses=False):
    """Derive the symbolic model, cached in memory and on disk.

    The cache is kept per dof, coords, convention and losses.  With ``losses`` the
    model has joint damping: a Rayleigh dissipation R = 1/2 qd_j' diag(b) qd_j over
    the relative joint rates qd_j = S qd of the hips and knees (the stance foot's
    contact is a free pivot, undamped), and the swing model
    D qdd + C qd + G + S' diag(b) S qd = B u.  The coefficients b1.. [N m s/rad]
    are parameters (default 0), numbered like the joints (``JOINT_NAMES`` of the
    generated dynamics; in the physical convention the columns of B).  It is a model
    of its own (cache key ``..._losses``): the lossless model is untouched, and
    b = 0 reproduces it bit for bit.

    Parameters
    ----------
    dof : int
        Number of links.
    convention : {"physical", "thesis"}
        The rigid-body model, or the one that reproduces the thesis's printed
        matrices.
    coords : {"shape", "relative"}
        Shape coordinates (2.22)-(2.24) or the DH relative chain (2.15)-(2.21).
    losses : bool, optional
        Add the joint damping.

    Returns
    -------
    SymbolicModel
        The model (shared: do not modify it).

    Raises
    ------
    ModelError
        For an unsupported dof, coords or convention.
    """
    check_convention(convention)
    dof = check_dof(dof, coords)
    losses = bool(losses)
    key = model_key(dof, coords, convention, losses)
    if key in _MEMORY:
        return _MEMORY[key]
    path = cache.cache_dir(key) / "symbolic.pkl"
    model = None
    raw = cache.read_verified(path)
    if raw is not None:
        try:
            model = pickle.loads(raw)
        except Exception:       # noqa: BLE001  (an entry of other code: derive again)
            model = None
    if model is None:
        if path.exists():
            cache.stale(path, "content changed or unreadable")
        model = SymbolicModel(dof, coords, convention, losses)
        try:
            cache.write_verified(path, pickle.dumps(model))
        except OSError:
            pass                # a full or read-only disk: the model still works in memory
    _MEMORY[key] = model
    return model
