"""The campaign kernel's loop in C: CasADi's generated sample function, stepped by a small C driver.

``Function.fold``/``mapaccum`` generate one call site per step (a 20 000-step fold is 5 MB of
machine code that runs out of the instruction cache); the driver below runs the same generated
sample function ``sfjm_campaign_step`` in a ``for`` loop over the steps and the runs instead, with
two state buffers swapped each step.

**Two runs at once.** On x86-64 (SSE2) the driver steps the runs in pairs: the statements of
CasADi's generated sample (``aNN=(aXX*aYY);``, ``aNN=sin(aXX);``, ...) are rewritten one to one
(:func:`lanes_source`) into the same statements on a pair of doubles, one run a lane, so that one
``mulpd`` does the multiplication of both runs.  Each lane's arithmetic is the scalar IEEE
operation (packed SSE2 add, sub, mul, div and compares round per element exactly as their scalar
forms; no contraction into FMA), comparisons and ``if_else`` become bit masks with the values of
C's ``(a<b)`` and ``(c?x:0)``, ``fmax``/``fmin`` are x86-64 glibc's (``maxsd``/``minsd``: the
second operand when equal, the other operand when one is NaN) and the transcendental functions
(``sin``, ``tanh``, ``floor``, ...) are the same libm calls, one a lane.  So the result is the
fold's, bit for bit (``tests/test_campaign.py`` checks it against the CasADi fold).  A statement
the rewriting does not know (another CasADi version, another operation) leaves the scalar driver
over CasADi's function, as without SSE2.

The library is built with the system C compiler (:data:`FLAGS`: ``-O2``, no floating-point
contraction, no ``-ffast-math``) and cached under :func:`sfjm_sym.core.jit.cache_dir` by the
SHA-256 of its source; it is called with ``ctypes`` (which releases the GIL) on contiguous numpy
arrays (no copies).
"""

from __future__ import annotations

import ctypes
import re
from collections.abc import Callable

import casadi as cs
import numpy as np

from sfjm_sym.core.errors import SfjmError
from sfjm_sym.core.jit import compile_c, generate_c

__all__ = ["FLAGS", "NativeFold", "lanes_source"]

#: compiler flags: IEEE semantics kept (no -ffast-math, no FMA contraction); errno and traps of the
#: libm calls are not observed, and the helpers of the generated code may be inlined under -fPIC
FLAGS = ("-O2", "-ffp-contract=off", "-fno-math-errno", "-fno-trapping-math", "-fno-semantic-interposition")

_SCALAR_DRIVER = r"""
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

_PAIR_HEAD = r"""
#include <stddef.h>
#include <emmintrin.h>
/* The sample on two runs at once, one SSE2 lane a run (sfjm_sym.campaign.native.lanes_source). */
typedef __m128d sfjm_v;
#define SFJM_Z _mm_setzero_pd()
#define SFJM_BC(x) _mm_set1_pd(x)
#define SFJM_B(m) _mm_and_pd(m, _mm_set1_pd(1.0))                          /* mask -> 1.0 / 0.0 */
#define SFJM_SEL(m, x, y) _mm_or_pd(_mm_and_pd(m, x), _mm_andnot_pd(m, y)) /* m ? x : y */
#define SFJM_MAP1(f, x) _mm_set_pd(f(((double*)&(x))[1]), f(((double*)&(x))[0]))
"""

_PAIR_DRIVER = r"""
/* As the scalar driver (same arguments, same result); the runs in pairs, an odd last run alone in
   its pair (the other lane repeats it and is dropped). */
