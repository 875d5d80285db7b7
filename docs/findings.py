"""Write docs/findings.md from the committed rows of docs/measurements/: per paper finding and
model, the paper's statement, this project's number with its n, interval, test and verdict,
and the command that reproduces it (from docs/measurements/index.csv).

python docs/findings.py            rewrite docs/findings.md
python docs/findings.py --check    exit 1 if docs/findings.md is not what the rows give
"""

import csv
import math
import sys
from pathlib import Path

from scipy import stats

from hbc.analysis.claims import verdict

DOCS = Path(__file__).resolve().parent
ROWS = DOCS / "measurements"
OUT = DOCS / "findings.md"

# the paper's statements (../shared/paper/hbc-paper.tex), by the claims table's claim_id
PAPER = {
    1: "from an upright posture for 5 s the model has a small chance to fall",
    2: "HBC outperforms the DRL baselines (DynSyn, SAC); RL policies trained > 1 day still fail at stable standing",
    3: "simulated muscle activity matches human EMG in quiet standing",
    4: "CoM trajectories of balancing are irregular at first and converge to a smaller area",
    5: "the balance region shrinks with unilateral RF injury",
    6: "under injury the low-density region expands: a forward lean",
    7: "right RF force rises significantly under left RF injury",
    8: "fall contacts are most frequent at the wrist and forearm, lower leg and pelvis, as in clinical data",
    9: "the exoskeleton raises the success rate under three random pushes",
    10: "gluteal activation falls with the exoskeleton's assistance",
}
CLAIMS = {"MyoFullBody": "claims_myofullbody_40pairs.csv", "MS-Human-700": "claims_ms-human-700_20pairs.csv"}
# claims 5-7 at the default injury (x 0.1): the MyoFullBody table also holds x 0.3
INJURY_COMPARED = {"MyoFullBody": "injured_rf10", "MS-Human-700": "injured"}
BASELINES = "learning_curve_myofullbody_1M_ratio_80_4_stats.csv"
CURVE = "push_curve_myofullbody_defaults_forward_20seeds.csv"
PUSH_TEST = "default_study_2026-12-18_claims.csv"


def read(name: str) -> list[dict]:
    with (ROWS / name).open(newline="") as f:
        return list(csv.DictReader(f))


def num(x: str) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def fmt(x: float) -> str:
    if not math.isfinite(x):
        return "–"
    return f"{x:.3g}" if abs(x) >= 1e-3 or x == 0 else f"{x:.1e}"


def p_fmt(p: float) -> str:
    return "–" if not math.isfinite(p) else (f"{p:.2g}" if p >= 1e-3 else f"{p:.0e}")


def interval(lo: float, hi: float) -> str:
    return f"[{fmt(lo)}, {fmt(hi)}]" if math.isfinite(lo) and math.isfinite(hi) else ""


def claim_rows() -> list[dict]:
    out = []
    for model, name in CLAIMS.items():
        for r in read(name):
            cid = int(r["claim_id"])
            if cid in (5, 6, 7) and not r["compared"].startswith(INJURY_COMPARED[model]):
                continue
            label = r["metric"] if cid != 8 else r["claim"].split("(")[-1].rstrip(")")
            out.append({"id": cid, "model": model, "measure": label, "effect": num(r["effect"]),
                        "lo": num(r["ci_low"]), "hi": num(r["ci_high"]), "n": r["n"], "test": r["test"],
                        "p": num(r["p_value"]), "verdict": r["verdict"], "n80": r["n_for_80_power"], "source": name})
    return out


