#!/usr/bin/env python3
"""The device studies' report (issue 31): results/devices/REPORT.md and its CSVs, written
from what scripts/devices-study.sh left in results/devices/ (docs/model-notes/devices.md).

  .venv/bin/python scripts/devices_report.py [--devices results/devices] [--runs results/runs]

Reads wear/*.json (`evaluate --wear` of each final best), robustness/*.csv (`robustness` of
each final best) and sn/sn-N/ and variation/*/ (replicate folders); writes wear.csv,
robustness_summary.csv, sn.csv and REPORT.md into the devices folder. Every interval is a
95 % one: bootstrap percentile intervals (10 000 resamples, generator seeded with 1, so the
same files give the same report) over *networks* (a final best is the unit: its fresh
evaluations are not independent of each other), Wilson intervals for a share of
evaluations, and two-sided Mann-Whitney U tests (scipy) between the synapse types. Needs
numpy and scipy (the test virtualenv, scripts/python-env.sh).
"""

import argparse
import csv
import glob
import json
import math
import os
import re
import sys

import numpy as np
from scipy import stats

RESAMPLES = 10_000


def rng():
    return np.random.default_rng(1)


def boot_mean(x, r=None):
    """Bootstrap percentile 95 % interval of the mean of x."""
    x = np.asarray(x, dtype=float)
    r = r or rng()
    means = r.choice(x, size=(RESAMPLES, len(x)), replace=True).mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def boot_ratio(a, b):
    """Bootstrap 95 % interval of mean(a) / mean(b), each resampled on its own."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    r = rng()
    ma = r.choice(a, size=(RESAMPLES, len(a)), replace=True).mean(axis=1)
    mb = r.choice(b, size=(RESAMPLES, len(b)), replace=True).mean(axis=1)
    q = ma / mb
    return float(np.percentile(q, 2.5)), float(np.percentile(q, 97.5))


def boot_diff(a, b):
    """Bootstrap 95 % interval of mean(a) − mean(b)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    r = rng()
    ma = r.choice(a, size=(RESAMPLES, len(a)), replace=True).mean(axis=1)
    mb = r.choice(b, size=(RESAMPLES, len(b)), replace=True).mean(axis=1)
    d = ma - mb
    return float(np.percentile(d, 2.5)), float(np.percentile(d, 97.5))


def wilson(k, n, z=1.959963984540054):
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def mwu(a, b):
    return float(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)


def fmt(x, digits=3):
    if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
        return "–"
    if abs(x) >= 1000:
        return f"{x:,.0f}".replace(",", " ")
    return f"{x:.{digits}g}"


def interval(lo_hi, digits=3):
    return f"[{fmt(lo_hi[0], digits)}, {fmt(lo_hi[1], digits)}]"


# ---------------------------------------------------------------- wear

def wear_rows(devices):
    rows = []
    for f in sorted(glob.glob(os.path.join(devices, "wear", "*.json"))):
        d = json.load(open(f))
        w = d["wear"]
        name = os.path.basename(f)[: -len(".json")]
        rows.append({
            "run": name,
            "task": d["task"],
            "synapse": d["synapse"],
            "synapses": len(w["per_synapse"]),
            "steps": d["steps"],
            "runs": len(d["runs"]),
            "total": w["total"],
            "per_step": w["total"] / d["steps"],
            "max": w["max"],
            "gini": w["gini"],
            "top_decile_share": w["top_decile_share"],
            "life_evaluations": w["life_evaluations"],
        })
    return rows