CASADI_SYMBOL_EXPORT int sfjm_campaign_fold(int n_runs, int n_steps, int n_x, int n_noise, int n_tab, int n_c,
                                            const double* x0, const double* noise, const double* tab,
                                            const double* c, double* xn) {
  double sa[2 * N_X], sb[2 * N_X], cc[2 * N_C], nz[2 * N_NOISE], *p, *q, *t, *o;
  const double *n0, *n1;
  int g, l, j, k, run[2];
  if (n_x != N_X || n_noise != N_NOISE || n_c != N_C || n_tab != N_TAB) return -2;
  for (g = 0; g < n_runs; g += 2) {
    run[0] = g;
    run[1] = g + 1 < n_runs ? g + 1 : g;
    p = sa; q = sb;
    for (l = 0; l < 2; ++l) {
      for (j = 0; j < N_X; ++j) p[2 * j + l] = x0[(size_t)run[l] * N_X + j];
      for (j = 0; j < N_C; ++j) cc[2 * j + l] = c[(size_t)run[l] * N_C + j];
    }
    n0 = noise + (size_t)run[0] * n_steps * N_NOISE;
    n1 = noise + (size_t)run[1] * n_steps * N_NOISE;
    for (k = 0; k < n_steps; ++k) {
      for (j = 0; j < N_NOISE; ++j) { nz[2 * j] = n0[(size_t)k * N_NOISE + j]; nz[2 * j + 1] = n1[(size_t)k * N_NOISE + j]; }
      sfjm_pair((const sfjm_v*)p, (const sfjm_v*)nz, tab + (size_t)k * N_TAB, (const sfjm_v*)cc, (sfjm_v*)q);
      t = p; p = q; q = t;
    }
    for (l = 0; l < 2 && g + l < n_runs; ++l) {
      o = xn + (size_t)(g + l) * N_X;
      for (j = 0; j < N_X; ++j) o[j] = p[2 * j + l];
    }
  }
  return 0;
}
"""

_V = r"(a\d+)"
_NUM = r"(-?(?:\d+\.\d*|\d*\.\d+)(?:e[-+]?\d+)?|-?\d+)"
_MASK = {"<": "_mm_cmplt_pd({0},{1})", "<=": "_mm_cmple_pd({0},{1})", "==": "_mm_cmpeq_pd({0},{1})"}
_MASK["!="] = "_mm_cmpneq_pd({0},{1})"  # unordered or not equal, as C's != (NaN != x)
_NZ = "_mm_cmpneq_pd({0},SFJM_Z)"  # C's truth of a double: != 0 (NaN is true)
_ARITH = {"+": "_mm_add_pd({0},{1})", "-": "_mm_sub_pd({0},{1})", "*": "_mm_mul_pd({0},{1})"}
_ARITH["/"] = "_mm_div_pd({0},{1})"
_INPUT = {"0": "X[{0}]", "1": "NZ[{0}]", "2": "SFJM_BC(T[{0}])", "3": "CC[{0}]"}


def _binary(op: str, a: str, b: str) -> str:
    if op in _ARITH:
        return _ARITH[op].format(a, b)
    if op in _MASK:
        return f"SFJM_B({_MASK[op].format(a, b)})"
    join = "_mm_and_pd" if op == "&&" else "_mm_or_pd"
    return f"SFJM_B({join}({_NZ.format(a)},{_NZ.format(b)}))"


def _fmax(a: str, b: str, cmp: str) -> str:
    # glibc x86-64: (a > b or b is NaN) ? a : b for fmax, (a < b or b is NaN) ? a : b for fmin
    first = f"_mm_cmplt_pd({b},{a})" if cmp == ">" else f"_mm_cmplt_pd({a},{b})"
    return f"SFJM_SEL(_mm_or_pd({first},_mm_cmpneq_pd({b},{b})),{a},{b})"


_RULES: list[tuple[re.Pattern[str], Callable[[re.Match[str]], str]]] = [
    (re.compile(rf"^{_V}=arg\[([0-3])\]\? arg\[\2\]\[(\d+)\] : 0;$"), lambda m: f"{m[1]}={_INPUT[m[2]].format(m[3])};"),
    (re.compile(rf"^if \(res\[0\]!=0\) res\[0\]\[(\d+)\]={_V};$"), lambda m: f"Y[{m[1]}]={m[2]};"),
    (re.compile(rf"^{_V}={_NUM};$"), lambda m: f"{m[1]}=SFJM_BC({m[2]});"),
    (
        re.compile(rf"^{_V}=\({_V}(\+|-|\*|/|<=|<|==|!=|&&|\|\|){_V}\);$"),
        lambda m: f"{m[1]}={_binary(m[3], m[2], m[4])};",
    ),
    (re.compile(rf"^{_V}=\({_NUM}\*{_V}\);$"), lambda m: f"{m[1]}=_mm_mul_pd(SFJM_BC({m[2]}),{m[3]});"),
    (re.compile(rf"^{_V}=\({_V}\?{_V}:0\);$"), lambda m: f"{m[1]}=_mm_and_pd({_NZ.format(m[2])},{m[3]});"),
    (re.compile(rf"^{_V}=\(-{_V}\);$"), lambda m: f"{m[1]}=_mm_xor_pd({m[2]},SFJM_BC(-0.0));"),
    (re.compile(rf"^{_V}=\(!{_V}\);$"), lambda m: f"{m[1]}=SFJM_B(_mm_cmpeq_pd({m[2]},SFJM_Z));"),
    (re.compile(rf"^{_V}=casadi_sq\({_V}\);$"), lambda m: f"{m[1]}=_mm_mul_pd({m[2]},{m[2]});"),
    (re.compile(rf"^{_V}=casadi_fabs\({_V}\);$"), lambda m: f"{m[1]}=_mm_andnot_pd(SFJM_BC(-0.0),{m[2]});"),
    (re.compile(rf"^{_V}=casadi_fmax\({_V},{_V}\);$"), lambda m: f"{m[1]}={_fmax(m[2], m[3], '>')};"),
    (re.compile(rf"^{_V}=casadi_fmin\({_V},{_V}\);$"), lambda m: f"{m[1]}={_fmax(m[2], m[3], '<')};"),
    (re.compile(rf"^{_V}=((?:casadi_)?[a-z][a-z0-9]*)\({_V}\);$"), lambda m: f"{m[1]}=SFJM_MAP1({m[2]},{m[3]});"),
]
_DECL = re.compile(r"^casadi_real (a\d+(?:, a\d+)*);$")


def _pair_body(code: str) -> list[str] | None:
    """The statements of CasADi's ``casadi_f0`` on lane pairs, or None if one is not of a known form."""
    start = code.find("static int casadi_f0(")
    if start < 0 or code.count("static int casadi_f") != 1:
        return None  # one function without calls to others (an SX sample)
    head = code.index("{", start)
    end = code.find("\n}\n", head)
    lines = [s.strip() for s in code[head + 1 : end].strip().splitlines()]
    if not lines or lines[-1] != "return 0;":
        return None
    out = []
    for line in lines[:-1]:
        d = _DECL.match(line)
        if d:
            out.append(f"  sfjm_v {d[1]};")
            continue
        for pat, emit in _RULES:
            m = pat.match(line)
            if m:
                out.append("  " + emit(m))
                break
        else:
            return None
    return out


