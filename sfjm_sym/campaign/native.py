"""The campaign kernel's loop in C: CasADi's generated sample function, stepped by a small C driver.

``Function.fold``/``mapaccum`` generate one call site per step (a 20 000-step fold is 5 MB of
machine code that runs out of the instruction cache); the driver below runs the same generated
sample function ``sfjm_campaign_step`` in a ``for`` loop over the steps and the runs instead, with
two state buffers swapped each step.

**Runs in vector lanes.** On x86-64 the driver steps 4 runs at once with AVX (2 with SSE2 on
a processor without it): the statements of CasADi's generated sample (``aNN=(aXX*aYY);``,
``aNN=sin(aXX);``, ...) are rewritten one to one (:func:`lanes_source`) into the same statements on
vectors of doubles, one run a lane, so that one ``vmulpd`` does the multiplication of 4 runs.  Each
lane's arithmetic is the scalar IEEE operation (packed add, sub, mul, div and compares round per
element exactly as their scalar forms; no FMA: neither contraction nor the instruction is enabled),
comparisons and ``if_else`` become bit masks with the values of C's ``(a<b)`` and ``(c?x:0)``,
``fmax``/``fmin`` are x86-64 glibc's (``maxsd``/``minsd``: the second operand when equal, the other
operand when one is NaN) and the other functions (``sin``, ``tanh``, ``floor``, ...) are the same
libm calls, one a lane.  So the result is the fold's, bit for bit, for any lane count
(``tests/test_campaign.py`` checks it against the CasADi fold; the example below every lane count).
A statement the rewriting does not know (another CasADi version, another operation) leaves the
scalar driver over CasADi's function, as on other processors.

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
   C-contiguous, one run after the other.  Returns 0, or -1 (no memory), or 1 + the run whose step failed. */
static int sfjm_fold1(int n_runs, int n_steps, int n_x, int n_noise, int n_tab, int n_c, const double* x0,
                      const double* noise, const double* tab, const double* c, double* xn) {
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

_LANES_HEAD = r"""
#include <stddef.h>
#include <immintrin.h>
#define SFJM_ALIGN __attribute__((aligned(32)))
/* The sample on 2 runs at once (SSE2, one lane a run) and on 4 (AVX where the processor has it),
   written by sfjm_sym.campaign.native.lanes_source from CasADi's casadi_f0 above. */
#define SFJM_MAP2(f, x) _mm_set_pd(f(((double*)&(x))[1]), f(((double*)&(x))[0]))
#define SFJM_MAP4(f, x) \
  _mm256_set_pd(f(((double*)&(x))[3]), f(((double*)&(x))[2]), f(((double*)&(x))[1]), f(((double*)&(x))[0]))
"""

# per width: the vector type, the intrinsics' prefix, the compares as C's < <= == != (ordered, except
# != which is true for NaN) and the attribute of the functions
_WIDTHS = {
    2: (
        "__m128d",
        "_mm",
        ("_mm_cmplt_pd(a, b)", "_mm_cmple_pd(a, b)", "_mm_cmpeq_pd(a, b)", "_mm_cmpneq_pd(a, b)"),
        "",
    ),
    4: (
        "__m256d",
        "_mm256",
        tuple(f"_mm256_cmp_pd(a, b, {p})" for p in ("_CMP_LT_OS", "_CMP_LE_OS", "_CMP_EQ_OQ", "_CMP_NEQ_UQ")),
        '__attribute__((target("avx"))) ',
    ),
}

_FOLD = r"""
/* As the scalar driver (same arguments, same result): the runs W at a time, a short last group
   filled with copies of its first run (computed and dropped). */
