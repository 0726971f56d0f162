"""JSON: the contract outside tools rely on (docs/json.md); values, never prose.

Each ``_print_<Record>`` method returns the record's JSON value (a dict);
:meth:`JsonPrinter.doprint` writes it as the document (two-space indent, UTF-8, terminal
controls escaped), and
:meth:`JsonPrinter.object` gives the value for embedding (a sweep's derivations).
"""

from __future__ import annotations

import json
from functools import partial
from json.encoder import INFINITY, encode_basestring
from math import isfinite
from operator import is_

from phongcalc.printers.base import Printer
from phongcalc.printers.escape import json_text
from phongcalc.printers.formulas import formula, inputs
from phongcalc.printers.homework import HomeworkJson
from phongcalc.printers.pipeline import PipelineJson, transform_object
from phongcalc.printers.tables import TablesJson

LIGHT_KEYS = (
    "L_hat",
    "N_dot_L",
    "distance",
    "attenuation",
    "spot",
    "R_hat",
    "H_hat",
    "R_dot_V",
    "N_dot_H",
    "spec_factor",
    "diffuse",
    "specular",
)


is_float = partial(is_, float)  # type(x) is float, in C


class UnwrittenError(Exception):
    """A value :func:`dumped` does not write: json.dumps decides (it raises)."""


def dumped(obj) -> str:
    """``json.dumps(obj, indent=2, ensure_ascii=False)``, character for character, written by
    joining strings: the standard library indents in its pure-Python encoder, a generator per
    container (0.55 ms a light for a derivation of 10,000 lights, 7 s in all); its strings
    are escaped by its own C function here. A value it does not know (or a cycle) is left to
    json.dumps."""
    out: list[str] = []
    try:
        dump(obj, out, "\n")
    except (UnwrittenError, RecursionError):
        return json.dumps(obj, indent=2, ensure_ascii=False)
    return "".join(out)


def leaf(value) -> str | None:
    """A value that is no container as json writes it; ``None`` for a container."""
    if isinstance(value, str):
        return encode_basestring(value)
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, int):
        return int.__repr__(value)
    if isinstance(value, float):
        if value != value:
            return "NaN"
        if value in (INFINITY, -INFINITY):
            return "Infinity" if value > 0 else "-Infinity"
        return float.__repr__(value)
    if isinstance(value, list | tuple | dict):
        return None
    raise UnwrittenError


def dump(obj, out: list[str], newline: str) -> None:
    """``obj`` onto ``out``, its lines after ``newline`` (a line break and its indent)."""
    text = leaf(obj)
    if text is not None:
        out.append(text)
        return
    if not obj:
        out.append("{}" if isinstance(obj, dict) else "[]")
        return
    inner = newline + "  "
    if isinstance(obj, dict):
        first = "{" + inner
        for key, value in obj.items():
            if not isinstance(key, str):
                key = json_key(key)
            text = leaf(value)
            out.append(f"{first}{encode_basestring(key)}: ")
            first = "," + inner
            if text is None:
                dump(value, out, inner)
            else:
                out.append(text)
        out.append(newline + "}")
        return
    if all(map(is_float, map(type, obj))) and all(map(isfinite, obj)):
        out.append("[" + inner + ("," + inner).join(map(float.__repr__, obj)) + newline + "]")
        return  # a vector: its floats written in C
    first = "[" + inner
    for value in obj:
        out.append(first)
        first = "," + inner
        text = leaf(value)
        if text is None:
            dump(value, out, inner)
        else:
            out.append(text)
    out.append(newline + "]")


def json_key(key) -> str:
    """A dict key that is no str, as json.dumps turns it into one."""
    if isinstance(key, float) or key is True or key is False or key is None:
        return leaf(key)
    if isinstance(key, int):
        return int.__repr__(key)
    raise UnwrittenError


def colour_list(c) -> list[float]:
    return [float(x) for x in c]


def put(target: dict, exact_target: dict, key: str, value) -> None:
    """A value's float64s under ``key``, its exact form (sympy syntax) under the same key."""
    target[key] = None if value is None else value.decimal
    if value is not None and value.exact_code is not None:
        exact_target[key] = (
            value.exact_code if isinstance(value.exact_code, str) else list(value.exact_code)
        )
    elif value is not None and value.exact_digits is not None:  # too long to write: its size
        target.setdefault("exact_digits", {})[key] = value.exact_digits


