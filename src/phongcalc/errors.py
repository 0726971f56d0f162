"""The project's own exception types: domain code raises them, only the CLI prints them.

A message that names a setting of the call (the one at fault, or the one that fixes the error)
keeps that setting as data, a :class:`Setting` among its parts, so that each caller says it in
its own terms: ``str(exc)`` in the library's (``choose the precision mp:50 or float64``), the
command line in its flags (``choose --precision mp:50 or float64``: :func:`PhongError.worded`
with the CLI's table of flags, ``phongcalc.cli.base.FLAGS``). The library never names a flag.
"""

from __future__ import annotations


class Setting:
    """A setting of the call, as a message names it: ``name`` is the library's keyword
    (``precision``, ``force``), ``said`` the library's words for it in a sentence (``the
    precision``, ``force=True``); a caller with other words for it (a flag) gives them by name.

    A plain class, not a dataclass: every command imports this module, ``--help`` included, and
    nothing else on that path loads :mod:`dataclasses` (the module imports nothing).
    """

    __slots__ = ("name", "said")

    def __init__(self, name: str, said: str):
        self.name = name
        self.said = said

    def __repr__(self) -> str:
        return f"Setting({self.name!r}, {self.said!r})"


PRECISION = Setting("precision", "the precision")  # shade(p, precision=...), solve(..., precision)
PRECISION_NAMED = Setting("precision", "precision")  # the place of a message: precision "float8"
FORCE = Setting("force", "force=True")  # phongcalc.output.Outputs(force=True)
ANSWER = Setting("answer", "an answer")  # phongcalc.homework.check.check_answers(..., answer)


class PhongError(Exception):
    """An input or request phongcalc refuses; its message is one line, location first.

    The message is given in parts: text, and a :class:`Setting` wherever it names a setting.

    >>> exc = PhongError("exact: out of reach; choose ", PRECISION, " mp:50 or float64.")
    >>> str(exc)
    'exact: out of reach; choose the precision mp:50 or float64.'
    >>> exc.worded({"precision": "--precision"})
    'exact: out of reach; choose --precision mp:50 or float64.'
    """

    def __init__(self, *parts: str | Setting):
        self.parts = parts
        super().__init__("".join(p.said if isinstance(p, Setting) else str(p) for p in parts))

    def worded(self, words: dict[str, str]) -> str:
        """The message with each setting said as ``words`` says it (by the setting's name), the
        library's words where ``words`` has none."""
        return "".join(
            words.get(p.name, p.said) if isinstance(p, Setting) else str(p) for p in self.parts
        )

    def renamed(self, old: str, new: str) -> PhongError:
        """The same error (type and settings) with ``old`` read as ``new`` in its text: a
        temporary file's name as the file it stands for (:mod:`phongcalc.output`)."""
        parts = [p if isinstance(p, Setting) else str(p).replace(old, new) for p in self.parts]
        error = type(self).__new__(type(self))
        PhongError.__init__(error, *parts)
        error.__dict__.update({k: v for k, v in self.__dict__.items() if k != "parts"})
        return error


class ProblemError(PhongError, ValueError):
    """A problem file, mapping or flag that does not describe a valid scene.

    The message reads ``place: what is wrong; what to do.``, for example
    ``problems/q08.toml: [geometry] "N" has zero length; give a nonzero surface normal.``
    """


class SettingError(PhongError, ValueError):
    """A setting phongcalc does not take: ``precision "float8" is not supported; choose one of
    exact, mp:DIGITS, float64, float32, float16.`` (``shade(p, "float8")``)."""


class PrecisionError(PhongError, ArithmeticError):
    """A result the chosen arithmetic cannot represent (overflow in float16, say) or cannot
    reach in reasonable time.

    ``instead`` names the precisions that can, and the message ends with that fix:

    >>> str(PrecisionError("exact: a 1202-digit root", instead="mp:50 or float64"))
    'exact: a 1202-digit root; choose the precision mp:50 or float64.'
    """

    def __init__(self, *parts: str | Setting, instead: str | None = None):
        if instead is not None:
            parts = (*parts, "; choose ", PRECISION, f" {instead}.")
        super().__init__(*parts)
