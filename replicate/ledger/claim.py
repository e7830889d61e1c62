"""What one catalogue entry is: a statement of the paper, where it stands, what it claims.

A :class:`Claim` is data, checked when it is made: its kind, a paper value that fits the kind,
the lines of ``paper.tex`` it stands on, and the terms those lines must contain (checked
against the source by ``tests/test_claims.py`` where the source is at hand). The verdict
rules live in :mod:`replicate.ledger.rules`, the readings that apply them in
:mod:`replicate.ledger.readings`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

#: The kinds of check a claim asks for, and the form of ``paper_value`` each takes.
KINDS: dict[str, str] = {
    "bracket": "(lo, hi): the project's value lies in [lo, hi]",
    "number": "a float: the project's value equals it within a tolerance the rule states",
    "trend": "'increasing' / 'decreasing': the quantity is monotone along each named curve",
    "fold": "'fold': the curve has a fold pair (a discontinuity of a natural sweep)",
    "continuous": "'continuous': the curve does not fold (a smooth change, possibly steep)",
    "collapse": "'one curve': curves for different parameters fall on one curve",
    "qualitative": "a short statement that the explicit rule of the reading checks",
    "inconsistency": "two statements of the paper that cannot both hold: each is judged, the "
                     "verdict says how many hold and the value which side the data take",
    "not_testable": "a statement of no checkable kind (biology, method): the reason says why",
}
TREND_VALUES = ("increasing", "decreasing")
#: Where in the paper, in reading order (the README and the figure group by it).
FIGURES = ("Title", "Abstract", "Significance", "Introduction", "Table 2", "Fig 2", "Methods",
           "Fig 3", "Fig 4", "Results", "Fig 5", "Scaling theory", "Fig 6", "Fig 7", "Fig S1",
           "Fig 8", "Discussion")
#: The paper's last line (paper.tex has 749 lines).
LAST_LINE = 749

PaperValue = float | tuple[float, float] | str

_LINES = re.compile(r"^\d+(-\d+)?(;\d+(-\d+)?)*$")


def line_ranges(text: str) -> tuple[tuple[int, int], ...]:
    """``"269-270;274"`` as ((269, 270), (274, 274)); ValueError if malformed."""
    if not _LINES.match(text):
        raise ValueError(f"paper_lines {text!r} is not like '269-270;274'")
    out = []
    for part in text.split(";"):
        lo, _, hi = part.partition("-")
        a, b = int(lo), int(hi or lo)
        if not 1 <= a <= b <= LAST_LINE:
            raise ValueError(f"paper_lines {text!r}: {part} is not a range of lines 1-{LAST_LINE}")
        out.append((a, b))
    return tuple(out)


@dataclass(frozen=True)
class Claim:
    """One statement of the paper, as the project reads it.

    Attributes:
        claim_id: stable identifier, ``<where>-<what>``.
        figure: where in the paper (one of :data:`FIGURES`).
        paper_lines: the lines of paper.tex it stands on, ``"269-270;274"``.
        claim: the statement, paraphrased in the project's words.
        paper_value: the paper's value in the form its kind takes (:data:`KINDS`).
        kind: one of :data:`KINDS`.
        terms: words or numbers each cited range contains (as written in the source,
            case-insensitive): the check that the lines are the right ones.
        conditions: what the paper says the statement holds for (panels, parameters, "for
            all kappa"), with its lines.
        chosen: the parameters the paper leaves unstated and the project chose, and why.
        quantity: the quantity judged (CSV column names where they exist).
        untestable: why the outputs cannot judge it ('' for a judged claim). A judged claim
            has exactly one reading; an untestable one has none.
        note: the rule its reading applies and the caveats.
    """

    claim_id: str
    figure: str
    paper_lines: str
    claim: str
    paper_value: PaperValue
    kind: str
    terms: tuple[str, ...]
    conditions: str = ""
    chosen: str = ""
    quantity: str = ""
    untestable: str = ""
    note: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"{self.claim_id}: kind {self.kind!r} not in {tuple(KINDS)}")
        if self.figure not in FIGURES:
            raise ValueError(f"{self.claim_id}: figure {self.figure!r} not in {FIGURES}")
        line_ranges(self.paper_lines)
        v = self.paper_value
        ok = {
            "bracket": isinstance(v, tuple) and len(v) == 2 and v[0] <= v[1],
            "number": isinstance(v, float),
            "trend": v in TREND_VALUES,
            "fold": v == "fold",
            "continuous": v == "continuous",
            "collapse": v == "one curve",
            "qualitative": isinstance(v, str) and bool(v),
            "inconsistency": isinstance(v, str) and " vs " in v,
            "not_testable": isinstance(v, str),
        }[self.kind]
        if not ok:
            raise ValueError(f"{self.claim_id}: paper_value {v!r} does not fit kind {self.kind!r}")
        if not self.terms:
            raise ValueError(f"{self.claim_id}: no terms to find in the cited lines")
        if self.kind == "not_testable" and not self.untestable:
            raise ValueError(f"{self.claim_id}: a not_testable claim says why (untestable)")

    @property
    def judged(self) -> bool:
        """Whether the outputs can judge it (then it has exactly one reading)."""
        return not self.untestable

    @property
    def lines(self) -> tuple[tuple[int, int], ...]:
        return line_ranges(self.paper_lines)

    def paper_value_text(self) -> str:
        """The paper's value as the ledger prints it, with its conditions."""
        v = self.paper_value
        text = f"[{v[0]:g}, {v[1]:g}]" if isinstance(v, tuple) else \
            f"{v:g}" if isinstance(v, float) else str(v) or "-"
        return f"{text} ({self.conditions})" if self.conditions else text


@dataclass(frozen=True)
class Typo:
    """A slip in the paper's text that changes what it says (units, panels, equation factors).

    Attributes:
        lines: where (``paper_lines`` form); printed: what the source has; meant: what it means
            (from the context the note gives); note: why, and whether it changes a result.
    """

    lines: str
    printed: str
    meant: str
    note: str

    def __post_init__(self) -> None:
        line_ranges(self.lines)


@dataclass(frozen=True)
class Unclaimed:
    """Lines of the paper read and holding no statement the project can check, and why."""

    lines: str
    what: str
    why: str

    def __post_init__(self) -> None:
        line_ranges(self.lines)


@dataclass(frozen=True)
class FigureParameters:
    """What a figure's parameters are: those the paper states (with lines) and those the
    project chose where it does not (and why)."""

    figure: str
    stated: str
    chosen: str


__all__ = ["KINDS", "TREND_VALUES", "FIGURES", "LAST_LINE", "PaperValue", "line_ranges",
           "Claim", "Typo", "Unclaimed", "FigureParameters"]
