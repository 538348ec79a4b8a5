#!/usr/bin/env bash
# Anytime curves (docs/anytime.md): vts-eval swept over the per-decision time budget and, beside
# it, over the query count, for Floor (floor/v3), Light-Dark (lightdark/v4) and Light-Dark with
# spurious traps, on 1 and 2 search threads. Every run uses the same seeds. Writes, under OUT:
#   raw/<case>.json           the vts-eval reports
#   anytime-budget.tsv, anytime-queries.tsv   one row per run
#   anytime-tables.md         both tables in Markdown (reward and steps over all episodes)
#   anytime-budget.png, anytime-queries.png   the curves (vts-curves)
# Plan times only mean something with the machine otherwise idle: the script prints the load
# average before and after. Runs at `nice -n 5`, one evaluation at a time (--jobs 1).
#
#   scripts/anytime_curves.sh [OUT]     (default out/anytime)
# Environment: EPISODES (100), SEED (1), BUDGETS ("1 2 5 10 20 50"), QUERIES ("25 50 100 200 400"),
# THREADS ("1 2"), CASES ("floor lightdark traps"), BUILD (build).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/anytime}
episodes=${EPISODES:-100}
seed=${SEED:-1}
budgets=${BUDGETS:-1 2 5 10 20 50}
queries=${QUERIES:-25 50 100 200 400}
threads=${THREADS:-1 2}
cases=${CASES:-floor lightdark traps}
build=${BUILD:-build}
mkdir -p "$out/raw"

case_flags() {
  case "$1" in
    floor) echo "--domain floor --model_dir models/floor/v3" ;;
    lightdark) echo "--domain lightdark --model_dir models/lightdark/v4" ;;
    traps) echo "--domain lightdark --model_dir models/lightdark/v4 --spurious_traps" ;;
    *) echo "unknown case '$1' (floor, lightdark, traps)" >&2; exit 2 ;;
  esac
}

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)" | tee "$out/load.txt"
run() {  # run NAME FLAGS...
  local name=$1; shift
  nice -n 5 "$build/bin/vts-eval" --episodes "$episodes" --seed "$seed" --jobs 1 \
    --json "$out/raw/$name.json" "$@" >/dev/null
}
for c in $cases; do
  for t in $threads; do
    for b in $budgets; do
      echo "$c threads=$t budget=${b}ms"
      # Queries high enough that the budget is what stops every search.
      run "$c-t$t-b$b" $(case_flags "$c") --threads "$t" --time_budget_ms "$b" --queries 100000
    done
    for q in $queries; do
      echo "$c threads=$t queries=$q"
      run "$c-t$t-q$q" $(case_flags "$c") --threads "$t" --queries "$q"
    done
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/load.txt"

/usr/bin/python3 - "$out" "$cases" "$threads" "$budgets" "$queries" <<'EOF'
import json, sys
out, cases, threads, budgets, queries = sys.argv[1], *[a.split() for a in sys.argv[2:]]
names = {"floor": "floor/v3", "lightdark": "lightdark/v4", "traps": "lightdark/v4 traps"}
cols = ["domain", "threads", "{x}", "success", "success_se", "reward", "reward_se", "steps",
        "steps_se", "plan_p50_ms", "plan_p90_ms"]
md = []
for sweep, xs, key in (("budget", budgets, "b"), ("queries", queries, "q")):
    x = "budget_ms" if sweep == "budget" else "queries"
    rows = []
    for c in cases:
        for t in threads:
            for v in xs:
                r = json.load(open(f"{out}/raw/{c}-t{t}-{key}{v}.json"))
                rows.append([names[c], t, v, 100 * r["success_rate"], 100 * r["success_rate_se"],
                             r["reward_mean_all"], r["reward_se_all"], r["steps_mean_all"], r["steps_se_all"],
                             r["plan_ms_p50"], r["plan_ms_p90"]])
    header = [h.format(x=x) for h in cols]
    with open(f"{out}/anytime-{sweep}.tsv", "w") as f:
        f.write("\t".join(header) + "\n")
        for row in rows:
            f.write("\t".join(str(v) for v in row) + "\n")
    md.append(f"| domain | threads | {x} | success % | reward | steps | plan p50 ms | plan p90 ms |")
    md.append("|---|---|---|---|---|---|---|---|")
    for d, t, v, s, sse, rw, rse, st, stse, p50, p90 in rows:
        md.append(f"| {d} | {t} | {v} | {s:.1f} ± {sse:.1f} | {rw:.1f} ± {rse:.1f} | "
                  f"{st:.1f} ± {stse:.1f} | {p50:.2f} | {p90:.2f} |")
    md.append("")
open(f"{out}/anytime-tables.md", "w").write("\n".join(md))
EOF
"$build/bin/vts-curves" --table "$out/anytime-budget.tsv" --x budget_ms \
  --x_label "time budget per decision, ms" --out "$out/anytime-budget.png" \
  --title "Anytime curves: $episodes episodes per point, seed $seed"
"$build/bin/vts-curves" --table "$out/anytime-queries.tsv" --x queries \
  --x_label "queries per decision" --out "$out/anytime-queries.png" \
  --title "Query-count sweep: $episodes episodes per point, seed $seed"
echo "wrote $out/anytime-tables.md, $out/anytime-budget.png, $out/anytime-queries.png"
