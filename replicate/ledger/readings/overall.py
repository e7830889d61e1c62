"""Readings of the paper's general statements (abstract, introduction, significance, methods):
each gathers the figure readings it rests on or reads the model comparison and the domain
study.
"""

from __future__ import annotations

from ... import paper
from ...pulling import KBT_PN_NM
from ..rules import Judgement, checks, fold, number, threshold
from ..sources import Reader
from . import reading
from .transitions import coats, folds, lags, one_series, series


def _named_transitions(r: Reader) -> list[tuple[str, bool]]:
    """Whether each transition the paper reports folds: lambda0 at kappa 168 (Fig 6 b), kappa
    at lambda0 0.01 (Fig 6 e), D0 at kappa 42 (Fig 7 b), coat area at D0 0.017 (Fig 7 e),
    lambda0 at D0 0.017 and kappa 168 (Fig S1, its first coat)."""
    return [("lambda0 (Fig 6 b)", folds(one_series(r, "fig6", "bc", 168.0))),
            ("kappa (Fig 6 e)", folds(one_series(r, "fig6", "ef", 0.01))),
            ("D0 (Fig 7 b)", folds(one_series(r, "fig7", "bc", 42.0))),
            ("coat area (Fig 7 e)", folds(one_series(r, "fig7", "ef", 0.017))),
            ("lambda0 at D0 0.017 (Fig S1)", coats(r)[0].get("fold_pair") is not None)]


@reading("abs-abrupt-dome-to-tube")
def _abrupt(r: Reader) -> tuple[str, Judgement]:
    items = _named_transitions(r)
    return (", ".join(f"{k}: {'fold' if v else 'no fold'}" for k, v in items),
            fold([v for _, v in items], "of the paper's transitions"))


@reading("abs-depends-on-parameters")
def _depends(r: Reader) -> tuple[str, Judgement]:
    items = [("coat area", any(folds(s) for s in series(r, "fig7", "ef"))),
             ("kappa", any(folds(s) for s in series(r, "fig6", "ef"))),
             ("D0", any(folds(s) for s in series(r, "fig7", "bc")))]
    return (", ".join(f"{k}: {'folds' if v else 'no fold'}" for k, v in items),
            fold([v for _, v in items], "parameters whose curves"))


@reading("intro-tension-and-rigidity")
def _tension_rigidity(r: Reader) -> tuple[str, Judgement]:
    lam = any(folds(s) for s in series(r, "fig6", "bc")) or \
        any(c.get("fold_pair") is not None for c in coats(r))
    items = [("lambda0", lam), ("kappa", any(folds(s) for s in series(r, "fig6", "ef")))]
    return (", ".join(f"{k}: {'folds' if v else 'no fold'}" for k, v in items),
            fold([v for _, v in items], "parameters whose curves"))


def first_variation(r: Reader) -> dict:
    """The relative first variation of the reader's model along its curves (min, max)."""
    return r.json("models", f"models/{r.model}/first_variation_max_relative")


@reading("abs-snapthrough-instability")
def _instability(r: Reader) -> tuple[str, Judgement]:
    pair = any(c.get("fold_pair") is not None and dl >= threshold("two_solutions_nm")
               for c, dl in lags(r))
    fv = float(first_variation(r)["max"])
    return (f"fold pair with hysteresis: {'yes' if pair else 'no'}; first variation <= "
            f"{fv:.2g}",
            checks([("a fold pair with hysteresis", pair),
                    ("states are equilibria of the energy, so stability has a meaning",
                     fv <= threshold("first_variation"))]))


@reading("sig-energy-minimising-shapes")
def _energy_minimising(r: Reader) -> tuple[str, Judgement]:
    fv = first_variation(r)
    return (f"relative first variation {fv['min']:.2g} ... {fv['max']:.2g}",
            number([float(fv["max"])], 0.0, threshold("first_variation"), "models"))


@reading("methods-printed-equations")
def _printed(r: Reader) -> tuple[str, Judgement]:
    f_l = float(r.json("models", f"models/{r.model}/f_L"))
    named = []
    for which, limits in (("lambda0", paper.LAMBDA0_BRACKET), ("kappa", paper.KAPPA_BRACKET)):
        key = {"lambda0": "transition_lambda0_at_kappa_168",
               "kappa": "transition_kappa_at_lambda0_0.01"}[which]
        value = float(r.json("models", f"models/{r.model}/{key}/value"))
        meets = limits[0] <= value <= limits[1]
        expect = f_l == 1.0  # the claim: f_L = 1 meets the brackets, any other f_L misses them
        named.append((f"f_L = {f_l:g} {'meets' if expect else 'misses'} the {which} bracket",
                      meets == expect))
    return f"f_L = {f_l:g}", checks(named)


@reading("methods-domain-size")
def _domain(r: Reader) -> tuple[str, Judgement]:
    t = r.src.domain()
    r.table("domain", ["model", "state", "relchange_length_per_doubling"],
            f"model == '{r.model}'")
    t = t[t["model"] == r.model]
    ch = dict(zip(t["state"], t["relchange_length_per_doubling"], strict=True))
    return (", ".join(f"{s} {v:+.2%}" for s, v in ch.items()) + " per doubling",
            number(list(ch.values()), 0.0, threshold("domain_size"), "states"))


@reading("fig3-kappa-kbt")
def _kbt(r: Reader) -> tuple[str, Judgement]:
    r.src.record("constants", {"kBT_pN_nm": KBT_PN_NM})
    kbt = r.computed("constants/kBT_pN_nm")
    ratio = 42.0 / kbt
    return (f"42 pN nm = {ratio:.2f} kBT (kBT {kbt:g} pN nm)",
            number([ratio], paper.KAPPA_42_IN_KBT, threshold("approximately"), "values",
                   relative=True))


__all__ = ["first_variation"]
