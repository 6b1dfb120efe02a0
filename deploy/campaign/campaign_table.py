#!/usr/bin/env python3
"""The campaign's tables (issue 17) from what is committed in docs/results/campaign: the paper's
Table 2 side by side with ours under the three test protocols, the training success over the
last 2 % of env steps, failures per episode, the LCF at the end, Welch t and a bootstrap interval of CoPO
against IPO per scene, Table 3 (0/25/50/75 % rule-based vehicles) and the compute each run took.

    python3 deploy/campaign/campaign_table.py [docs/results/campaign] > table.md
    python3 deploy/campaign/campaign_table.py docs/results/campaign --readme docs/results/README.md

With --readme, the same tables (headings one level down) and the campaign's figures replace the
part of that Markdown file between the campaign markers (inserted before its first "## " heading
the first time); the file is rewritten atomically.

Standard library only. A run directory is SCENE_ALGO_sSEED with protocols.csv, progress.csv,
evaluation.csv and hardware.txt (deploy/campaign/collect_run.sh writes them).
"""
import argparse
import csv
import math
import os
import pathlib
import random
import re
import statistics
import sys

SCENES = ["roundabout", "intersection", "tollgate", "bottleneck", "parking_lot"]
# The seed paper's Table 2 (shared/spec/copo.md): test success / failures per episode, 8 seeds.
PUBLISHED = {
    "ipo": [(.687, 38.3), (.723, 35.5), (.043, 181.5), (.232, 71.1), (.184, 50.6)],
    "mfpo": [(.744, 29.5), (.730, 38.2), (.149, 172.6), (.146, 91.8), (.228, 49.1)],
    "cl": [(.647, 40.7), (.701, 39.8), (.339, 110.8), (.518, 59.9), (.158, 62.2)],
    "copo": [(.779, 19.7), (.814, 22.1), (.335, 88.6), (.567, 36.7), (.215, 41.1)],
}
PROTOCOLS = ["final", "last3", "authors"]
# CoPO against the IPO trained with the same preset and scene rules.
PAIRS = [("copo", "ipo", "paper"), ("copo_authors_code", "ipo_authors_code", "authors-code"),
         ("copo_metadrive_rules", "ipo_metadrive_rules", "paper, MetaDrive's Tollgate rules"),
         # The radius-only variant has no IPO of its own: IPO has no neighbourhood to widen.
         ("copo_radius40", "ipo", "paper, CoPO's radius 40 m")]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wall_seconds(progress_rows):
    """A run's wall-clock: elapsed_s starts again at each resume, so the segments' ends add."""
    elapsed = [float(r["elapsed_s"]) for r in progress_rows]
    if not elapsed:
        return None
    return sum(a for a, b in zip(elapsed, elapsed[1:]) if b < a) + elapsed[-1]


def run_summary(d):
    m = re.match(r"(.+)_s(\d+)$", d.name)
    scene = next((s for s in SCENES if m and m.group(1).startswith(s + "_")), None)
    if not scene:
        return None
    out = {"scene": scene, "algo": m.group(1)[len(scene) + 1:], "seed": int(m.group(2))}
    for row in read_csv(d / "protocols.csv"):
        out[row["protocol"]] = float(row["success"])
        out[row["protocol"] + "_failures"] = float(row["failures"])
    prog = read_csv(d / "progress.csv")
    last = int(prog[-1]["env_steps"])
    tail = [r for r in prog if int(r["env_steps"]) > 0.98 * last]
    ended = sum(int(r["agents_ended"]) for r in tail)
    out["train_success"] = sum(float(r["success_rate"]) * int(r["agents_ended"]) for r in tail) / max(1, ended)
    out["env_steps"] = last
    out["lcf_deg"] = float(prog[-1]["lcf_mean_deg"]) if prog[-1].get("lcf_mean_deg") else float("nan")
    out["compute_s"] = sum(float(r["sample_s"]) + float(r["update_s"]) for r in prog)
    out["wall_s"] = wall_seconds(prog)
    evaluation = read_csv(d / "evaluation.csv")
    out["idm"] = {float(r["idm_fraction"]): float(r["success_mean"]) for r in evaluation}
    # Driving style at 0 % rule-based vehicles, where the evaluation has it (newer copo_eval).
    plain = next((r for r in evaluation if float(r["idm_fraction"]) == 0), {})
    out["style"] = {k: float(plain[k]) for k in STYLE if plain.get(k)}
    out["style"].update({k: float(plain[k]) for k in ("success_mean", "crash_mean", "failures_mean")
                         if plain.get(k) and "speed_kmh_mean" in plain})
    hw = (d / "hardware.txt").read_text() if (d / "hardware.txt").exists() else ""
    def field(name):
        return next((l.split(":", 1)[1].strip() for l in hw.splitlines() if l.startswith(name + ":")), "?")

    out["cpu"], out["cores"], out["build"] = field("cpu"), field("cores"), field("build")
    return out


