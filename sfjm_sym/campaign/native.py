"""The campaign kernel's loop in C: CasADi's generated sample function, stepped by a small C driver.

``Function.fold``/``mapaccum`` generate one call site per step (a 20 000-step fold is 5 MB of
machine code that runs out of the instruction cache); the driver below runs the same generated
sample function ``sfjm_campaign_step`` in a ``for`` loop over the steps and the runs instead, with
two state buffers swapped each step.  The arithmetic of a step is CasADi's generated code, so the
result is the fold's, bit for bit (``tests/test_campaign.py`` checks it against the CasADi fold).

The library is built with the system C compiler (:mod:`sfjm_sym.core.jit`'s, ``-O2``: no
floating-point contraction on x86-64) and cached under :func:`sfjm_sym.core.jit.cache_dir` by the
SHA-256 of its source; it is called with ``ctypes`` on contiguous numpy arrays (no copies).
"""

from __future__ import annotations

import ctypes

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.jit import compile_c, generate_c

__all__ = ["NativeFold"]

_DRIVER = r"""
#include <stdlib.h>
#include <string.h>

/* Runs n_runs trajectories of n_steps samples: x0 (n_runs x n_x), noise (n_runs x n_steps x n_noise),
   tab (n_steps x n_tab, shared), c (n_runs x n_c, constant over the steps), xn (n_runs x n_x), all
   C-contiguous.  Returns 0, or -1 (no memory), or 1 + the run whose step failed. */
CASADI_SYMBOL_EXPORT int sfjm_campaign_fold(int n_runs, int n_steps, int n_x, int n_noise, int n_tab, int n_c,
                                            const double* x0, const double* noise, const double* tab,
                                            const double* c, double* xn) {
  casadi_int sz_arg, sz_res, sz_iw, sz_w;
  int r, k, status = 0;
  const casadi_real** arg;
  casadi_real** res;
  casadi_int* iw;
  casadi_real *w, *a, *b, *t;
  if (STEP_WORK(&sz_arg, &sz_res, &sz_iw, &sz_w)) return -1;
  arg = (const casadi_real**)malloc(sizeof(casadi_real*) * (size_t)(sz_arg > 4 ? sz_arg : 4));
  res = (casadi_real**)malloc(sizeof(casadi_real*) * (size_t)(sz_res > 1 ? sz_res : 1));
  iw = (casadi_int*)malloc(sizeof(casadi_int) * (size_t)(sz_iw > 1 ? sz_iw : 1));
  w = (casadi_real*)malloc(sizeof(casadi_real) * (size_t)(sz_w > 1 ? sz_w : 1));
  a = (casadi_real*)malloc(sizeof(casadi_real) * (size_t)n_x);
  b = (casadi_real*)malloc(sizeof(casadi_real) * (size_t)n_x);
  if (!arg || !res || !iw || !w || !a || !b) status = -1;
  for (r = 0; r < n_runs && status == 0; ++r) {
    memcpy(a, x0 + (size_t)r * n_x, sizeof(double) * (size_t)n_x);
    for (k = 0; k < n_steps; ++k) {
      arg[0] = a;
      arg[1] = noise + ((size_t)r * n_steps + k) * n_noise;
      arg[2] = tab + (size_t)k * n_tab;
      arg[3] = c + (size_t)r * n_c;
      res[0] = b;
      if (STEP(arg, res, iw, w, 0)) { status = 1 + r; break; }
      t = a; a = b; b = t;
    }
    memcpy(xn + (size_t)r * n_x, a, sizeof(double) * (size_t)n_x);
  }
  free(arg); free(res); free(iw); free(w); free(a); free(b);
  return status;
}
"""


class NativeFold:
    """``step`` (a CasADi SX function ``(X, noise, tab, c) -> X_next``) folded in C over runs and steps.

    Parameters
    ----------
    step : casadi.Function
        The sample: inputs the state (n_x), the noise sample, the table row and the run's constants;
        output the next state.

    Examples
    --------
    >>> x, e, r, c = cs.SX.sym("x", 2), cs.SX.sym("e", 1), cs.SX.sym("r", 1), cs.SX.sym("c", 1)
    >>> f = NativeFold(cs.Function("sfjm_campaign_step", [x, e, r, c], [cs.vertcat(x[0] + e, x[1] * r + c)]))
    >>> f(np.array([[0.0, 1.0]]), np.ones((1, 3, 1)), np.full((3, 1), 2.0), np.array([[0.5]])).tolist()
    [[3.0, 11.5]]
    """

    def __init__(self, step: cs.Function) -> None:
        self.n_x, self.n_noise, self.n_tab, self.n_c = (step.nnz_in(i) for i in range(4))
        name = step.name()
        code = generate_c(step) + _DRIVER.replace("STEP_WORK", f"{name}_work").replace("STEP(", f"{name}(")
        lib = compile_c(code, f"campaign_{name}")
        self._lib = ctypes.CDLL(str(lib))
        self._f = self._lib.sfjm_campaign_fold
        self._f.restype = ctypes.c_int
        self._f.argtypes = [ctypes.c_int] * 6 + [ctypes.c_void_p] * 5

    def __call__(self, x0: np.ndarray, noise: np.ndarray, tab: np.ndarray, c: np.ndarray) -> np.ndarray:
        """Fold every run: ``x0`` (R, n_x), ``noise`` (R, N, n_noise), ``tab`` (N, n_tab), ``c`` (R, n_c) -> (R, n_x).

        Parameters
        ----------
        x0 : ndarray
            Initial states, one row a run.
        noise : ndarray
            Per-run, per-step noise.
        tab : ndarray
            The table, one row a step (shared by the runs).
        c : ndarray
            Per-run constants.

        Returns
        -------
        ndarray
            The states after the N steps.
        """
        x0 = np.ascontiguousarray(x0, dtype=float)
        noise = np.ascontiguousarray(noise, dtype=float)
        tab = np.ascontiguousarray(tab, dtype=float)
        c = np.ascontiguousarray(c, dtype=float)
        R, N = noise.shape[0], noise.shape[1]
        shapes_ok = x0.shape == (R, self.n_x) and noise.shape[2] == self.n_noise and c.shape == (R, self.n_c)
        if not shapes_ok or tab.shape != (N, self.n_tab):
            raise SfjmError(f"campaign kernel: inconsistent shapes {x0.shape}, {noise.shape}, {tab.shape}, {c.shape}")
        xn = np.empty_like(x0)
        status = self._f(
            R, N, self.n_x, self.n_noise, self.n_tab, self.n_c, *(a.ctypes.data for a in (x0, noise, tab, c, xn))
        )
        if status != 0:
            raise SfjmError(f"campaign kernel: the C loop failed (status {status})")
        return xn
