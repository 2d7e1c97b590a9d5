"""Solving the MPC washout's dense QP every frame (issue 21: the per-frame cost).

The QP of :class:`~cueing.washout.mpc_solver.RTIProblem` is

    min 1/2 x^T H x + g^T x   s.t.  lba <= A x <= uba,  lbx <= x <= ubx,

``x = [U, s]`` (``nu`` inputs, ``ns`` slacks), ``H = blockdiag(H_u, I)``: the slacks carry
``s^2`` and no cross term.  Two ways to hand it to a CasADi ``conic`` on zero-copy buffers:

- :class:`DirectQP` passes ``H`` and ``A`` as they are (qpOASES, OSQP, and the reference
  the tests compare against).
- :class:`LDPQP` (daqp, the default) does the change of variable ``z_u = R x_u``
  (``H_u = R^T R``, the Cholesky factor) itself, with LAPACK: the QP in ``z`` has the
  identity Hessian, gradient ``[R^-T g_u, g_s]``, rows ``[A_u R^-1, A_s]`` and the input box
  as the rows ``R^-1`` (``z_s = s`` keeps its simple bound).  This is the least-distance
  problem daqp forms internally anyway (it factors ``H`` and multiplies every row by
  ``R^-1`` in scalar C loops, two thirds of its time on this QP); on an identity Hessian it
  skips both.  The solution is the same to the solver's tolerance (``x_u = R^-1 z_u``).

Rows that are never active in practice (``optional``: the actuator rate and acceleration
rows through the leg Jacobian) are left out of the first solve; the answer is then checked
against them (to daqp's primal tolerance, :data:`ROW_TOL`).  A relaxation whose optimum
meets the rows it left out is the optimum of the whole QP (the QP is strictly convex), so
the result is exact; when a left-out row is violated the QP is solved again with every row,
warm-started from the first answer (counted in :attr:`LDPQP.full_solves`).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg.lapack as lapack

__all__ = ["ConicBuffers", "DirectQP", "LDPQP", "ROW_TOL", "small_matmul", "solver_options"]

ROW_TOL = 1e-6
"""Violation of a left-out row that is still accepted (daqp's default ``primal_tol``)."""


_ONE_THREAD = 262144
"""OpenBLAS runs a product ``m n k`` below this on one thread (``GEMM_MULTITHREAD_THRESHOLD``
4 x 65536): the QP's products (72 x 72 x m) are above it, and on a loaded 2-core machine a
second BLAS thread that is not scheduled makes the caller wait (measured: 360 x 78 x 78 in
3 ms threaded against 0.35 ms on one thread, load average 9)."""


def solver_options(name: str) -> dict:
    """CasADi ``conic`` options of a QP solver: quiet, no exception on failure."""
    if name == "qpoases":
        return {"printLevel": "none", "sparse": False, "hessian_type": "posdef",
                "error_on_fail": False}
    if name == "osqp":
        return {"osqp": {"verbose": False, "eps_abs": 1e-6, "eps_rel": 1e-6,
                         "max_iter": 4000, "polish": True},
                "warm_start_primal": True, "warm_start_dual": True, "error_on_fail": False}
    if name == "daqp":
        return {"error_on_fail": False}
    raise ValueError(f"solver: expected one of qpoases, daqp, osqp, found {name!r}")


def small_matmul(A, B):
    """``A @ B`` (m, k) x (k, n) in blocks of rows that each stay on one BLAS thread."""
    m, k = A.shape
    n = B.shape[1]
    step = max(1, (_ONE_THREAD - 1) // (k * n))
    if m <= step:
        return A @ B
    out = np.empty((m, n))
    for i in range(0, m, step):
        np.matmul(A[i:i + step], B, out=out[i:i + step])
    return out


class ConicBuffers:
    """A CasADi ``conic`` of dense size (nv variables, nc rows) evaluated on numpy buffers.

    Passing numpy arrays to a CasADi call converts them element by element (~2 ms for this
    QP's dense ``A``); ``Function.buffer()`` reads and writes numpy memory in place.
    ``inp``/``out`` map the conic's input and output names to flat arrays; ``H`` (nv, nv)
    and ``A`` (nc, nv) are column-major views of the ``h`` and ``a`` inputs.
    """

    def __init__(self, solver: str, nv: int, nc: int, options: dict):
        import casadi as ca

        qp = {"h": ca.Sparsity.dense(nv, nv), "a": ca.Sparsity.dense(nc, nv)}
        self.f = ca.conic("mpc_qp", solver, qp, options)
        self._buf, self._eval = self.f.buffer()
        self.inp = {k: np.zeros(self.f.nnz_in(k)) for k in self.f.name_in()}
        self.out = {k: np.zeros(self.f.nnz_out(k)) for k in self.f.name_out()}
        for i, k in enumerate(self.f.name_in()):
            self._buf.set_arg(i, memoryview(self.inp[k]))
        for i, k in enumerate(self.f.name_out()):
            self._buf.set_res(i, memoryview(self.out[k]))
        self.H = self.inp["h"].reshape((nv, nv), order="F")
        self.A = self.inp["a"].reshape((nc, nv), order="F")
        self.nv, self.nc = nv, nc

    def __call__(self):
        """Solve; returns (success, status text)."""
        self._eval()
        stats = self._buf.stats()
        if stats.get("success", False):
            return True, ""
        return False, f"status {stats.get('return_status', '?')}"


class DirectQP:
    """The QP handed to the conic as it is, duals kept for the warm start."""

    def __init__(self, solver: str, nv: int, nc: int, options: dict):
        self.c = ConicBuffers(solver, nv, nc, options)
        self.lam_a, self.lam_x = np.zeros(nc), np.zeros(nv)
        self.full_solves = 0

    def prepare(self, H, A):
        """Hand over the QP's matrices (the preparation phase)."""
        np.copyto(self.c.H, H)
        np.copyto(self.c.A, A)

    def solve_prepared(self, g, lba, uba, lbx, ubx, x0=None):
        """Solve with the matrices of the last :meth:`prepare` (x0: the primal warm start,
        with the kept multipliers; None for a cold start); returns (x, ok, status)."""
        c = self.c
        inp = c.inp
        inp["g"][:], inp["lba"][:], inp["uba"][:] = g, lba, uba
        inp["lbx"][:], inp["ubx"][:] = lbx, ubx
        if x0 is None:
            inp["x0"][:] = inp["lam_a0"][:] = inp["lam_x0"][:] = 0.0
        else:
            inp["x0"][:] = x0
            inp["lam_a0"][:], inp["lam_x0"][:] = self.lam_a, self.lam_x
        ok, status = c()
        return c.out["x"].copy(), ok, status

    def solve(self, H, g, A, lba, uba, lbx, ubx, x0=None):
        """Solve (x0: the primal warm start, None for a cold start); returns (x, ok, status)."""
        self.prepare(H, A)
        return self.solve_prepared(g, lba, uba, lbx, ubx, x0)

    def keep_duals(self):
        """Keep the last solve's multipliers for the next warm start."""
        self.lam_a[:], self.lam_x[:] = self.c.out["lam_a"], self.c.out["lam_x"]

    def reset_duals(self):
        self.lam_a[:] = 0.0
        self.lam_x[:] = 0.0


class LDPQP:
    """The QP as a least-distance problem (identity Hessian) for daqp, see the module.

    The rows are those of ``A`` (``nc``) followed by the input box ``lbx_u <= x_u <= ubx_u``
    (``nu``; in ``z`` the rows ``R^-1``): ``nc + nu`` rows in all.

    Parameters
    ----------
    nu, ns : int
        Inputs and slacks (``H`` is ``blockdiag(H_u, I_ns)``).
    nc : int
        Rows of ``A``.
    optional : array of int
        Rows (of the ``nc + nu``) left out of the first solve and checked at its answer.
    options : dict
        The conic's options.

    Attributes
    ----------
    full_solves : int
        Solves with every row: a left-out row was violated (``resolves``, the first solve
        counted too) or bound in the frame before.
    """

    def __init__(self, nu: int, ns: int, nc: int, optional, options: dict):
        self.nu, self.ns, self.nc = nu, ns, nc
        m = nc + nu
        self.optional = np.unique(np.asarray(optional, int))
        self.kept = np.setdiff1d(np.arange(m), self.optional)
        self.every = np.arange(m)
        nv = nu + ns
        self.conics = [ConicBuffers("daqp", nv, rows.size, options)
                       for rows in (self.kept, self.every)]
        for c in self.conics:
            c.H[...] = np.eye(nv)
            c.inp["lbx"][:] = np.concatenate([np.full(nu, -np.inf), np.zeros(ns)])
            c.inp["ubx"][:] = np.inf
        self.lam_rows, self.lam_s = np.zeros(m), np.zeros(ns)
        self.full_solves = self.resolves = 0
        self._last = None

    def prepare(self, H, A):
        """Factor ``H_u = R^T R`` (``R^-1 = L^-T``, LAPACK) and write the rows of the first
        solve in ``z`` (``A_u R^-1``) into its conic (the preparation phase); the rows
        with every row are written only when that solve is needed."""
        L = np.linalg.cholesky(H[:self.nu, :self.nu])
        Linv, info = lapack.dtrtri(L, lower=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"dtrtri: info {info}")
        self._Linv, self._Rinv, self._A = Linv, Linv.T, A
        self._rows_of(self.conics[0], self.kept)
        self._every_written = False

    def _rows_of(self, c, rows):
        """Write the rows ``rows`` of ``[A; box]`` in ``z`` into the conic ``c``."""
        nu, nc, Rinv = self.nu, self.nc, self._Rinv
        k = int(np.searchsorted(rows, nc))                # rows of A, then box rows
        Ar = self._A[rows[:k]]
        c.A[:k, :nu] = small_matmul(Ar[:, :nu], Rinv)
        c.A[:k, nu:] = Ar[:, nu:]
        c.A[k:, :nu] = Rinv[rows[k:] - nc]
        c.A[k:, nu:] = 0.0

    def _solve_rows(self, c, rows, gz, bounds, warm):
        """Solve on the conic ``c`` (its rows written) with the rows ``rows``; returns
        (x, ok, status)."""
        nu, inp = self.nu, c.inp
        inp["g"][:] = gz
        inp["lba"][:], inp["uba"][:] = bounds[0][rows], bounds[1][rows]
        inp["lbx"][nu:], inp["ubx"][nu:] = bounds[2], bounds[3]
        if warm:
            inp["lam_a0"][:], inp["lam_x0"][nu:] = self.lam_rows[rows], self.lam_s
            inp["lam_x0"][:nu] = 0.0
        else:
            inp["lam_a0"][:] = inp["lam_x0"][:] = 0.0
        ok, status = c()
        z = c.out["x"]
        self._last = (c, rows)
        return np.concatenate([self._Rinv @ z[:nu], z[nu:]]), ok, status

    def solve_prepared(self, g, lba, uba, lbx, ubx, x0=None):
        """Solve with the last :meth:`prepare`'s matrices (``x0`` None: cold start, else
        warm from the kept duals; its value is not used, daqp starts from the duals);
        returns (x, ok, status).

        The rows left out are posed too when one of them bound in the last solve kept."""
        nu, warm, A = self.nu, x0 is not None, self._A
        gz = np.concatenate([self._Linv @ g[:nu], g[nu:]])
        bounds = (np.concatenate([lba, lbx[:nu]]), np.concatenate([uba, ubx[:nu]]),
                  lbx[nu:], ubx[nu:])
        every = warm and bool(np.any(self.lam_rows[self.optional]))
        if not every:
            x, ok, status = self._solve_rows(self.conics[0], self.kept, gz, bounds, warm)
            if not ok or self._meets(x, A, bounds):
                return x, ok, status
            self.resolves += 1                          # a left-out row binds: every row
            self.keep_duals()
        self.full_solves += 1
        if not self._every_written:
            self._rows_of(self.conics[1], self.every)
            self._every_written = True
        return self._solve_rows(self.conics[1], self.every, gz, bounds, True)

    def solve(self, H, g, A, lba, uba, lbx, ubx, x0=None):
        """:meth:`prepare` then :meth:`solve_prepared`; returns (x, ok, status)."""
        self.prepare(H, A)
        return self.solve_prepared(g, lba, uba, lbx, ubx, x0)

    def _meets(self, x, A, bounds):
        """The left-out rows hold at ``x`` (to :data:`ROW_TOL`)."""
        opt, nc = self.optional, self.nc
        k = int(np.searchsorted(opt, nc))
        r = np.concatenate([(A @ x)[opt[:k]], x[opt[k:] - nc]])   # no copy of A's rows
        return bool(np.all(r >= bounds[0][opt] - ROW_TOL) and np.all(r <= bounds[1][opt] + ROW_TOL))

    def keep_duals(self):
        """Keep the last solve's multipliers (rows left out: zero) for the next warm start."""
        c, rows = self._last
        self.lam_rows[:] = 0.0
        self.lam_rows[rows] = c.out["lam_a"]
        self.lam_s[:] = c.out["lam_x"][self.nu:]

    def reset_duals(self):
        self.lam_rows[:] = 0.0
        self.lam_s[:] = 0.0