STYLE = ("speed_kmh_mean", "life_steps_mean", "success_life_steps_mean", "agents_mean")


def authors_style(root):
    """The authors' released evaluations (authors_intersection_evaluations.csv), per algorithm."""
    path = root / "authors_intersection_evaluations.csv"
    if not path.exists():
        return {}
    out = {}
    for r in read_csv(path):
        out.setdefault(r["algorithm"], []).append({
            "success_mean": float(r["success"]), "crash_mean": float(r["crash"]),
            "failures_mean": float(r["failures_per_episode"]), "speed_kmh_mean": float(r["speed_kmh"]),
            "life_steps_mean": float(r["life_steps"]),
            "success_life_steps_mean": float(r["success_life_steps"]), "agents_mean": float(r["agents"])})
    return out


def mean_std(xs):
    if not xs:
        return float("nan"), float("nan")
    return statistics.fmean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def welch_t(a, b):
    """t of mean(a) - mean(b) with unequal variances; nan when either has fewer than 2."""
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    va, vb = statistics.variance(a) / len(a), statistics.variance(b) / len(b)
    return (statistics.fmean(a) - statistics.fmean(b)) / math.sqrt(va + vb) if va + vb > 0 else float("nan")


def welch_df(a, b):
    """Welch-Satterthwaite degrees of freedom of mean(a) - mean(b); nan when undefined."""
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    va, vb = statistics.variance(a) / len(a), statistics.variance(b) / len(b)
    den = va * va / (len(a) - 1) + vb * vb / (len(b) - 1)
    return (va + vb) ** 2 / den if den > 0 else float("nan")


def _betacf(a, b, x):
    """Continued fraction of the regularised incomplete beta function (modified Lentz)."""
    tiny, c, d = 1e-300, 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 400):
        for num in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                    -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def incomplete_beta(a, b, x):
    """I_x(a, b), the regularised incomplete beta function, for 0 <= x <= 1."""
    if x <= 0.0 or x >= 1.0:
        return 0.0 if x <= 0.0 else 1.0
    lead = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) +
                    b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return lead * _betacf(a, b, x) / a
    return 1.0 - lead * _betacf(b, a, 1.0 - x) / b


def t_p_two_sided(t, df):
    """P(|T| >= |t|) for Student's t with df degrees of freedom (df need not be whole)."""
    if math.isnan(t) or math.isnan(df):
        return float("nan")
    return incomplete_beta(0.5 * df, 0.5, df / (df + t * t))


def bootstrap_ci(a, b, resamples=10000, level=0.95):
    """Percentile bootstrap interval of mean(a) - mean(b), resampling each group's seeds with
    replacement; a fixed generator, so that the table is the same on every run."""
    if len(a) < 2 or len(b) < 2:
        return float("nan"), float("nan")
    rng = random.Random(0)
    diffs = sorted(statistics.fmean(rng.choices(a, k=len(a))) - statistics.fmean(rng.choices(b, k=len(b)))
                   for _ in range(resamples))
    lo = diffs[int((1 - level) / 2 * resamples)]
    hi = diffs[min(resamples - 1, int((1 + level) / 2 * resamples))]
    return lo, hi