static ATTR void sfjm_foldW(int n_runs, int n_steps, const double* x0, const double* noise, const double* tab,
                            const double* c, double* xn) {
  double sa[W * N_X] SFJM_ALIGN, sb[W * N_X] SFJM_ALIGN, cc[W * N_C] SFJM_ALIGN, nz[W * N_NOISE] SFJM_ALIGN;
  double *p, *q, *t, *o;
  const double* nl[W];
  int g, l, j, k, run;
  for (g = 0; g < n_runs; g += W) {
    p = sa; q = sb;
    for (l = 0; l < W; ++l) {
      run = g + l < n_runs ? g + l : g;
      for (j = 0; j < N_X; ++j) p[W * j + l] = x0[(size_t)run * N_X + j];
      for (j = 0; j < N_C; ++j) cc[W * j + l] = c[(size_t)run * N_C + j];
      nl[l] = noise + (size_t)run * n_steps * N_NOISE;
    }
    for (k = 0; k < n_steps; ++k) {
      for (l = 0; l < W; ++l)
        for (j = 0; j < N_NOISE; ++j) nz[W * j + l] = nl[l][(size_t)k * N_NOISE + j];
      sfjm_stepW((const VEC*)p, (const VEC*)nz, tab + (size_t)k * N_TAB, (const VEC*)cc, (VEC*)q);
      t = p; p = q; q = t;
    }
    for (l = 0; l < W && g + l < n_runs; ++l) {
      o = xn + (size_t)(g + l) * N_X;
      for (j = 0; j < N_X; ++j) o[j] = p[W * j + l];
    }
  }
}
"""

_ENTRY = r"""
/* The most runs the processor steps at once: 4 (AVX), 2 (SSE2) or 1 (the scalar driver). */
CASADI_SYMBOL_EXPORT int sfjm_campaign_max_lanes(void) {
#if SFJM_HAVE_LANES
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx") ? 4 : 2;
#else
  return 1;
#endif
}

/* The runs `lanes` at a time (4, 2; else one by one), at most sfjm_campaign_max_lanes(); arguments
   and result as sfjm_fold1's. */
CASADI_SYMBOL_EXPORT int sfjm_campaign_fold(int lanes, int n_runs, int n_steps, int n_x, int n_noise, int n_tab,
                                            int n_c, const double* x0, const double* noise, const double* tab,
                                            const double* c, double* xn) {
  int most = sfjm_campaign_max_lanes();
#if SFJM_HAVE_LANES
  if (lanes >= 2 && most >= 2) {
    if (n_x != N_X || n_noise != N_NOISE || n_c != N_C || n_tab != N_TAB) return -2;
    if (lanes >= 4 && most >= 4) sfjm_fold4(n_runs, n_steps, x0, noise, tab, c, xn);
    else sfjm_fold2(n_runs, n_steps, x0, noise, tab, c, xn);
    return 0;
  }
#endif
  (void)most;
  return sfjm_fold1(n_runs, n_steps, n_x, n_noise, n_tab, n_c, x0, noise, tab, c, xn);
}
"""

_V = r"(a\d+)"
_NUM = r"(-?(?:\d+\.\d*|\d*\.\d+)(?:e[-+]?\d+)?|-?\d+)"
_INPUT = {"0": "X[{0}]", "1": "NZ[{0}]", "2": "BC(T[{0}])", "3": "CC[{0}]"}
# the body in width-neutral macros (defined per width by _ops)
_NZ = "NE({0},ZERO)"  # C's truth of a double: != 0 (NaN is true)


def _binary(op: str, a: str, b: str) -> str:
    arith = {"+": "ADD", "-": "SUB", "*": "MUL", "/": "DIV"}
    if op in arith:
        return f"{arith[op]}({a},{b})"
    if op in ("&&", "||"):
        return f"ONE({'AND' if op == '&&' else 'OR'}({_NZ.format(a)},{_NZ.format(b)}))"
    return f"ONE({ {'<': 'LT', '<=': 'LE', '==': 'EQ', '!=': 'NE'}[op] }({a},{b}))"


def _fmax(a: str, b: str, greater: bool) -> str:
    # glibc x86-64 (maxsd / minsd): (a > b or b is NaN) ? a : b for fmax, (a < b or b is NaN) ? a : b for fmin
    first = f"LT({b},{a})" if greater else f"LT({a},{b})"
    return f"SEL(OR({first},NE({b},{b})),{a},{b})"


_RULES: list[tuple[re.Pattern[str], Callable[[re.Match[str]], str]]] = [
    (re.compile(rf"^{_V}=arg\[([0-3])\]\? arg\[\2\]\[(\d+)\] : 0;$"), lambda m: f"{m[1]}={_INPUT[m[2]].format(m[3])};"),
    (re.compile(rf"^if \(res\[0\]!=0\) res\[0\]\[(\d+)\]={_V};$"), lambda m: f"Y[{m[1]}]={m[2]};"),
    (re.compile(rf"^{_V}={_NUM};$"), lambda m: f"{m[1]}=BC({m[2]});"),
    (
        re.compile(rf"^{_V}=\({_V}(\+|-|\*|/|<=|<|==|!=|&&|\|\|){_V}\);$"),
        lambda m: f"{m[1]}={_binary(m[3], m[2], m[4])};",
    ),
    (re.compile(rf"^{_V}=\({_NUM}\*{_V}\);$"), lambda m: f"{m[1]}=MUL(BC({m[2]}),{m[3]});"),
    (re.compile(rf"^{_V}=\({_V}\?{_V}:0\);$"), lambda m: f"{m[1]}=AND({_NZ.format(m[2])},{m[3]});"),
    (re.compile(rf"^{_V}=\(-{_V}\);$"), lambda m: f"{m[1]}=XOR({m[2]},BC(-0.0));"),
    (re.compile(rf"^{_V}=\(!{_V}\);$"), lambda m: f"{m[1]}=ONE(EQ({m[2]},ZERO));"),
    (re.compile(rf"^{_V}=casadi_sq\({_V}\);$"), lambda m: f"{m[1]}=MUL({m[2]},{m[2]});"),
    (re.compile(rf"^{_V}=casadi_fabs\({_V}\);$"), lambda m: f"{m[1]}=ANDNOT(BC(-0.0),{m[2]});"),
    (re.compile(rf"^{_V}=casadi_fmax\({_V},{_V}\);$"), lambda m: f"{m[1]}={_fmax(m[2], m[3], True)};"),
    (re.compile(rf"^{_V}=casadi_fmin\({_V},{_V}\);$"), lambda m: f"{m[1]}={_fmax(m[2], m[3], False)};"),
    (re.compile(rf"^{_V}=((?:casadi_)?[a-z][a-z0-9]*)\({_V}\);$"), lambda m: f"{m[1]}=MAP({m[2]},{m[3]});"),
]
_DECL = re.compile(r"^casadi_real (a\d+(?:, a\d+)*);$")
_MACROS = (
    "ADD",
    "SUB",
    "MUL",
    "DIV",
    "AND",
    "OR",
    "ANDNOT",
    "XOR",
    "LT",
    "LE",
    "EQ",
    "NE",
    "BC",
    "ZERO",
    "ONE",
    "SEL",
    "MAP",
)


def _lanes_body(code: str) -> list[str] | None:
    """The statements of CasADi's ``casadi_f0`` in the width-neutral macros, or None if one is not of a known form."""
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
            out.append(f"  VEC {d[1]};")
            continue
        for pat, emit in _RULES:
            m = pat.match(line)
            if m:
                out.append("  " + emit(m))
                break
        else:
            return None
    return out


