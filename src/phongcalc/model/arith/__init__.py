"""The arithmetics a shading can be computed in, chosen by name from :data:`ARITHMETICS`.

=================  ===========================================================  =============
name               backend                                                      imports
=================  ===========================================================  =============
``exact``          sympy: rationals and their square roots (:mod:`.exact`)      sympy
``surds``          Q(√r₁, √r₂, …) without sympy (:mod:`.surds`)                 nothing
``float64``        Python floats, one point (:mod:`.float`)                     nothing
``float32|16``     numpy scalars of that dtype, one point (:mod:`.numpy`)       numpy
``numpy:float64``  numpy arrays, the batch path (also ``numpy:float32|16``)     numpy
``mp:DIGITS``      mpmath at DIGITS significant digits (:mod:`.mp`)             mpmath
``decimal:DIGITS`` Python's decimal at DIGITS digits (:mod:`.decimal`)           nothing
=================  ===========================================================  =============

Every backend implements :class:`~phongcalc.model.arith.base.Arith`, the operations the one
loop (:func:`phongcalc.model.engine.shade_vectors`) may use; the registry maps a family name
to the function that makes one (as colour picks a method from ``CCT_TO_UV_METHODS[method]``),
so no caller probes a backend's type.
"""

from __future__ import annotations

from phongcalc.errors import PRECISION_NAMED, Setting, SettingError
from phongcalc.model.arith.base import (
    RATIONAL_COSINES,
    Arith,
    TupleArith,
    power_of_two_below,
    scaled_direction,
)

__all__ = [
    "ARITHMETICS", "Arith", "PRECISIONS", "RATIONAL_COSINES", "TupleArith", "arith_for",
    "array_arith_for", "power_of_two_below", "scaled_direction",
]

PRECISIONS = ("exact", "mp:DIGITS", "float64", "float32", "float16")
# The list a message offers (the CLI's --precision takes "all" too, and says so).
PRECISION_CHOICES = Setting("precision choices", ", ".join(PRECISIONS))


def _exact(_=None):
    from phongcalc.model.arith.exact import ExactArith

    return ExactArith()


def _surds(_=None):
    from phongcalc.model.arith.surds import FastExactArith

    return FastExactArith()


_FLOAT64 = []  # the Python-float backend holds no state: one serves every point


def _float64(_=None):
    if not _FLOAT64:
        from phongcalc.model.arith.float import PyFloatArith

        _FLOAT64.append(PyFloatArith())
    return _FLOAT64[0]


def _numpy(dtype: str):
    from phongcalc.model.arith.numpy import FloatArith

    return FloatArith(dtype)


def _mp(digits: int):
    from phongcalc.model.arith.mp import MpArith

    return MpArith(digits)


def _decimal(digits: int):
    from phongcalc.model.arith.decimal import DecimalArith

    return DecimalArith(digits)


# name → (make, argument): "mp" and "decimal" take their digits from the name ("mp:30").
ARITHMETICS = {
    "exact": _exact,
    "surds": _surds,
    "float64": _float64,
    "float32": lambda _=None: _numpy("float32"),
    "float16": lambda _=None: _numpy("float16"),
    "numpy:float64": lambda _=None: _numpy("float64"),
    "numpy:float32": lambda _=None: _numpy("float32"),
    "numpy:float16": lambda _=None: _numpy("float16"),
    "mp": _mp,
    "decimal": _decimal,
}
WITH_DIGITS = ("mp", "decimal")


def arith_for(precision: str):
    """The backend for a precision a user names: ``exact``, ``mp:DIGITS``, ``float64|32|16``
    (the model's own backends, ``surds``, ``numpy:*`` and ``decimal:DIGITS``, are made from
    :data:`ARITHMETICS` directly).

    >>> arith_for("float32").name, arith_for("mp:30").name, arith_for("float64").name
    ('float32', 'mp:30', 'float64')
    >>> arith_for("float8")
    Traceback (most recent call last):
    phongcalc.errors.SettingError: precision "float8" is not supported; choose one of exact, \
mp:DIGITS, float64, float32, float16.
    """
    if precision in PRECISIONS and precision in ARITHMETICS:  # a name a user may give
        return ARITHMETICS[precision]()
    family, colon, digits = precision.partition(":")
    if family == "mp" and colon:
        if digits.isdigit() and 5 <= int(digits) <= 10000:
            return ARITHMETICS[family](int(digits))
        raise SettingError(
            PRECISION_NAMED,
            f' "{precision}" needs a digit count from 5 to 10000; write mp:DIGITS, e.g. mp:50.',
        )
    raise SettingError(
        PRECISION_NAMED, f' "{precision}" is not supported; choose one of ', PRECISION_CHOICES, "."
    )


def array_arith_for(precision: str):
    """The numpy backend of a float precision, for arrays of points (the batch path).

    >>> array_arith_for("float64").name
    'float64'
    """
    make = ARITHMETICS.get(f"numpy:{precision}")
    if make is None:
        return arith_for(precision)  # the loader's words for a precision that is not one
    return make()


def __getattr__(name: str):
    """The backends' classes by their old names (``from phongcalc.model.arith import
    FloatArith``), imported only when asked for: importing this package loads no backend."""
    if name in ("FloatArith", "FLOAT_DTYPES"):
        from phongcalc.model.arith import numpy as module
    elif name == "MpArith":
        from phongcalc.model.arith import mp as module
    elif name in ("ExactArith", "certified", "Certified", "significant_digits", "MAX_ROOT_DIGITS"):
        from phongcalc.model.arith import exact as module
    elif name == "PyFloatArith":
        from phongcalc.model.arith import float as module
    elif name == "DecimalArith":
        from phongcalc.model.arith import decimal as module
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(module, name)