def lanes_source(code: str, sizes: tuple[int, int, int, int]) -> str | None:
    """The pair driver (module docstring) over CasADi's generated ``code`` of the sample, or None.

    Parameters
    ----------
    code : str
        :func:`~sfjm_sym.core.jit.generate_c` of the sample ``(X, noise, tab, c) -> X_next`` (SX).
    sizes : tuple of int
        ``(n_x, n_noise, n_tab, n_c)``.

    Returns
    -------
    str or None
        The C to append to ``code``: the sample on two runs at once and ``sfjm_campaign_fold``;
        None if a statement of ``code`` is not of a form the rewriting knows.

    Examples
    --------
    >>> x = cs.SX.sym("x", 2)
    >>> f = cs.Function("sfjm_campaign_step", [x] + [cs.SX.sym(n) for n in "ntc"], [cs.vertcat(x[1], cs.sin(x[0]))])
    >>> src = lanes_source(generate_c(f), (2, 1, 1, 1))
    >>> "SFJM_MAP1(sin," in src and "Y[1]=" in src
    True
    """
    body = _pair_body(code)
    if body is None:
        return None
    n_x, n_noise, n_tab, n_c = sizes
    fn = (
        "static void sfjm_pair(const sfjm_v* X, const sfjm_v* NZ, const double* T, const sfjm_v* CC, sfjm_v* Y) {\n"
        + "\n".join(body)
        + "\n}\n"
    )
    drv = _PAIR_DRIVER
    for key, n in (("N_X", n_x), ("N_NOISE", n_noise), ("N_TAB", n_tab), ("N_C", n_c)):
        drv = drv.replace(key, str(max(n, 1)))
    return _PAIR_HEAD + fn + drv


class NativeFold:
    """``step`` (a CasADi SX function ``(X, noise, tab, c) -> X_next``) folded in C over runs and steps.

    Parameters
    ----------
    step : casadi.Function
        The sample: inputs the state (n_x), the noise sample, the table row and the run's constants;
        output the next state.
    pairs : bool
        Step the runs two at a time where the C compiler targets SSE2 (module docstring); False:
        the scalar driver.

    Examples
    --------
    >>> x, e, r, c = cs.SX.sym("x", 2), cs.SX.sym("e", 1), cs.SX.sym("r", 1), cs.SX.sym("c", 1)
    >>> nxt = cs.vertcat(x[0] + e, cs.fmax(x[1] * r + c, cs.if_else(x[0] < 2, -c, cs.sin(x[0]))))
    >>> step = cs.Function("sfjm_campaign_step", [x, e, r, c], [nxt])
    >>> f = NativeFold(step)
    >>> x0, noise, c0 = np.array([[0.0, 1.0], [1.0, -5.0], [2.0, 0.0]]), np.ones((3, 3, 1)), np.array([[0.5]] * 3)
    >>> got = f(x0, noise, np.full((3, 1), 2.0), c0)
    >>> fold = [step.fold(3)(x0[i], noise[i].T, np.full((1, 3), 2.0), 0.5).full().ravel() for i in range(3)]
    >>> f.pairs, got.tobytes() == np.array(fold).tobytes(), got[1].tolist()
    (True, True, [4.0, 2.3185948536513634])
    """

    def __init__(self, step: cs.Function, pairs: bool = True) -> None:
        self.n_x, self.n_noise, self.n_tab, self.n_c = (step.nnz_in(i) for i in range(4))
        name = step.name()
        code = generate_c(step)
        scalar = _SCALAR_DRIVER.replace("STEP_WORK", f"{name}_work").replace("STEP(", f"{name}(")
        pair = lanes_source(code, (self.n_x, self.n_noise, self.n_tab, self.n_c)) if pairs else None
        #: the C loop steps two runs at once (False: one)
        self.pairs = pair is not None
        driver = scalar if pair is None else f"#if defined(__SSE2__)\n{pair}#else\n{scalar}#endif\n"
        lib = compile_c(code + driver, f"campaign_{name}", FLAGS)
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