def fmt(m, s):
    return "-" if math.isnan(m) else f"{m:.3f} ± {s:.3f}"


def render(root):
    out = []

    def emit(text=""):
        out.append(text)

    runs = [r for d in sorted(root.iterdir()) if d.is_dir() and (d / "protocols.csv").exists()
            for r in [run_summary(d)] if r]
    groups = {}
    for r in runs:
        groups.setdefault((r["scene"], r["algo"]), []).append(r)
    emit("## Table 2: test success (mean ± std over seeds), ours and the paper's\n")
    emit("| scene | algorithm | seeds | final | last 3 | authors' selection | paper | training, last 2 % "
          "| failures / episode (final) | paper | LCF at the end (deg) |")
    emit("|---|---|---|---|---|---|---|---|---|---|---|")
    for scene in SCENES:
        for algo in sorted({a for s, a in groups if s == scene}):
            g = groups[(scene, algo)]
            cells = [fmt(*mean_std([r[p] for r in g if p in r])) for p in PROTOCOLS]
            pub = PUBLISHED.get(algo)
            ps, pf = pub[SCENES.index(scene)] if pub else (float("nan"), float("nan"))
            lcf = [r["lcf_deg"] for r in g if algo.startswith("copo") and not math.isnan(r["lcf_deg"])]
            emit(f"| {scene} | {algo} | {len(g)} | " + " | ".join(cells) +
                  f" | {'-' if math.isnan(ps) else f'{ps:.3f}'} | {fmt(*mean_std([r['train_success'] for r in g]))}"
                  f" | {fmt(*mean_std([r['final_failures'] for r in g if 'final_failures' in r]))}"
                  f" | {'-' if math.isnan(pf) else pf} | {fmt(*mean_std(lcf)) if lcf else '-'} |")
    emit("\n## CoPO against IPO (Welch t over seeds, per protocol)\n")
    emit("The difference of the means, its Welch t, and a 95 % percentile bootstrap interval "
         "(10,000 resamples of the seeds of each algorithm).\n")
    emit("| scene | preset | seeds CoPO / IPO | final | last 3 | authors' selection |")
    emit("|---|---|---|---|---|---|")
    for scene, (copo, ipo, preset) in ((s, pair) for s in SCENES for pair in PAIRS):
        c, i = groups.get((scene, copo), []), groups.get((scene, ipo), [])
        if not c or not i:
            continue
        ts = []
        for p in PROTOCOLS:
            a, b = [r[p] for r in c if p in r], [r[p] for r in i if p in r]
            t = welch_t(a, b)
            lo, hi = bootstrap_ci(a, b)
            ts.append(f"{statistics.fmean(a) - statistics.fmean(b):+.3f} (t {t:.2f}; "
                      f"{lo:+.3f} to {hi:+.3f})" if not math.isnan(t) else "-")
        emit(f"| {scene} | {preset} | {len(c)} / {len(i)} | " + " | ".join(ts) + " |")
    emit("\n## The claim on the Intersection and the Roundabout, with p values\n")
    emit("CoPO against IPO trained with the same preset: each mean ± std over seeds, the difference, "
         "Welch's t with its Welch-Satterthwaite degrees of freedom and the two-sided p value of "
         "that t distribution, and the 95 % bootstrap interval. The paper: CoPO .814 / .779, IPO "
         ".723 / .687 (Intersection / Roundabout).\n")
    emit("| scene | pair | protocol | seeds CoPO / IPO | CoPO | IPO | difference | t | df | p | bootstrap 95 % | paper CoPO / IPO |")
    emit("|---|---|---|---|---|---|---|---|---|---|---|---|")
    claim = [("copo_radius40", "ipo", "CoPO 40 m against IPO (paper preset)"),
             ("copo_authors_code", "ipo_authors_code", "authors-code CoPO against its IPO")]
    for scene in ("intersection", "roundabout"):
        pub_c, pub_i = PUBLISHED["copo"][SCENES.index(scene)][0], PUBLISHED["ipo"][SCENES.index(scene)][0]
        for copo, ipo, label in claim:
            c, i = groups.get((scene, copo), []), groups.get((scene, ipo), [])
            if not c or not i:
                continue
            for p in PROTOCOLS:
                a, b = [r[p] for r in c if p in r], [r[p] for r in i if p in r]
                t, df = welch_t(a, b), welch_df(a, b)
                lo, hi = bootstrap_ci(a, b)
                emit(f"| {scene} | {label} | {p} | {len(a)} / {len(b)} | {fmt(*mean_std(a))} | "
                     f"{fmt(*mean_std(b))} | {statistics.fmean(a) - statistics.fmean(b):+.3f} | "
                     f"{t:.2f} | {df:.1f} | {t_p_two_sided(t, df):.4f} | {lo:+.3f} to {hi:+.3f} | "
                     f"{pub_c:.3f} / {pub_i:.3f} |")
    emit("\n## Table 3: test success with rule-based vehicles (final policy, mean over seeds)\n")
    emit("| scene | algorithm | seeds | 0 % | 25 % | 50 % | 75 % |")
    emit("|---|---|---|---|---|---|---|")
    for (scene, algo), g in sorted(groups.items(), key=lambda kv: (SCENES.index(kv[0][0]), kv[0][1])):
        cols = [statistics.fmean([r["idm"][f] for r in g if f in r["idm"]]) if any(f in r["idm"] for r in g)
                else float("nan") for f in (0.0, 0.25, 0.5, 0.75)]
        emit(f"| {scene} | {algo} | {len(g)} | " + " | ".join("-" if math.isnan(x) else f"{x:.3f}" for x in cols) + " |")
    emit("\n## Driving style (final policy, 0 % rule-based vehicles; mean ± std over seeds)\n")
    emit("Speed over every step of a learning agent; a life is the steps from spawn to end; agents: "
          "learning agents that appeared in an episode. The authors' rows are their released "
          "evaluations of their Intersection runs (one file per run, 20 episodes each).\n")
    emit("| scene | algorithm | runs | success | crash | failures / episode | speed (km/h) | life (steps) "
          "| life of a success (steps) | agents / episode |")
    emit("|---|---|---|---|---|---|---|---|---|---|")
    cols = ("success_mean", "crash_mean", "failures_mean") + STYLE
    rows = [((scene, algo), [r["style"] for r in g if "speed_kmh_mean" in r["style"]])
            for (scene, algo), g in sorted(groups.items(), key=lambda kv: (SCENES.index(kv[0][0]), kv[0][1]))]
    rows += [(("intersection", f"{algo} (authors' runs)"), v) for algo, v in sorted(authors_style(root).items())]
    for (scene, algo), v in rows:
        if not v:
            continue
        cells = [mean_std([x[c] for x in v]) for c in cols]
        emit(f"| {scene} | {algo} | {len(v)} | " + " | ".join(
            f"{m:.3f} ± {sd:.3f}" if c in cols[:2] else f"{m:.1f} ± {sd:.1f}" for c, (m, sd) in zip(cols, cells)) + " |")
    emit("\n## Per run (test success under each protocol; style of the final policy at 0 % rule-based "
         "vehicles)\n")
    emit("| run | final | last 3 | authors' selection | training, last 2 % | failures / episode (final) "
         "| speed (km/h) | crash | LCF at the end (deg) |")
    emit("|---|---|---|---|---|---|---|---|---|")
    for r in sorted(runs, key=lambda r: (SCENES.index(r["scene"]), r["algo"], r["seed"])):
        st = r["style"]
        cells = ["-" if p not in r else f"{r[p]:.3f}" for p in PROTOCOLS]
        cells.append(f"{r['train_success']:.3f}")
        cells.append(f"{r['final_failures']:.1f}" if "final_failures" in r else "-")
        cells.append(f"{st['speed_kmh_mean']:.1f}" if "speed_kmh_mean" in st else "-")
        cells.append(f"{st['crash_mean']:.3f}" if "crash_mean" in st else "-")
        has_lcf = r["algo"].startswith("copo") and not math.isnan(r["lcf_deg"])
        cells.append(f"{r['lcf_deg']:.1f}" if has_lcf else "-")
        emit(f"| {r['scene']}_{r['algo']}_s{r['seed']} | " + " | ".join(cells) + " |")
    total = sum(r["compute_s"] for r in runs)
    emit("\n## Compute\n")
    emit("Compute: the learner's sampling and update seconds (progress.csv). Wall-clock: the run's "
         "elapsed time, summed over its segments where it was stopped and resumed (the time between "
         "segments not counted). Cores: the machine's, and the run's threads.\n")
    emit("| run | CPU | cores | build | env steps | compute (h) | wall-clock (h) | env steps/s |")
    emit("|---|---|---|---|---|---|---|---|")
    for r in runs:
        emit(f"| {r['scene']}_{r['algo']}_s{r['seed']} | {r['cpu']} | {r['cores']} | {r['build']} | "
             f"{r['env_steps']} | {r['compute_s'] / 3600:.2f} | {r['wall_s'] / 3600:.2f} | "
             f"{r['env_steps'] / max(r['compute_s'], 1e-9):.0f} |")
    emit(f"\n{len(runs)} runs, {total / 3600:.1f} CPU-hours of sampling and updates in all (one "
          f"core each), {total / 3600 / max(1, len(runs)):.2f} h per 1 M-step run, against the "
          f"authors' 4.6 h per 1 M-step run.")
    return "\n".join(out) + "\n", runs