def _ops(width: int) -> str:
    vec, pre, compares, _ = _WIDTHS[width]
    lines = [f"#define VEC {vec}"]
    lines += [f"#define {n}(a, b) {pre}_{n.lower()}_pd(a, b)" for n in _MACROS[:8]]
    lines += [f"#define {n}(a, b) {c}" for n, c in zip(("LT", "LE", "EQ", "NE"), compares)]
    lines += [
        f"#define BC(x) {pre}_set1_pd(x)",
        f"#define ZERO {pre}_setzero_pd()",
        "#define ONE(m) AND(m, BC(1.0))  /* mask -> 1.0 / 0.0, as C's (a<b) */",
        "#define SEL(m, x, y) OR(AND(m, x), ANDNOT(m, y))  /* m ? x : y */",
        f"#define MAP(f, x) SFJM_MAP{width}(f, x)",
    ]
    return "\n".join(lines) + "\n"


def lanes_source(code: str, sizes: tuple[int, int, int, int]) -> str | None:
    """The lanes driver (module docstring) over CasADi's generated ``code`` of the sample, or None.

    Parameters
    ----------
    code : str
        :func:`~sfjm_sym.core.jit.generate_c` of the sample ``(X, noise, tab, c) -> X_next`` (SX).
    sizes : tuple of int
        ``(n_x, n_noise, n_tab, n_c)``.

    Returns
    -------
    str or None
        The C to append to ``code``: the sample on 2 and on 4 runs at once and ``sfjm_campaign_fold``;
        None if a statement of ``code`` is not of a form the rewriting knows.

    Examples
    --------
    >>> x = cs.SX.sym("x", 2)
    >>> f = cs.Function("sfjm_campaign_step", [x] + [cs.SX.sym(n) for n in "ntc"], [cs.vertcat(x[1], cs.sin(x[0]))])
    >>> src = lanes_source(generate_c(f), (2, 1, 1, 1))
    >>> "a0=MAP(sin,a0);" in src and "Y[1]=a0;" in src
    True
    """
    body = _lanes_body(code)
    if body is None:
        return None
    out = [_LANES_HEAD]
    for w, (_, _, _, attr) in _WIDTHS.items():
        out.append(_ops(w))
        out.append(
            f"static {attr}void sfjm_step{w}(const VEC* X, const VEC* NZ, const double* T, const VEC* CC, VEC* Y) {{\n"
            + "\n".join(body)
            + "\n}\n"
        )
        out.append(_FOLD.replace("ATTR ", attr).replace("W", str(w)))
        out.append("".join(f"#undef {n}\n" for n in ("VEC", *_MACROS)))
    src = "".join(out)
    for key, n in zip(("N_X", "N_NOISE", "N_TAB", "N_C"), sizes):
        src = src.replace(key, str(max(n, 1)))
    return src


