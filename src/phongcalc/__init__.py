"""phongcalc: the Phong local illumination model, solved step by step.

>>> from phongcalc import load_problem, shade
>>> [float(x) for x in shade(load_problem("problems/q04-brightest.toml"), "float64").I_unclamped]
[1.22, 1.22, 0.0]
"""

from importlib import import_module

# The public names, loaded on first use so that ``phongcalc --help`` imports nothing heavy.
_EXPORTS = {
    "Light": "problem", "Problem": "problem",
    "PhongError": "errors", "PrecisionError": "errors", "ProblemError": "errors",
    "Shading": "model.engine", "Variation": "model.engine", "shade": "model.engine",
    "shade_points": "model.engine", "load_problem": "input.toml", "derive": "explain.steps",
    "solve": "api",
}
__all__ = sorted(_EXPORTS)
__version__ = "0.1.0"


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'phongcalc' has no attribute {name!r}")