BEGIN = "<!-- campaign tables: begin (deploy/campaign/campaign_table.py --readme) -->"
END = "<!-- campaign tables: end -->"


def readme_section(root, readme, tables, runs, command):
    rel = os.path.relpath(root, readme.parent)  # links are relative to the Markdown file
    lines = [BEGIN, "## The 1 M-step campaign (issue 17)", "",
             f"The runs collected in `{root}` ({len(runs)} runs): the same tables as its "
             f"`tables.md`, put here by `{command}`. The plan, the protocols and the differences "
             f"from the paper are in its `README.md`. The sections after this one are the earlier "
             f"runs of `deploy/campaign/report.sh` (1-3 seeds).", ""]
    for line in tables.splitlines():
        lines.append("#" + line if line.startswith("## ") else line)
    figures = [s for s in SCENES if (root / f"fig2_{s}.png").exists()]
    if figures:
        lines += ["", "### Figure 2 (training success) and the LCF, per scene", ""]
        for s in figures:
            lines.append(f"![{s}: training success]({rel}/fig2_{s}.png)")
            if (root / f"lcf_{s}.png").exists():
                lines.append(f"![{s}: LCF mean]({rel}/lcf_{s}.png)")
    lines.append(END)
    return "\n".join(lines) + "\n"


def update_readme(readme, section):
    text = readme.read_text()
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        tail = rest.split(END, 1)[1].lstrip("\n")
        text = head + section + "\n" + tail
    elif BEGIN in text or END in text:
        raise SystemExit(f"{readme}: only one of the campaign markers is there; fix it by hand")
    else:
        at = text.find("\n## ")
        at = len(text) if at < 0 else at + 1
        text = text[:at] + section + "\n" + text[at:]
    staged = readme.with_name(readme.name + ".staged")
    staged.write_text(text)
    os.replace(staged, readme)


def main():
    ap = argparse.ArgumentParser(description="The campaign's tables (issue 17).")
    ap.add_argument("root", nargs="?", default="docs/results/campaign")
    ap.add_argument("--readme", help="put the tables into this Markdown file instead of printing")
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    if not root.is_dir():
        raise SystemExit(f"{root}: not a directory of collected runs")
    tables, runs = render(root)
    if args.readme:
        readme = pathlib.Path(args.readme)
        if not readme.exists():
            raise SystemExit(f"{readme}: no such file")
        command = f"python3 deploy/campaign/campaign_table.py {args.root} --readme {args.readme}"
        update_readme(readme, readme_section(root, readme, tables, runs, command))
    else:
        sys.stdout.write(tables)


if __name__ == "__main__":
    main()
