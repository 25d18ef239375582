"""The one table of signal names: order, name, unit and description of every vector.

Every other spelling is generated from this table: the C index macros (``SFJM_X_THETA_M``,
``SFJM_Z_V_HAT``, ...), the FMU variable names, units and descriptions (the controller state as
``z_<name>``), the CSV columns and result keys of a simulation, and the plot labels.

==========  ==================================================================  ===============
vector      meaning                                                             paper
==========  ==================================================================  ===============
``x``       plant state [θ_m, θ_l, w_m, w_l]                                    eq (1), (2)
``y``       measured output, same order as ``x`` (C = I)                        eq (2), (4)
``u``       motor command                                                       eq (2)
``w``       exogenous signals: faults, disturbances, parameter uncertainty      eq (2), (3)
``p``       normalized plant parameters                                         eq (3), Table 1
``r``       reference sample [x_r; ẋ_r] of the embedded controller             (48)
``z``       state of the implementable controller (observer + SMC)              (48)-(53), E21
==========  ==================================================================  ===============

Examples
--------
>>> from sfjm_sym.core.layout import X, Z
>>> X.names
('theta_m', 'theta_l', 'w_m', 'w_l')
>>> Z.index("v_hat"), Z["v_hat"].unit
(4, 'rad/s2')
>>> X["theta_l"].c_macro("X")
'SFJM_X_THETA_L'
>>> Z.fmu_name("v_hat"), Y.fmu_names[0]
('z_v_hat', 'y_theta_m')
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

__all__ = [
    "VECTORS",
    "P",
    "R",
    "Signal",
    "SignalVector",
    "U",
    "W",
    "X",
    "Y",
    "Z",
    "find",
    "label",
    "rate_unit",
    "symbol",
]


@dataclass(frozen=True)
class Signal:
    """One entry of a vector.

    Parameters
    ----------
    name : str
        Identifier used everywhere (Python keys, CSV columns, C macros upper-cased, FMU names).
    unit : str
        Unit as an FMI unit name (``rad``, ``rad/s``, ``rad/s2``, ``V``, ``1``, ...).
    description : str
        One phrase for documentation, FMU ``description`` attributes and plot titles.
    symbol : str
        The paper's symbol, for plot labels (e.g. ``θ_m``).
    """

    name: str
    unit: str
    description: str
    symbol: str

    def c_macro(self, vector: str) -> str:
        """The C index macro of this entry in ``vector`` (``SFJM_<VECTOR>_<NAME>``).

        Parameters
        ----------
        vector : str
            The vector's letter (``"X"``, ``"Z"``, ...).

        Returns
        -------
        str
            For example ``SFJM_Z_V_HAT``.

        Examples
        --------
        >>> W["d_l"].c_macro("W")
        'SFJM_W_D_L'
        """
        return f"SFJM_{vector.upper()}_{self.name.upper()}"


@dataclass(frozen=True)
class SignalVector:
    """An ordered vector of :class:`Signal` entries.

    Parameters
    ----------
    letter : str
        The vector's letter (``x``, ``y``, ``u``, ``w``, ``p``, ``r``, ``z``).
    description : str
        What the vector is.
    signals : tuple of Signal
        The entries, in order.
    fmu_prefix : str
        Prefix of the entries' names as FMU variables and SIL CSV columns (``"y_"`` for the
        measured output, whose names are the state's; ``"z_"`` for the controller state;
        empty for the others).
    """

    letter: str
    description: str
    signals: tuple[Signal, ...]
    fmu_prefix: str = ""

    @property
    def names(self) -> tuple[str, ...]:
        """The entries' names in order."""
        return tuple(s.name for s in self.signals)

    @property
    def units(self) -> tuple[str, ...]:
        """The entries' units in order."""
        return tuple(s.unit for s in self.signals)

    @property
    def descriptions(self) -> tuple[str, ...]:
        """The entries' descriptions in order."""
        return tuple(s.description for s in self.signals)

    @property
    def fmu_names(self) -> tuple[str, ...]:
        """The entries' FMU variable names (and SIL CSV columns) in order: ``fmu_prefix + name``."""
        return tuple(self.fmu_prefix + s.name for s in self.signals)

    def fmu_name(self, name: str) -> str:
        """The FMU variable name of the entry ``name``; a KeyError naming the valid entries if unknown.

        Parameters
        ----------
        name : str
            An entry's name.

        Returns
        -------
        str
            ``fmu_prefix + name``.

        Examples
        --------
        >>> Z.fmu_name("theta_m_hat"), X.fmu_name("theta_m"), R.fmu_name("w_l_ref_dot")
        ('z_theta_m_hat', 'theta_m', 'w_l_ref_dot')
        """
        return self.fmu_prefix + self[name].name

    def c_macro(self, name: str) -> str:
        """The C index macro of the entry ``name`` (:meth:`Signal.c_macro` with this vector's letter).

        Parameters
        ----------
        name : str
            An entry's name.

        Returns
        -------
        str
            For example ``SFJM_R_W_L_REF_DOT``.

        Examples
        --------
        >>> Z.c_macro("k_xi_hat")
        'SFJM_Z_K_XI_HAT'
        """
        return self[name].c_macro(self.letter)

    def index(self, name: str) -> int:
        """Position of ``name``; a KeyError naming the valid entries if unknown.

        Parameters
        ----------
        name : str
            An entry's name.

        Returns
        -------
        int
            Its index in the vector.

        Examples
        --------
        >>> W.index("u_s")
        3
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"{self.letter} has no entry {name!r}; valid: {', '.join(self.names)}") from None

    def __getitem__(self, name: str) -> Signal:
        return self.signals[self.index(name)]

    def __iter__(self) -> Iterator[Signal]:
        return iter(self.signals)

    def __len__(self) -> int:
        return len(self.signals)


def _sig(name: str, unit: str, description: str, symbol: str) -> Signal:
    return Signal(name, unit, description, symbol)


X = SignalVector(
    "x",
    "plant state",
    (
        _sig("theta_m", "rad", "motor angle", "θ_m"),
        _sig("theta_l", "rad", "link angle", "θ_l"),
        _sig("w_m", "rad/s", "motor speed", "w_m"),
        _sig("w_l", "rad/s", "link speed", "w_l"),
    ),
)

Y = SignalVector(
    "y",
    "measured output (C = I; plus D_s u_s + D_N d_s)",
    tuple(_sig(s.name, s.unit, f"measured {s.description}", f"y_{s.symbol}") for s in X.signals),
    fmu_prefix="y_",
)

U = SignalVector("u", "motor command", (_sig("u", "V", "motor command", "u"),))

W = SignalVector(
    "w",
    "exogenous signals",
    (
        _sig("u_f", "V", "actuator fault", "u_f"),
        _sig("d_m", "rad/s2", "motor-side disturbance", "d_m"),
        _sig("d_l", "rad/s2", "link-side disturbance", "d_l"),
        _sig("u_s", "1", "sensor fault", "u_s"),
        _sig("d_s", "1", "output disturbance", "d_s"),
        _sig("dk", "N.m/rad", "stiffness uncertainty Delta k", "Δk"),
        _sig("dJ_m", "kg.m2", "motor inertia uncertainty Delta J_m", "ΔJ_m"),
        _sig("dJ_l", "kg.m2", "link inertia uncertainty Delta J_l", "ΔJ_l"),
    ),
)

P = SignalVector(
    "p",
    "normalized plant parameters",
    (
        _sig("a31", "1/s2", "k/J_m", "a31"),
        _sig("a33", "1/s", "G/J_m (motor viscous friction)", "a33"),
        _sig("b", "rad/(V.s2)", "k_tau/J_m (input gain)", "b"),
        _sig("a41", "1/s2", "k/J_l", "a41"),
        _sig("c_g", "1/s2", "m g q/J_l (gravity coefficient)", "c_g"),
        _sig("k", "N.m/rad", "joint stiffness (reference of Delta k)", "k"),
        _sig("J_m", "kg.m2", "motor inertia (reference of Delta J_m)", "J_m"),
        _sig("J_l", "kg.m2", "link inertia (reference of Delta J_l)", "J_l"),
    ),
)

_RATE_UNIT = {"rad": "rad/s", "rad/s": "rad/s2"}


def rate_unit(unit: str) -> str:
    """Unit of the time derivative of a signal in ``unit`` (angles and angular speeds only).

    Parameters
    ----------
    unit : str
        ``"rad"`` or ``"rad/s"``.

    Returns
    -------
    str
        ``"rad/s"`` or ``"rad/s2"``.

    Examples
    --------
    >>> [rate_unit(u) for u in X.units]
    ['rad/s', 'rad/s', 'rad/s2', 'rad/s2']
    """
    try:
        return _RATE_UNIT[unit]
    except KeyError:
        raise KeyError(f"no rate unit of {unit!r}; known: {', '.join(_RATE_UNIT)}") from None


R = SignalVector(
    "r",
    "reference sample [x_r; dx_r/dt]",
    tuple(_sig(f"{s.name}_ref", s.unit, f"reference {s.description}", f"{s.symbol},r") for s in X.signals)
    + tuple(
        _sig(f"{s.name}_ref_dot", rate_unit(s.unit), f"rate of the reference {s.description}", f"d{s.symbol},r/dt")
        for s in X.signals
    ),
)

Z = SignalVector(
    "z",
    "implementable controller state (caller-owned in C)",
    tuple(_sig(f"{s.name}_hat", s.unit, f"observer estimate of the {s.description}", f"{s.symbol}^") for s in X.signals)
    + (
        _sig("v_hat", "rad/s2", "estimate of the virtual fault v = d_m + b u_f", "v^"),
        _sig("d_l_hat", "rad/s2", "estimate of the link-side disturbance d_l", "d_l^"),
        _sig("u_s_hat", "1", "estimate of the sensor fault u_s", "u_s^"),
        _sig("d_s_hat", "1", "estimate of the output disturbance d_s", "d_s^"),
        _sig("int_s", "rad", "integral of the sliding variable s", "∫s"),
        _sig("u_n", "V", "u_n of (52)", "u_n"),
        _sig("k_xi_hat", "V/s", "adaptive gain k_xi of (53)", "k_ξ^"),
        _sig("phi", "rad/s", "sliding-surface offset phi = s(0) exp(-c t) (erratum E21)", "φ"),
    ),
    fmu_prefix="z_",
)

#: every vector by its letter
VECTORS: dict[str, SignalVector] = {v.letter: v for v in (X, Y, U, W, P, R, Z)}


def find(name: str) -> Signal | None:
    """The entry of the signal table called ``name`` (a name or an FMU name of any vector).

    Parameters
    ----------
    name : str
        A signal name from any vector of :data:`VECTORS` (``<name>_hat`` / ``<name>_ref`` are the
        names of the controller state z and the reference r), or an FMU name (``y_theta_m``,
        ``z_v_hat``).  Names are looked up before FMU names, in the order x, y, u, w, p, r, z (the
        output y shares the state's names: ``theta_m`` is the state).

    Returns
    -------
    Signal or None
        The entry; None if ``name`` is in no vector.

    Examples
    --------
    >>> find("z_k_xi_hat").unit, find("v") is None
    ('V/s', True)
    """
    for attr in ("names", "fmu_names"):
        for vec in VECTORS.values():
            names = getattr(vec, attr)
            if name in names:
                return vec.signals[names.index(name)]
    return None


def label(name: str) -> str:
    """Plot label ``"<symbol> [<unit>]"`` of a signal of any vector (estimates ``<name>_hat`` too).

    Parameters
    ----------
    name : str
        A signal name or FMU name (looked up as by :func:`find`).

    Returns
    -------
    str
        The label; ``name`` itself if it is in no vector.

    Examples
    --------
    >>> label("theta_l"), label("v_hat"), label("y_w_m")
    ('θ_l [rad]', 'v^ [rad/s2]', 'y_w_m [rad/s]')
    """
    s = find(name)
    return name if s is None else f"{s.symbol} [{s.unit}]"


def symbol(name: str) -> str:
    """The paper's symbol of a signal of any vector (for legends).

    Parameters
    ----------
    name : str
        A signal name or FMU name (looked up as by :func:`find`).

    Returns
    -------
    str
        The symbol; ``name`` itself if it is in no vector.

    Examples
    --------
    >>> symbol("d_l_hat"), symbol("theta_m_ref"), symbol("v")
    ('d_l^', 'θ_m,r', 'v')
    """
    s = find(name)
    return name if s is None else s.symbol
