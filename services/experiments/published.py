#!/usr/bin/env python3
"""The published mission-quality figures (services/experiments/published.csv) against campaigns.

One row per table row that EXPERIMENTS.md and EXPERIMENTS-field.md publish: a set of missions
(Scenario I or II on the Gaussian or the shell field, 100 seeds; or a generated set) run with one
strategy. Every figure is computed from swarmtwin-campaign's campaign.csv, never typed in:

  set                 scenario-1, scenario-2, scenario-1-shell, scenario-2-shell, or gen-S (the
                      missions of `--generate N --seed S`)
  strategy            paper or sweep
  trials              missions in the set
  all_found           missions in which every source was found
  false_declarations  declarations farther than the match radius from every source, summed
  stuck_trials        missions in which some robot was stuck
  ratio               median over missions of the time to the coverage threshold / lower bound
  mean_error_m        mean localisation error over every found source of every mission

A row got worse when it finds every source in fewer missions, declares more false sources, has
more missions with a stuck robot, or a larger ratio or error at the published precision (2 and 3
decimals).

usage:
  published.py summarize CAMPAIGN_CSV...           print the rows (published.csv's format)
  published.py compare PUBLISHED_CSV CAMPAIGN_CSV...
                                                   table published vs now; exit 1 naming every row
                                                   that got worse or is missing
  published.py check-docs PUBLISHED_CSV DOC...     every DOC's published table (between
                                                   <!-- published:begin --> and <!-- published:end -->)
                                                   equals the rows of PUBLISHED_CSV; exit 1 if not
  published.py table PUBLISHED_CSV                 print the docs' published table of PUBLISHED_CSV
  published.py --self-test                         the checks see a planted drift
"""
import csv
import io
import re
import statistics
import sys

FIELDS = ["set", "strategy", "trials", "all_found", "false_declarations", "stuck_trials", "ratio",
          "mean_error_m"]
BEGIN = "<!-- published:begin -->"
END = "<!-- published:end -->"
DOC_HEADER = ("| set | strategy | missions | every source found | false declarations | "
              "missions with a stuck robot | median time to threshold / bound | mean error [m] |")


def set_of(scenario_column):
    """(set, strategy) of a campaign.csv scenario label: gen-S-I/STRATEGY (set gen-S, trial I) or a scenario name."""
    name, _, strategy = scenario_column.rpartition("/")
    generated = re.fullmatch(r"gen-(\d+)-\d+", name)
    return (f"gen-{generated.group(1)}" if generated else name), strategy


def summarize(campaign_csvs):
    groups = {}
    for path in campaign_csvs:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                groups.setdefault(set_of(row["scenario"]), []).append(row)
    rows = []
    for (name, strategy), trials in groups.items():
        errors = [float(t[f"source{k}_error_m"]) for t in trials for k in range(1, 100)
                  if t.get(f"source{k}_found") == "1" and t.get(f"source{k}_error_m")]
        ratios = [float(t["threshold_to_bound_ratio"]) for t in trials if t["threshold_to_bound_ratio"]]
        rows.append({
            "set": name, "strategy": strategy, "trials": len(trials),
            "all_found": sum(t["all_sources_found"] == "1" for t in trials),
            "false_declarations": sum(int(t["unmatched_declarations"]) for t in trials),
            "stuck_trials": sum(int(t["stuck_robots"]) > 0 for t in trials),
            "ratio": f"{statistics.median(ratios):.2f}" if ratios else "",
            "mean_error_m": f"{statistics.mean(errors):.3f}" if errors else "",
        })
    return rows


def read_published(path):
    with open(path, newline="") as f:
        rows = [row for row in csv.DictReader(line for line in f if not line.startswith("#"))]
    for row in rows:
        if list(row.keys()) != FIELDS:
            raise SystemExit(f"{path}: expected the columns {','.join(FIELDS)}, got {','.join(row.keys())}")
    return rows


def worse(published, now):
    """The figures of `now` that are worse than `published`, as 'name published -> now'."""
    found = []
    for name, larger_is_worse in (("all_found", False), ("false_declarations", True),
                                  ("stuck_trials", True), ("ratio", True), ("mean_error_m", True)):
        p, n = float(published[name]), float(now[name])
        if (n > p) if larger_is_worse else (n < p):
            found.append(f"{name} {published[name]} -> {now[name]}")
    if int(now["trials"]) != int(published["trials"]):
        found.append(f"trials {published['trials']} -> {now['trials']}")
    return found


