"""The project's own findings: results the paper does not claim, read from the outputs.

The barrier in k_BT (the paper computes no barrier: its "energy landscape" is E plotted against
a parameter), each model's first variation, the cusp where the published folds are born, the
AUTO-07p cross-check, the domain-size sensitivity, the Derenyi plateau, the lambda-tilde
scaling, the Maxwell point, what the two brackets of Fig 6 imply for kappa, and, where
``replicate thermal`` has run, its verdict (10-90 % width against the bistable window, sigma_l
against the dome-tube distance, the Maxwell-point barrier, the kappa for 10 and 20 kBT). One
:class:`Finding` per (finding, model), the table ``data/findings.csv`` (:data:`COLUMNS`); the
claims table holds none of them.

A finding whose output is absent (``replicate crosscheck`` needs AUTO-07p; the ledger never
makes the optional outputs) says so in its value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pandas as pd

from .. import paper
from ..model import Params
from .evidence import Missing
from .judge import MODELS
from .sources import Reader, Sources, flag

COLUMNS = ("finding_id", "finding", "model", "value", "evidence")


@dataclass(frozen=True)
class Finding:
    """One result of the project's own, for one model (``both`` when model-independent)."""

    finding_id: str
    finding: str
    model: str
    value: str
    evidence: tuple[str, ...] = ()


FindingFn = Callable[[Sources], list[Finding]]
FINDINGS: list[tuple[str, str, FindingFn]] = []


def finding(finding_id: str, what: str) -> Callable[[FindingFn], FindingFn]:
    """Register a function that makes the rows of one finding."""

    def register(fn: FindingFn) -> FindingFn:
        if any(fid == finding_id for fid, _, _ in FINDINGS):
            raise ValueError(f"finding {finding_id!r} registered twice")
        FINDINGS.append((finding_id, what, fn))
        return fn

    return register


def per_model(finding_id: str, what: str, read: Callable[[Reader], str],
              models: tuple[str, ...] = MODELS) -> FindingFn:
    """A finding read once per model with a :class:`Reader` (its evidence recorded)."""

    def fn(src: Sources) -> list[Finding]:
        out = []
        for m in models:
            r = Reader(src, m)
            try:
                value = read(r)
            except Missing as exc:
                value = f"not available: {exc}"
            out.append(Finding(finding_id, what, m, value, tuple(r.evidence)))
        return out

    return fn


def _register(finding_id: str, what: str, read: Callable[[Reader], str],
              models: tuple[str, ...] = MODELS) -> None:
    finding(finding_id, what)(per_model(finding_id, what, read, models))


def _first_variation(r: Reader) -> str:
    fv = r.json("models", f"models/{r.model}/first_variation_max_relative")
    return (f"relative first variation {fv['min']:.2g} ... {fv['max']:.2g} along the model's "
            "curves (0 for an equilibrium of the energy)")


def _barriers(r: Reader) -> str:
    cols = ["kappa_pN_nm", "lambda0_pN_per_nm", "barrier_dome_saddle_kBT",
            "barrier_tube_saddle_kBT"]
    b = r.csv("landscape", "barriers", cols, "every sampled lambda0, per kappa")
    largest = {float(k): float(g[cols[2:]].to_numpy().max()) for k, g in b.groupby(cols[0])}
    text = ", ".join(f"{v:.2g} kBT at kappa {k:g} pN nm" for k, v in
                     sorted(largest.items(), reverse=True))
    return (f"largest barrier across the bistable window {text} (coat 37,700 nm^2, D0 0.015); "
            "a hysteresis that thermal fluctuations do not wash out needs >= ~10 kBT")


def _maxwell(r: Reader) -> str:
    rec = r.json("models", f"models/{r.model}/transition_lambda0_at_kappa_168")
    if not rec.get("bistable"):
        return "no bistable window (no fold) at kappa 168, D0 0.015"
    lo, hi = rec["bistable"]
    return (f"bistable for lambda0 {lo:.5g}-{hi:.5g} pN/nm at kappa 168, D0 0.015; equal grand "
            f"potential (Maxwell point) at {rec['maxwell']:.5g}")


def _cusp(r: Reader) -> str:
    if r.published:
        cusp = r.src.published_cusp()
        found = r.computed("cusp_published/cusps")
        return (f"the lambda0 folds at kappa 168, coat 37,700 are born at the cusp D0 "
                f"{found[0]['d0_per_nm']:.7g} 1/nm (lambda0 {found[0]['lambda0_pN_per_nm']:.5g})"
                if found else f"no cusp in D0 0.015-0.017 ({cusp.get('message', '')})")
    r.src.fold_curves()
    cusps = r.computed("fold_curves/lambda0_d0/cusps")
    return ("no cusp: the lambda0 curve folds at every D0 in 0.01-0.02 1/nm (kappa 42, coat "
            "37,700)" if not cusps else f"cusp at D0 {cusps[0]['d0_per_nm']:.6g} 1/nm")