def baseline_rows() -> list[dict]:
    out = []
    for r in read(BASELINES):
        if r["decisions"] == "1000000" and r["compared"] == "hbc":
            lo, hi, p = num(r["ci_low"]), num(r["ci_high"]), num(r["p_value"])
            agent = "SAC" if r["agent"] == "sac" else "DynSyn"
            out.append({"id": 2, "model": "MyoFullBody",
                        "measure": f"{agent} at 10⁶ decisions − HBC, standing time (s; HBC's rows end at their 10 s limit)",
                        "effect": num(r["effect"]), "lo": lo, "hi": hi, "n": r["n"],
                        "test": "Wilcoxon signed-rank, paired by seed", "p": p,
                        "verdict": verdict(lo, hi, 0.0, -1, p), "n80": "", "source": BASELINES})
    return out


def device_rows() -> list[dict]:
    out = []
    for r in read(PUSH_TEST):
        if r["claim_id"] in ("9", "10"):
            out.append({"id": int(r["claim_id"]), "model": "MyoFullBody", "measure": r["metric"] + ", with − without",
                        "effect": num(r["effect"]), "n80": r["n_for_80_power"],
                        "lo": num(r["ci_low"]), "hi": num(r["ci_high"]), "n": r["n"], "test": r["test"], "p": num(r["p_value"]),
                        "verdict": r["verdict"], "source": PUSH_TEST})
    shift = next(r for r in read(CURVE) if r["device"] == "shift")
    x, lo, hi = num(shift["threshold"]), num(shift["ci_low"]), num(shift["ci_high"])
    se = (hi - lo) / (2 * stats.norm.ppf(0.975))
    p = float(2 * stats.norm.sf(abs(x) / se))
    # the committed curve predates the shift's own p: the Wald p from the se its interval gives
    out.append({"id": 9, "model": "MyoFullBody", "measure": "forward recovery threshold shift, with − without (N·s)",
                "effect": x, "lo": lo, "hi": hi, "n": shift["trials"] + " trials", "test": "Wald (delta method)", "p": p,
                "verdict": verdict(lo, hi, 0.0, 1, p), "n80": "", "source": CURVE})
    return out


def commands() -> dict[str, str]:
    return {r["file"]: r["command"] for r in read("index.csv")}


def render() -> str:
    rows = sorted(claim_rows() + baseline_rows() + device_rows(), key=lambda r: (r["id"], r["model"] != "MyoFullBody"))
    cmd = commands()
    lines = ["# Findings: the paper's claims as this project measures them", "",
             "Generated by `python docs/findings.py` from the committed rows named in the last column",
             "(`docs/measurements/`; the command behind each is in `docs/measurements/index.csv` and below).",
             "Effects with their 95 % interval; verdicts by `hbc/analysis/claims.py`'s rule (the interval and",
             "the test must both exclude no effect). The designs and the caveats are in",
             "[docs/experiments/](experiments/README.md).", "",
             "| # | the paper | model | measure | effect [95 %] | n | test, p | verdict | n for 80 % power | rows |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    seen = set()
    for r in rows:
        paper = PAPER.get(r["id"], "") if r["id"] not in seen else "〃"
        seen.add(r["id"])
        lines.append(f"| {r['id']} | {paper} | {r['model']} | {r['measure']} | {fmt(r['effect'])} {interval(r['lo'], r['hi'])} | "
                     f"{r['n']} | {r['test']}, p = {p_fmt(r['p'])} | {r['verdict']} | {r['n80'] or '–'} | `{r['source']}` |")
    lines += ["", "Not measured at a size that says anything: claim 2 on MS-Human-700 at the paper's budget (its",
              "policies were trained for 4,000 decisions), claims 9 and 10 on MS-Human-700 (two curve levels, 5",
              "seeds: `push_curve_ms-human-700_5seeds.csv`). Claim 8's rows predate the contact sites by",
              "landmark (docs/data.md), and every row here predates the quiet-standing contact (docs/experiments/feet.md).",
              "", "Reproduce:", ""]
    for source in dict.fromkeys(r["source"] for r in rows):
        lines.append(f"- `{source}`: `{cmd[source]}`")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    text = render()
    if "--check" in sys.argv:
        sys.exit(0 if OUT.read_text() == text else 1)
    OUT.write_text(text)
