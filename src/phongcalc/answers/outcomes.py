"""What ``solve`` answers for several files: a list of outcomes, and a file that failed.

Both are records for the printers (:mod:`phongcalc.printers`): :class:`Outcomes` holds a
derivation, a sweep's or a sphere's answer or a :class:`Failure` per file, in the order given.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Failure:
    """A file that could not be solved, with its one-line message."""

    file: str
    error: str


@dataclass(frozen=True)
class Outcomes:
    """The outcomes of one ``solve`` run, one per file (a Derivation, SweepAnswer,
    SphereAnswer or Failure)."""

    items: tuple = field(default_factory=tuple)

    def __iter__(self):
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)