def _crosscheck(r: Reader) -> str:
    t = r.csv("crosscheck", "", ["model", "rel_diff", "agrees"], f"model == '{r.model}'")
    t = t[t["model"] == r.model]
    if t.empty:
        raise Missing(f"no {r.model} case in data/crosscheck.csv")
    agree = flag(t["agrees"])
    return (f"AUTO-07p's limit points agree with the project's folds to "
            f"{t['rel_diff'].max():.2g} relative ({int(agree.sum())} of {len(t)} cases agree)")


def _domain(r: Reader) -> str:
    t = r.src.domain()
    r.table("domain", ["model", "state", "relchange_length_per_doubling"],
            f"model == '{r.model}'")
    t = t[t["model"] == r.model]
    return "tube length per doubling of the 1e6 nm^2 domain: " + ", ".join(
        f"{s} {v:+.2%}" for s, v in zip(t["state"], t["relchange_length_per_doubling"],
                                       strict=True))


def _derenyi(r: Reader) -> str:
    # data/landscape.json is the variational run, its Derenyi check covers both models
    recs = Reader(r.src, "variational", r.evidence).json(
        "landscape", f"derenyi[model={r.model}]", many=True)
    dev = [d["relative_to_tube_tension"] for d in recs]
    return (f"a bare membrane pulled into a tube: force / 2 pi sqrt(2 kappa lambda_tube) - 1 = "
            f"{min(dev):+.2g} ... {max(dev):+.2g} (the tension the tube feels)")


def _scaling(r: Reader) -> str:
    spread = r.json("fig6", "lambda_tilde_of_transitions/relative_spread")
    return (f"kappa and lambda0 enter only through lambda0 R0^2 / kappa: the transitions of "
            f"Fig 6's curves agree in it to {spread:.1e} (relative)")


def _accuracy(r: Reader) -> str:
    t = r.csv("accuracy", "", ["tol", "n_initial", "relerr_length_nm", "relerr_radius_nm",
                               "relerr_energy_pN_nm"])
    err = t[["relerr_length_nm", "relerr_radius_nm", "relerr_energy_pN_nm"]].max(axis=1)
    by_tol = err.groupby(t["tol"]).max()
    return "largest relative error of l, R, E against tol 1e-8: " + ", ".join(
        f"{e:.1e} at tol {tol:g}" for tol, e in by_tol.sort_index(ascending=False).items()
        if tol in (1e-3, 1e-4))


def _radius_tension(r: Reader) -> str:
    dev = {k: r.json("fig5", f"radius_deviation/{k}/within_curve_std") for k in
           ("boundary", "tube")}
    return (f"the tubes' radius follows sqrt(kappa / 2 lambda_eff) with lambda_eff from the "
            f"tension inside the tube: within-curve std of R/R_theory - 1 {dev['tube']:.2g}, "
            f"against {dev['boundary']:.2g} with lambda0")


def _thermal(r: Reader, key: str) -> float:
    """One number of data/thermal.json's verdict (``replicate thermal``, at 310 K)."""
    return float(r.json("thermal", f"verdict/{key}"))


def _thermal_width(r: Reader) -> str:
    parts = [f"kappa {k}: {_thermal(r, f'kappa{k}_width_10_90_pN_per_nm'):.3g} pN/nm, "
             f"{_thermal(r, f'kappa{k}_width_10_90_over_window'):.2f} x the bistable window "
             f"{_thermal(r, f'kappa{k}_window_width_pN_per_nm'):.3g}" for k in (168, 42)]
    return "the tube-side probability goes from 10 % to 90 % over lambda0 " + "; ".join(parts)


def _thermal_sigma(r: Reader) -> str:
    d = _thermal(r, "maxwell_dome_tube_distance_nm")
    parts = [f"kappa {k}: dome {_thermal(r, f'kappa{k}_maxwell_dome_std_length_nm'):.1f}, tube "
             f"{_thermal(r, f'kappa{k}_maxwell_tube_std_length_nm'):.1f} nm (distance / "
             f"(sigma_dome + sigma_tube) "
             f"{_thermal(r, f'kappa{k}_maxwell_distance_over_sigma_sum'):.2f})"
             for k in (168, 42)]
    return f"at the Maxwell point sigma_l against the dome-tube distance {d:.1f} nm: " + \
        "; ".join(parts)