def write_csv(path, rows):
    if not rows:
        return
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def wear_section(rows):
    out = ["## Wear: Figure 10(b) over every final best", ""]
    if not rows:
        return out + ["No wear results yet.", ""], []
    out += [
        "Each unipolar and bipolar final best of results/runs evaluated once on the report's "
        "first fresh seeds (individual 2⁶³) with `evaluate --wear`: per network its total weight "
        "changes over the evaluation (unipolar switches, bipolar steps that changed w), the "
        "changes per robot step (the T-maze evaluations differ in length: 1 run, or 6 when "
        "run 0 reached R1), the Gini coefficient of the per-synapse counts and the busiest "
        "10 %'s share. Means with bootstrap 95 % intervals over the networks; p: two-sided "
        "Mann-Whitney U, unipolar against bipolar; ratio: mean unipolar / mean bipolar with "
        "its bootstrap interval.",
        "",
        "| task | measure | unipolar mean [95 %] | bipolar mean [95 %] | ratio u/b [95 %] | p (Mann-Whitney) |",
        "|---|---|---|---|---|---|",
    ]
    verdicts = []
    for task in ("phototaxis", "tmaze"):
        u = [r for r in rows if r["task"] == task and r["synapse"] == "unipolar"]
        b = [r for r in rows if r["task"] == task and r["synapse"] == "bipolar"]
        if len(u) < 2 or len(b) < 2:
            continue
        for key, label in (("total", "total changes"), ("per_step", "changes per robot step"),
                           ("max", "busiest synapse's changes"), ("gini", "Gini"),
                           ("top_decile_share", "busiest 10 %'s share")):
            xu = [r[key] for r in u]
            xb = [r[key] for r in b]
            p = mwu(xu, xb)
            out.append(
                f"| {task} (n = {len(u)}, {len(b)}) | {label} | {fmt(float(np.mean(xu)))} "
                f"{interval(boot_mean(xu))} | {fmt(float(np.mean(xb)))} {interval(boot_mean(xb))} | "
                f"{fmt(float(np.mean(xu) / np.mean(xb)))} {interval(boot_ratio(xu, xb))} | {p:.2g} |"
            )
            verdicts.append((task, key, float(np.mean(xu)), float(np.mean(xb)), boot_ratio(xu, xb), p))
    out.append("")
    return out, verdicts


# ---------------------------------------------------------------- robustness

def robustness_rows(devices):
    rows = []
    for f in sorted(glob.glob(os.path.join(devices, "robustness", "*.csv"))):
        name = os.path.basename(f)[: -len(".csv")]
        m = re.match(r"(phototaxis|tmaze)-(unipolar|bipolar|constant)-(\d+)$", name)
        if not m:
            continue
        for r in csv.DictReader(open(f)):
            rows.append({
                "run": name, "task": m.group(1), "synapse": m.group(2), "level": r["level"],
                "k": int(r["k"]), "fitness": float(r["fitness"]), "solved": r["solved"] == "true",
            })
    return rows