def compare(published_path, campaign_csvs, out=sys.stdout):
    published = read_published(published_path)
    now = {(r["set"], r["strategy"]): r for r in summarize(campaign_csvs)}
    print("| set | strategy | every source found | false declarations | stuck | ratio | mean error [m] | verdict |",
          file=out)
    print("|---|---|---|---|---|---|---|---|", file=out)
    failures = []
    for p in published:
        key = (p["set"], p["strategy"])
        n = now.get(key)
        if n is None:
            failures.append(f"{key[0]}/{key[1]}: not run")
            print(f"| {key[0]} | {key[1]} | {p['all_found']}/{p['trials']} -> ? | | | | | NOT RUN |", file=out)
            continue
        bad = worse(p, n)
        verdict = "WORSE" if bad else ("same" if all(str(p[f]) == str(n[f]) for f in FIELDS[2:]) else "better")
        print(f"| {key[0]} | {key[1]} | {p['all_found']}/{p['trials']} -> {n['all_found']}/{n['trials']} "
              f"| {p['false_declarations']} -> {n['false_declarations']} | {p['stuck_trials']} -> {n['stuck_trials']} "
              f"| {p['ratio']}x -> {n['ratio']}x | {p['mean_error_m']} -> {n['mean_error_m']} | {verdict} |", file=out)
        if bad:
            failures.append(f"{key[0]}/{key[1]}: " + ", ".join(bad))
    for failure in failures:
        print(f"worse: {failure}", file=out)
    return 1 if failures else 0


def doc_table(rows):
    lines = [DOC_HEADER, "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['set']} | {r['strategy']} | {r['trials']} | {r['all_found']} | {r['false_declarations']} "
                     f"| {r['stuck_trials']} | {r['ratio']}x | {r['mean_error_m']} |")
    return lines


def doc_tables(text):
    """The lines of every published table in text."""
    return [[line.strip() for line in block.strip().splitlines() if line.strip().startswith("|")]
            for block in re.findall(re.escape(BEGIN) + r"(.*?)" + re.escape(END), text, re.S)]


def check_docs(published_path, docs, out=sys.stdout):
    expected = doc_table(read_published(published_path))
    failures = []
    for doc in docs:
        with open(doc) as f:
            tables = doc_tables(f.read())
        if not tables:
            failures.append(f"{doc}: no published table ({BEGIN} ... {END})")
        for table in tables:
            if table != expected:
                diff = [f"  doc:  {a}\n  file: {b}" for a, b in zip(table + [""] * len(expected),
                                                                      expected + [""] * len(table)) if a != b]
                failures.append(f"{doc}: the published table differs from {published_path}:\n" + "\n".join(diff))
    for failure in failures:
        print(failure, file=out)
    return 1 if failures else 0


def self_test():
    import os
    import tempfile
    header = "scenario,seed,threshold_to_bound_ratio,all_sources_found,stuck_robots,unmatched_declarations," \
             "source1_found,source1_error_m,source2_found,source2_error_m\n"
    trials = ["gen-5-0/sweep,1,1.5,1,0,0,1,0.02,1,0.04\n", "gen-5-1/sweep,1,1.7,0,0,1,1,0.03,0,\n"]
    with tempfile.TemporaryDirectory() as tmp:
        campaign = os.path.join(tmp, "campaign.csv")
        with open(campaign, "w") as f:
            f.write(header + "".join(trials))
        (row,) = summarize([campaign])
        assert row == {"set": "gen-5", "strategy": "sweep", "trials": 2, "all_found": 1, "false_declarations": 1,
                       "stuck_trials": 0, "ratio": "1.60", "mean_error_m": "0.030"}, row
        published = os.path.join(tmp, "published.csv")
        with open(published, "w") as f:
            f.write("# a comment\n" + ",".join(FIELDS) + "\n" + "gen-5,sweep,2,2,0,0,1.60,0.030\n")
        report = io.StringIO()
        assert compare(published, [campaign], report) == 1
        assert "worse: gen-5/sweep: all_found 2 -> 1, false_declarations 0 -> 1" in report.getvalue(), report.getvalue()
        with open(published, "w") as f:
            f.write(",".join(FIELDS) + "\n" + "gen-5,sweep,2,1,1,0,1.60,0.030\ngen-1,paper,200,133,11,0,4.00,0.050\n")
        report = io.StringIO()
        assert compare(published, [campaign], report) == 1 and "worse: gen-1/paper: not run" in report.getvalue()
        doc = os.path.join(tmp, "doc.md")
        table = "\n".join(doc_table(read_published(published)))
        with open(doc, "w") as f:
            f.write(f"text\n{BEGIN}\n{table}\n{END}\n")
        assert check_docs(published, [doc], io.StringIO()) == 0
        with open(doc, "w") as f:
            f.write(f"text\n{BEGIN}\n{table.replace('| 133 |', '| 134 |')}\n{END}\n")
        report = io.StringIO()
        assert check_docs(published, [doc], report) == 1 and "| 134 |" in report.getvalue(), report.getvalue()
        with open(doc, "w") as f:
            f.write("no table\n")
        assert check_docs(published, [doc], io.StringIO()) == 1
    print("published.py self-test: ok")
    return 0


def main(argv):
    if argv[1:2] == ["--self-test"]:
        return self_test()
    if len(argv) >= 3 and argv[1] == "summarize":
        writer = csv.DictWriter(sys.stdout, FIELDS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(summarize(argv[2:]))
        return 0
    if len(argv) == 3 and argv[1] == "table":
        print("\n".join(doc_table(read_published(argv[2]))))
        return 0
    if len(argv) >= 4 and argv[1] == "compare":
        return compare(argv[2], argv[3:])
    if len(argv) >= 4 and argv[1] == "check-docs":
        return check_docs(argv[2], argv[3:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