def _thermal_barrier(r: Reader) -> str:
    parts = [f"kappa {k}: {_thermal(r, f'kappa{k}_maxwell_barrier_dome_saddle_kBT'):.2f} kBT "
             f"(largest in the window {_thermal(r, f'kappa{k}_largest_barrier_kBT'):.2f})"
             for k in (168, 42)]
    return "the barrier at the Maxwell point (310 K): " + "; ".join(parts)


def _thermal_kappa(r: Reader) -> str:
    return ("the largest barrier reaches 10 / 20 kBT at kappa "
            f"{_thermal(r, 'kappa_largest_barrier_10_kBT_pN_nm'):.0f} / "
            f"{_thermal(r, 'kappa_largest_barrier_20_kBT_pN_nm'):.0f} pN nm, the Maxwell-point "
            f"barrier at {_thermal(r, 'kappa_maxwell_barrier_10_kBT_pN_nm'):.0f} / "
            f"{_thermal(r, 'kappa_maxwell_barrier_20_kBT_pN_nm'):.0f} (barriers scale with kappa "
            "at equal lambda0 R0^2 / kappa; Table 2 ends at 336)")


def bracket_kappa_range() -> tuple[float, float]:
    """The kappa (pN nm) for which the paper's lambda0 bracket (376) and its kappa bracket at
    lambda0 0.01 (382) overlap in lambda0 R0^2 / kappa, the only way the two enter."""
    r0 = Params().r0
    k_lo, k_hi = paper.KAPPA_BRACKET
    lt = (0.01 * r0**2 / k_hi, 0.01 * r0**2 / k_lo)  # the kappa bracket in lambda-tilde
    lam_lo, lam_hi = paper.LAMBDA0_BRACKET
    return lam_lo * r0**2 / lt[1], lam_hi * r0**2 / lt[0]


@finding("brackets-kappa", "the paper's two brackets of Fig 6 as one transition")
def _brackets(src: Sources) -> list[Finding]:
    lo, hi = src.record("bracket_kappa_range_pN_nm", list(bracket_kappa_range()))
    return [Finding("brackets-kappa", "the paper's two brackets of Fig 6 as one transition",
                    "both", f"the lambda0 bracket 0.017-0.023 pN/nm (376) is the kappa bracket "
                    f"77.7-88.2 pN nm at lambda0 0.01 (382) for kappa {lo:.0f}-{hi:.0f} pN nm "
                    "only (lambda-tilde scaling): the paper's unstated kappa lies there (168)",
                    ("data/claims.json: computed/bracket_kappa_range_pN_nm",))]


_register("first-variation", "first variation of the paper's energy", _first_variation)
_register("barrier-kbt", "the snapthrough's energy barrier", _barriers, ("variational",))
_register("maxwell-point", "bistable window and Maxwell point", _maxwell)
_register("cusp", "where the lambda0 folds are born", _cusp)
_register("auto07p", "AUTO-07p cross-check of the folds", _crosscheck)
_register("domain-size", "domain-size sensitivity", _domain)
_register("derenyi", "Derenyi check of the pulled bare membrane", _derenyi)
_register("lambda-tilde-scaling", "the lambda-tilde scaling", _scaling, ("published",))
_register("radius-tube-tension", "the radius and the tension inside the tube", _radius_tension,
          ("published",))
_register("accuracy", "numerical accuracy", _accuracy, ("published",))
_register("thermal-width", "how wide thermal fluctuations smear the snapthrough",
          _thermal_width, ("variational",))
_register("thermal-sigma", "the thermal spread of the tube length at dome and tube",
          _thermal_sigma, ("variational",))
_register("thermal-maxwell-barrier", "the barrier where dome and tube are equally likely",
          _thermal_barrier, ("variational",))
_register("thermal-kappa", "the rigidity that a hysteresis outliving fluctuations needs",
          _thermal_kappa, ("variational",))


def find_all(src: Sources) -> pd.DataFrame:
    """Every finding's rows (:data:`COLUMNS`), in registration order."""
    rows = [f for _, _, fn in FINDINGS for f in fn(src)]
    return pd.DataFrame([{"finding_id": f.finding_id, "finding": f.finding, "model": f.model,
                          "value": f.value, "evidence": " ; ".join(f.evidence) or "-"}
                         for f in rows], columns=list(COLUMNS))


__all__ = ["COLUMNS", "Finding", "FINDINGS", "finding", "bracket_kappa_range", "find_all"]