def step_object(step) -> dict:
    obj = {"key": step.key, "light": step.light, "title": step.title, "formula": formula(step)}
    if step.skipped is not None:
        obj["skipped"] = step.skipped
        return obj
    obj["inputs"] = inputs(step)
    obj["args"] = {
        a.name: {"symbol": a.symbol, "value": a.value.decimal, "text": a.value.text}
        | ({"exact": a.value.exact_code} if a.value.exact_code is not None else {})
        | ({"exact_digits": a.value.exact_digits} if a.value.exact_digits is not None else {})
        for a in step.args
    }
    obj["value"] = step.value.decimal
    obj["text"] = step.value.text
    if step.value.exact is not None:
        obj["exact"] = step.value.exact
    elif step.value.exact_digits is not None:
        obj["exact_digits"] = step.value.exact_digits
    if step.value.error is not None:
        obj["error"] = step.value.error
    obj["rounded"] = step.value.rounded
    obj["notes"] = list(step.notes)
    return obj


def with_shadows(obj: dict, problem) -> dict:
    """The point's plan knows no occluders; a picture with them calls for shadows."""
    if problem.occluders and "shadow" not in obj.get("effects", []):
        obj["effects"] = [*obj.get("effects", []), "shadow"]
        obj.get("skipped", {}).pop("shadow", None)
    return obj


def with_checks(obj: dict, checks: dict, expected: dict) -> dict:
    """The picture's [expected] checks (peak, darkest, brightest) in place of the point's."""
    obj.pop("expected", None)
    obj.pop("matches_expected", None)
    if checks:
        obj["expected"] = expected
        obj["matches_expected"] = all(checks.values())
    return obj


def pixel_object(px, model: str) -> dict:
    spec = "R_dot_V" if model == "phong" else "N_dot_H"
    return {
        "pixel": [px.row, px.col],
        "P": list(px.P),
        "N_hat": list(px.N_hat),
        "N_dot_L": list(px.N_dot_L),
        spec: list(px.R_dot_V),
        "I_unclamped": list(px.I_unclamped),
        "I": list(px.I),
        "ties": px.ties,  # the pixels as dark (or bright), this one the most central of them
    }