def robustness_section(rows):
    out = ["## Robustness: the final bests on fresh seeds under device models", ""]
    if not rows:
        return out + ["No robustness results yet.", ""], [], []
    nets = sorted({r["run"] for r in rows})
    seeds = max(r["k"] for r in rows) + 1
    out += [
        f"{len(nets)} final bests of results/runs, each re-evaluated on {seeds} fresh seeds per "
        "level (`robustness`: individual 2⁶³ + k, so level `off` is the report's re-evaluation "
        "and each evaluation draws its own devices). Solve rate: solved evaluations of all, "
        "Wilson 95 % interval (it treats the evaluations as independent; the bootstrap over "
        "networks, in the fitness column and in the drop, does not). Fitness: mean over "
        "networks of each network's mean, bootstrap 95 % over networks. Drop: the solve "
        "rate under the level minus under `off`, per network, mean and bootstrap interval "
        "over networks.",
        "",
        "| task | synapse | level | networks | solved | solve rate [Wilson 95 %] | fitness [95 %] | drop in solve rate [95 %] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    summary = []
    drops = {}
    levels_seen = []
    for r in rows:
        if r["level"] not in levels_seen:
            levels_seen.append(r["level"])
    for task in ("phototaxis", "tmaze"):
        for syn in ("unipolar", "bipolar"):
            cell = [r for r in rows if r["task"] == task and r["synapse"] == syn]
            if not cell:
                continue
            base = {}
            for net in sorted({r["run"] for r in cell}):
                off = [r for r in cell if r["run"] == net and r["level"] == "off"]
                if off:
                    base[net] = np.mean([r["solved"] for r in off])
            for level in levels_seen:
                at = [r for r in cell if r["level"] == level]
                if not at:
                    continue
                nets_here = sorted({r["run"] for r in at})
                per_net_fit = [np.mean([r["fitness"] for r in at if r["run"] == n]) for n in nets_here]
                per_net_solve = {n: np.mean([r["solved"] for r in at if r["run"] == n]) for n in nets_here}
                k = sum(r["solved"] for r in at)
                n = len(at)
                d = [per_net_solve[x] - base[x] for x in nets_here if x in base]
                drop = (float(np.mean(d)), boot_mean(d)) if len(d) > 1 and level != "off" else None
                drops[(task, syn, level)] = d
                summary.append({
                    "task": task, "synapse": syn, "level": level, "networks": len(nets_here),
                    "evaluations": n, "solved": k, "solve_rate": k / n,
                    "wilson_lo": wilson(k, n)[0], "wilson_hi": wilson(k, n)[1],
                    "fitness_mean": float(np.mean(per_net_fit)),
                    "fitness_lo": boot_mean(per_net_fit)[0] if len(per_net_fit) > 1 else float("nan"),
                    "fitness_hi": boot_mean(per_net_fit)[1] if len(per_net_fit) > 1 else float("nan"),
                    "drop_mean": drop[0] if drop else float("nan"),
                    "drop_lo": drop[1][0] if drop else float("nan"),
                    "drop_hi": drop[1][1] if drop else float("nan"),
                })
                fit_iv = interval(boot_mean(per_net_fit)) if len(per_net_fit) > 1 else ""
                drop_txt = f"{drop[0]:+.2f} [{drop[1][0]:+.2f}, {drop[1][1]:+.2f}]" if drop else ""
                out.append(
                    f"| {task} | {syn} | `{level}` | {len(nets_here)} | {k}/{n} | {k / n:.2f} "
                    f"{interval(wilson(k, n), 2)} | {fmt(float(np.mean(per_net_fit)))} {fit_iv} | {drop_txt} |"
                )
    out.append("")
    return out, summary, drops


# ---------------------------------------------------------------- S_n and variation studies

def study_runs(folder):
    """(task, synapse, repeat) → (first_solved or None, generations run, best fitness)."""
    runs = {}
    for s in glob.glob(os.path.join(folder, "runs", "*", "summary.json")):
        d = json.load(open(s))
        c = d["config"]
        name = os.path.basename(os.path.dirname(s))
        runs[name] = (d["first_solved"], d["generations_run"], d["best"]["fitness"], c["seed"])
    return runs


def truncated(run_dir, generations):
    """A results/runs run read at `generations`: (first_solved ≤ it or None, best at it)."""
    best, first = None, None
    for r in csv.DictReader(open(os.path.join(run_dir, "generations.csv"))):
        g = int(r["generation"])
        if g > generations:
            break
        best = float(r["best"])
        if first is None and r["first_solved"] not in ("", "None"):
            first = int(r["first_solved"])
    if first is not None and first > generations:
        first = None
    return first, best


def km_logrank(a, b, cap):
    """Log-rank p for generations to solve, unsolved runs censored at `cap`."""
    times = [(t if t is not None else cap, t is not None, 0) for t in a] + \
            [(t if t is not None else cap, t is not None, 1) for t in b]
    event_times = sorted({t for t, e, _ in times if e})
    o_minus_e, var = 0.0, 0.0
    for t in event_times:
        at_risk = [x for x in times if x[0] >= t]
        n = len(at_risk)
        n1 = sum(1 for x in at_risk if x[2] == 0)
        d = sum(1 for x in at_risk if x[0] == t and x[1])
        d1 = sum(1 for x in at_risk if x[0] == t and x[1] and x[2] == 0)
        o_minus_e += d1 - d * n1 / n
        if n > 1:
            var += d * (n1 / n) * (1 - n1 / n) * (n - d) / (n - 1)
    if var == 0:
        return float("nan")
    chi2 = o_minus_e ** 2 / var
    return float(stats.chi2.sf(chi2, 1))


def sn_section(devices, runs_dir):
    out = ["## S_n ∈ {2, 4, 6}: the paper's left-out experiment", ""]
    rows = []
    studies = sorted(glob.glob(os.path.join(devices, "sn", "sn-*")))
    if not studies:
        return out + ["No S_n runs yet.", ""], rows
    for st in studies:
        sn = st.rsplit("-", 1)[1]
        man = json.load(open(os.path.join(st, "replication.json")))
        for name, (first, gens, best, seed) in sorted(study_runs(st).items()):
            task, syn, rep = name.rsplit("-", 2)
            rows.append({"sn": int(sn), "task": task, "synapse": syn, "repeat": int(rep),
                         "generations": gens, "first_solved": first, "best": best, "seed": seed})
            # The control: the same repeat of results/runs (same run seed) read at the cap.
            spec_dir = os.path.join(runs_dir, name)
            if os.path.isdir(spec_dir):
                sfirst, sbest = truncated(spec_dir, gens)
                sseed = json.load(open(os.path.join(spec_dir, "summary.json")))["config"]["seed"]
                assert sseed == seed, (name, sseed, seed)
                if not any(r["sn"] == 4 and r["task"] == task and r["repeat"] == int(rep) for r in rows):
                    rows.append({"sn": 4, "task": task, "synapse": syn, "repeat": int(rep),
                                 "generations": gens, "first_solved": sfirst, "best": sbest,
                                 "seed": seed})
    out += [
        "Unipolar runs under `sn=2` and `sn=6` (`replicate --reading sn=N`, seed 1, so repeat r "
        "has the run seed of results/runs' repeat r), against `sn=4` (MODEL.md's S_n): the same "
        "repeats of results/runs read at the same generation (its generations.csv: the best and "
        "the first generation solved up to there; the GA's runs do not depend on how many "
        "generations are planned, checked in the README). Generations to solve: log-rank "
        "p against `sn=4`, unsolved runs censored at the cap; best fitness: mean with "
        "bootstrap 95 % interval, Mann-Whitney p against `sn=4`.",
        "",
        "| task | S_n | runs | generations | solved | best fitness [95 %] | p best (vs 4) | p log-rank (vs 4) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for task in ("phototaxis", "tmaze"):
        spec = [r for r in rows if r["task"] == task and r["sn"] == 4]
        for sn in (2, 4, 6):
            cell = [r for r in rows if r["task"] == task and r["sn"] == sn]
            if not cell:
                continue
            reps = {r["repeat"] for r in cell}
            ctrl = [r for r in spec if r["repeat"] in reps]
            best = [r["best"] for r in cell]
            gens = cell[0]["generations"]
            solved = sum(r["first_solved"] is not None for r in cell)
            p_best = mwu(best, [r["best"] for r in ctrl]) if sn != 4 and len(ctrl) > 1 else float("nan")
            p_lr = km_logrank([r["first_solved"] for r in cell], [r["first_solved"] for r in ctrl], gens) \
                if sn != 4 else float("nan")
            iv = interval(boot_mean(best)) if len(best) > 1 else ""
            out.append(
                f"| {task} | {sn} | {len(cell)} | {gens} | {solved}/{len(cell)} | "
                f"{fmt(float(np.mean(best)))} {iv} | {'' if math.isnan(p_best) else f'{p_best:.2g}'} | "
                f"{'' if math.isnan(p_lr) else f'{p_lr:.2g}'} |"
            )
    out.append("")
    return out, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--devices", default="results/devices")
    ap.add_argument("--runs", default="results/runs")
    a = ap.parse_args()
    wear = wear_rows(a.devices)
    write_csv(os.path.join(a.devices, "wear.csv"), wear)
    wear_text, wear_verdicts = wear_section(wear)
    rob = robustness_rows(a.devices)
    rob_text, rob_summary, drops = robustness_section(rob)
    write_csv(os.path.join(a.devices, "robustness_summary.csv"), rob_summary)
    sn_text, sn_rows = sn_section(a.devices, a.runs)
    write_csv(os.path.join(a.devices, "sn.csv"), sn_rows)
    doc = ["# The paper's hardware claims, tested", "",
           "Written by `scripts/devices_report.py` from the CSVs and JSON of this folder "
           "(each study's README says how it was made, its wall time, load and sizes).", ""]
    doc += verdicts(wear_verdicts, drops)
    doc += wear_text + rob_text + sn_text
    open(os.path.join(a.devices, "REPORT.md"), "w").write("\n".join(doc).rstrip() + "\n")
    print(f"wrote {os.path.join(a.devices, 'REPORT.md')}", file=sys.stderr)


def verdicts(wear, drops):
    out = ["## Verdicts", ""]
    total = [v for v in wear if v[1] == "total"]
    step = [v for v in wear if v[1] == "per_step"]
    for task, _, mu, mb, ratio, p in total:
        ps = next((v for v in step if v[0] == task), None)
        holds = ratio[1] < 1 and p < 0.05
        out.append(
            f"- **\"Fewer total switches in the unipolar case\"** ({task}): "
            f"{'holds' if holds else 'does not hold' if ratio[0] > 1 and p < 0.05 else 'not shown'} — "
            f"unipolar/bipolar mean total changes {mu / mb:.2f} [{ratio[0]:.2f}, {ratio[1]:.2f}] "
            f"(bootstrap 95 %), Mann-Whitney p = {p:.2g}"
            + (f"; per robot step {ps[2] / ps[3]:.2f} [{ps[4][0]:.2f}, {ps[4][1]:.2f}], p = {ps[5]:.2g}" if ps else "")
            + "."
        )
    for task, key, mu, mb, ratio, p in wear:
        if key not in ("gini", "top_decile_share"):
            continue
        label = "Gini" if key == "gini" else "busiest 10 %'s share"
        holds = ratio[1] < 1 and p < 0.05
        against = ratio[0] > 1 and p < 0.05
        out.append(
            f"- **\"Bipolar networks place a lot of stress on a few key synapses\"** ({task}, {label}): "
            f"{'holds' if holds else 'the opposite holds' if against else 'not shown'} — "
            f"unipolar {mu:.3f}, bipolar {mb:.3f}, ratio u/b {mu / mb:.2f} [{ratio[0]:.2f}, {ratio[1]:.2f}], "
            f"p = {p:.2g}."
        )
    # Robustness: the drop in solve rate under d2d, unipolar against bipolar.
    for task in ("phototaxis", "tmaze"):
        for level in sorted({k[2] for k in drops if k[0] == task and k[2].startswith("d2d")}):
            du, db = drops.get((task, "unipolar", level)), drops.get((task, "bipolar", level))
            if not du or not db or len(du) < 2 or len(db) < 2:
                continue
            diff = float(np.mean(du) - np.mean(db))
            lo, hi = boot_diff(du, db)
            verdict = "holds" if lo > 0 else "the opposite holds" if hi < 0 else "not shown"
            out.append(
                f"- **\"Binary states are less reliant on precise fabrication\"** ({task}, `{level}`): "
                f"{verdict} — drop in solve rate unipolar {np.mean(du):+.2f}, bipolar {np.mean(db):+.2f}; "
                f"unipolar − bipolar {diff:+.2f} [{lo:+.2f}, {hi:+.2f}] (bootstrap 95 % over networks; "
                f"{len(du)} and {len(db)} networks)."
            )
    if not any("precise fabrication" in line for line in out):
        nets = {(k[0], k[1]): len(v) for k, v in drops.items() if k[2] == "off" or v}
        out.append(
            "- **\"Binary states are less reliant on precise fabrication\"**: not tested yet — "
            "the robustness study has too few networks for an interval per type "
            f"({', '.join(f'{t} {s}: {n}' for (t, s), n in sorted(nets.items())) or 'none'}; "
            "robustness/README.md says why); its rows below are what there is."
        )
    out.append(
        "- **S_n ∈ {2, 4, 6}** (\"no statistically significant differences\") and **evolution "
        "under variation**: not run in this session (README.md says why); "
        "`scripts/devices-study.sh sn` and `… variation` make them."
    )
    out += ["", "A verdict \"not shown\" means the interval holds 0 (or p ≥ 0.05): the data neither "
            "support the claim nor its opposite at this size.", ""]
    return out


if __name__ == "__main__":
    main()
