"""replicate all's plan (replicate/batch.py): every figure exactly once, the ledger last in the
parent with each of its own computations in one job. (That figures made on worker processes
are byte-identical to those made one after another: tests/test_compare.py.)"""

from replicate.batch import LEDGER, PLAN, plan
from replicate.ledger.sources import STUDIES
from replicate.registry import registry


def test_the_plan_runs_every_figure_once_and_every_ledger_computation():
    names = [s.name for s in registry()]
    jobs = plan(names)
    figures = [n for j in jobs for n in j.specs]
    assert sorted(figures) == sorted(n for n in names if n != LEDGER)  # the ledger: last, here
    studies = [k for j in jobs for k in j.studies]
    assert sorted(studies) == sorted(STUDIES)
    for j in jobs:  # a job's studies are in the order they depend on one another
        assert list(j.studies) == [k for k in STUDIES if k in j.studies]
    assert all(j.specs or j.studies for j in PLAN)


def test_a_subset_plans_only_its_figures():
    jobs = plan(["fig2", "fig8", "fig9"])
    assert [j.specs for j in jobs] == [("fig8",), ("fig2",), ("fig9",)]
    assert not any(j.studies for j in jobs)  # no ledger, none of its computations