class JsonPrinter(Printer, HomeworkJson, TablesJson, PipelineJson):
    """The json printer: one ``_print_<Record>`` method per record it prints."""

    format = "json"

    def doprint(self, record) -> str:
        """The JSON document of the record (a class report streams its own: see
        :func:`phongcalc.printers.homework.batch_json`)."""
        obj = self.object(record)
        if isinstance(obj, str):
            return obj
        return json_text(dumped(obj)) + "\n"

    def object(self, record):
        """The record's JSON value (a dict or a list), for a document or another value."""
        return Printer.doprint(self, record)

    def _print_Outcomes(self, outcomes) -> list:
        return [self.object(o) for o in outcomes]

    def _print_Failure(self, failure) -> dict:
        return {"file": failure.file, "error": failure.error}

    def _print_Derivation(self, out) -> dict:
        """The JSON contract of the core issue, extended with the plan, steps and errors."""
        obj: dict = {
            "file": out.file,
            "title": out.title,
            "model": out.model,
            "precision": out.precision,
        }
        exact: dict = {}
        put(obj, exact, "N_hat", out.value("N_hat"))
        put(obj, exact, "V_hat", out.value("V_hat"))
        lights = []
        light_indices = sorted({s.light for s in out.steps if s.light is not None})
        skipped_lights: dict = {}  # light → why it was dropped (its first "light" step)
        for s in out.steps:
            if s.key == "light" and s.light is not None:
                skipped_lights.setdefault(s.light, s.skipped)
        for i in light_indices:
            entry, entry_exact = {"index": i}, {}
            dropped = skipped_lights.get(i)
            if dropped:
                entry["skipped"] = dropped
            for key in LIGHT_KEYS:
                if key in ("R_hat", "R_dot_V") and out.model != "phong":
                    continue
                if key in ("H_hat", "N_dot_H") and out.model == "phong":
                    continue
                value = out.value(key, i)
                if value is None and key in ("distance", "attenuation", "spot"):
                    continue
                put(entry, entry_exact, key, value)
            if entry["diffuse"] is None and not dropped:
                entry["diffuse"] = [0.0, 0.0, 0.0]
            if entry["specular"] is None and not dropped:
                entry["specular"] = [0.0, 0.0, 0.0]
            if entry_exact:
                entry["exact"] = entry_exact
            lights.append(entry)
        obj["lights"] = lights
        put(obj, exact, "ambient", out.value("ambient"))
        if obj["ambient"] is None:
            obj["ambient"] = [0.0, 0.0, 0.0]
        for key in ("diffuse", "specular"):
            parts = [s.value.decimal for s in out.steps if s.key == key and s.value is not None]
            obj[key] = [sum(p[c] for p in parts) for c in range(3)]
        put(obj, exact, "I_unclamped", out.value("I_unclamped"))
        put(obj, exact, "I", out.value("I"))
        if exact:
            obj["exact"] = exact
        obj["effects"] = list(out.effects)
        obj["skipped"] = dict(out.skipped)
        obj["plan"] = list(out.plan)
        if out.checks:
            obj["expected"] = {k: list(v) for k, v in out.expected.items()}
            obj["matches_expected"] = all(out.checks.values())
        errors = {
            s.key if s.light is None else f"lights[{s.light}].{s.key}": s.value.error
            for s in out.steps
            if s.value is not None and s.value.error is not None
        }
        if errors:
            obj["errors"] = errors
        obj["warnings"] = list(out.warnings)
        if out.notes:
            obj["notes"] = list(out.notes)
        if (transform := transform_object(out)) is not None:  # [transform]: eye space
            obj["transform"] = transform
        obj["steps"] = [step_object(s) for s in out.steps]
        return obj

    def _print_SweepAnswer(self, answer) -> dict:
        p, run = answer.problem, answer.run
        obj = with_shadows(self.object(answer.point_derivation()), p)
        k, unclamped, clamped = answer.peak()
        obj["kind"] = "sweep"
        obj["sweep"] = {
            "precision": run.precision,
            "from": colour_list(p.sweep.start),
            "to": colour_list(p.sweep.stop),
            "steps": len(run.s),
            "axis": run.axis,
            "key_points": [
                {"name": kp.name, "x": kp.x, "value": kp.value, "until": kp.until,
                 "text": kp.text}
                for kp in answer.points
            ],
            "peak": {
                "x": float(run.x[k]),
                "P": colour_list(run.P[k]),
                "I_unclamped": colour_list(unclamped),
                "I": colour_list(clamped),
            },
        }
        obj["derivations"] = [{"at": label, **self.object(d)} for label, d in answer.derivations()]
        return with_checks(obj, answer.checks, answer.expected)

    def _print_SphereAnswer(self, answer) -> dict:
        p = answer.problem
        obj = with_shadows(self.object(answer.point_derivation()), p)
        obj["kind"] = "sphere"
        sphere = p.sphere
        obj["sphere"] = {
            "center": colour_list(sphere.center),
            "radius": float(sphere.radius),
            "size": answer.size,
            "precision": answer.precision,
            "view": "orthographic" if p.eye is None else "perspective",
        }
        obj["darkest"] = pixel_object(answer.darkest, p.model)
        obj["brightest"] = pixel_object(answer.brightest, p.model)
        obj["analytic"] = {
            name: {
                "I_unclamped": list(a.I_unclamped),
                "I": list(a.I),
                "reachable": a.reachable,
                "reached": a.reached,
                "why": a.why,
            }
            for name, _, a in answer.rows()
        }
        obj["derivations"] = [{"at": label, **self.object(d)} for label, d in answer.derivations()]
        return with_checks(obj, answer.checks, answer.expected)

    def _print_Listing(self, listing) -> dict:
        return {
            "folder": listing.folder,
            "bundled": listing.bundled,
            "problems": [
                {
                    "file": r.file,
                    "title": r.title,
                    "source": r.source,
                    "kind": r.kind,
                    "expected_I": list(r.expected) if r.expected else None,
                    "I": list(r.I) if r.I is not None else None,
                }
                | ({"error": r.error} if r.error is not None else {})
                for r in listing.rows
            ],
        }
