"""The replication ledger: every statement of the paper, judged for each model from the outputs.

The catalogue (:mod:`.catalog`: what the paper states, cited by its lines) and the readings
(:mod:`.readings`: per claim, the values of one model and one rule of :mod:`.rules`) are one
registry, checked when this package is imported (:func:`.judge.check_registry`): a judged claim
without a reading, or a reading without one, is an error. :mod:`.sources` reads the outputs
(and records the evidence of every read, :mod:`.evidence`), :mod:`.judge` makes the table,
:mod:`.findings` the project's own results apart from the paper's, :mod:`.render` the Markdown.
The computations no figure makes live in :mod:`replicate.studies`; the paper's numbers in
:mod:`replicate.paper`. The command is :mod:`replicate.commands.claims`.
"""

from __future__ import annotations

from .catalog import CLAIMS, FIGURE_PARAMETERS, TYPOS, UNCLAIMED, by_id
from .claim import FIGURES, KINDS, Claim
from .evidence import Missing, evidence_exists, resolve
from .findings import FINDINGS, find_all
from .judge import COLUMNS, HEADLINE, MODELS, RegistryError, check_registry, counts, judge_all
from .readings import READINGS
from .render import (
    README_END,
    README_START,
    claims_markdown,
    docs_markdown,
    readme_block,
    readme_section,
    with_readme_section,
)
from .rules import NOT_TESTABLE, THRESHOLDS, TREND_NOISE, VERDICTS
from .sources import Reader, Sources

check_registry(CLAIMS, READINGS)

__all__ = ["CLAIMS", "FIGURE_PARAMETERS", "TYPOS", "UNCLAIMED", "by_id", "FIGURES", "KINDS",
           "Claim", "Missing", "evidence_exists", "resolve", "FINDINGS", "find_all", "COLUMNS",
           "HEADLINE", "MODELS", "RegistryError", "check_registry", "counts", "judge_all",
           "READINGS", "README_END", "README_START", "claims_markdown", "docs_markdown",
           "readme_block", "readme_section", "with_readme_section", "NOT_TESTABLE",
           "THRESHOLDS", "TREND_NOISE", "VERDICTS", "Reader", "Sources"]
