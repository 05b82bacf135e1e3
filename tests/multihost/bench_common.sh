# Shared by the shard benchmarks (shard_bench.sh, shard_bed_bench.sh): sourced, not run.

# patch_scenario REPO SIDE OUT: Scenario I's parameters on a flat SIDE m x SIDE m patch with one
# source in the middle, written to OUT.
patch_scenario() {
  python3 - "$1/config/scenarios/scenario-1.json" "$3" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
side = float(sys.argv[3])
d["name"] = f"patch-{side:g}m"
d["surface"] = {"kind": "plane", "u_length_m": side, "v_length_m": side}
d["sources"] = [{"uv_m": [side / 2, side / 2], "peak_mps2": 0.0005, "sigma_u_m": 0.35, "sigma_v_m": 0.7}]
json.dump(d, open(sys.argv[2], "w"))
EOF
}

# rss_of PID...: the processes' resident memory, "mean [max]" MiB ("-" if none is running).
rss_of() {
  for p in "$@"; do awk '/^VmRSS:/ { print $2 / 1024 }' "/proc/$p/status" 2>/dev/null; done |
    awk '{ s += $1; if ($1 > m) m = $1 } END { if (NR) printf "%.1f [%.1f]", s / NR, m; else print "-" }'
}

# latency_row LOG M WIDTH: "M  topic p50  topic p99  query p50  query p99" (ms) from a
# swarmtwin-loadgen JSON result with latency probes ("-" where the run has none).
latency_row() {
  python3 - "$1" "$2" "$3" <<'EOF'
import json, sys
lines = [l for l in open(sys.argv[1]) if l.startswith("{")]
d = json.loads(lines[-1]) if lines else {}
f = lambda k, q: "%.2f" % d[k][q] if d and d.get(k) and d[k].get(q) is not None else "-"
print(("%-" + sys.argv[3] + "s %12s %12s %12s %12s") % (sys.argv[2], f("latency_status_topic_ms", "p50"),
      f("latency_status_topic_ms", "p99"), f("latency_query_ms", "p50"), f("latency_query_ms", "p99")))
EOF
}