class NativeFold:
    """``step`` (a CasADi SX function ``(X, noise, tab, c) -> X_next``) folded in C over runs and steps.

    Parameters
    ----------
    step : casadi.Function
        The sample: inputs the state (n_x), the noise sample, the table row and the run's constants;
        output the next state.
    lanes : int, optional
        Runs stepped at once (module docstring): 4, 2 or 1 (one after the other); default and at
        most :attr:`max_lanes`.

    Examples
    --------
    >>> x, e, r, c = cs.SX.sym("x", 2), cs.SX.sym("e", 1), cs.SX.sym("r", 1), cs.SX.sym("c", 1)
    >>> nxt = cs.vertcat(x[0] + e, cs.fmax(x[1] * r + c, cs.if_else(x[0] < 2, -c, cs.sin(x[0]))))
    >>> step = cs.Function("sfjm_campaign_step", [x, e, r, c], [nxt])
    >>> x0, noise, c0 = np.array([[0.0, 1.0], [1.0, -5.0], [2.0, 0.0]]), np.ones((3, 3, 1)), np.array([[0.5]] * 3)
    >>> fold = np.array([step.fold(3)(x0[i], noise[i].T, 2.0, 0.5).full().ravel() for i in range(3)])
    >>> f = NativeFold(step)
    >>> f.max_lanes in (1, 2, 4), fold[1].tolist()
    (True, [4.0, 2.3185948536513634])
    >>> [NativeFold(step, n)(x0, noise, np.full((3, 1), 2.0), c0).tobytes() == fold.tobytes() for n in (1, 2, 4)]
    [True, True, True]

    An operation the rewriting does not know (here ``atan2``) leaves the scalar loop:

    >>> NativeFold(cs.Function("sfjm_campaign_step", [x, e, r, c], [cs.vertcat(cs.atan2(x[0], x[1]), e)])).max_lanes
    1
    """

    def __init__(self, step: cs.Function, lanes: int | None = None) -> None:
        sizes = (step.nnz_in(0), step.nnz_in(1), step.nnz_in(2), step.nnz_in(3))
        self.n_x, self.n_noise, self.n_tab, self.n_c = sizes
        name = step.name()
        code = generate_c(step)
        scalar = _SCALAR_DRIVER.replace("STEP_WORK", f"{name}_work").replace("STEP(", f"{name}(")
        vec = lanes_source(code, sizes)
        entry = _ENTRY
        for key, n in zip(("N_X", "N_NOISE", "N_TAB", "N_C"), sizes):
            entry = entry.replace(key, str(max(n, 1)))
        plain = f"{scalar}#define SFJM_HAVE_LANES 0\n{entry}"
        lib = None
        if vec is not None:
            driver = (
                f"{scalar}#if defined(__x86_64__) && defined(__GNUC__)\n#define SFJM_HAVE_LANES 1\n{vec}"
                f"#else\n#define SFJM_HAVE_LANES 0\n#endif\n{entry}"
            )
            try:
                lib = compile_c(code + driver, f"campaign_{name}", FLAGS)
            except SfjmError:  # a compiler without the vector extensions: the scalar loop
                lib = None
        if lib is None:
            lib = compile_c(code + plain, f"campaign_{name}", FLAGS)
        self._lib = ctypes.CDLL(str(lib))
        self._lib.sfjm_campaign_max_lanes.restype = ctypes.c_int
        #: the most runs this processor steps at once: 4 (x86-64 with AVX), 2 (SSE2), 1
        self.max_lanes = int(self._lib.sfjm_campaign_max_lanes())
        #: the runs stepped at once
        self.lanes = self.max_lanes if lanes is None else max(1, min(int(lanes), self.max_lanes))
        self._f = self._lib.sfjm_campaign_fold
        self._f.restype = ctypes.c_int
        self._f.argtypes = [ctypes.c_int] * 7 + [ctypes.c_void_p] * 5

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
            self.lanes,
            R,
            N,
            self.n_x,
            self.n_noise,
            self.n_tab,
            self.n_c,
            *(a.ctypes.data for a in (x0, noise, tab, c, xn)),
        )
        if status != 0:
            raise SfjmError(f"campaign kernel: the C loop failed (status {status})")
        return xn
