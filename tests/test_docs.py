"""The documents that quote generated numbers quote the committed ones."""

from pathlib import Path

from replicate.commands.crosscheck import table_markdown
from replicate.output import read_csv_text

ROOT = Path(__file__).resolve().parents[1]


def _block(text: str, name: str) -> str:
    start, end = f"<!-- {name}:start -->\n", f"\n<!-- {name}:end -->"
    assert start in text and end in text, f"no {name} markers"
    return text.split(start, 1)[1].split(end, 1)[0]


def test_the_crosscheck_table_of_the_docs_is_the_committed_one():
    """docs/computing.md quotes data/crosscheck.csv as `replicate crosscheck` prints it
    (regenerate the block from the command's final lines)."""
    table = table_markdown(read_csv_text((ROOT / "data" / "crosscheck.csv").read_text()))
    assert _block((ROOT / "docs" / "computing.md").read_text(), "crosscheck") == table
