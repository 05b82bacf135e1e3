#!/usr/bin/env python3
"""Judges one tier's ctest run from its JUnit report (ctest --output-junit): a required tier fails
when it registered no test or when any test was skipped (SKIP_RETURN_CODE, a GTEST_SKIP, a
SKIP_REGULAR_EXPRESSION match), naming each skipped test and the reason it printed. scripts/test
calls it for every tier but the optional ones; ctest itself counts a skip as a pass.

  ctest_report.py TIER JUNIT.xml    exit 0: tests ran and none skipped; 1: otherwise (printed)
  ctest_report.py --self-test       proves the check sees a skip of each kind and an empty tier
"""
import sys
import tempfile
import xml.etree.ElementTree as ET

_MAX_REASON_LINES = 4


def skip_reason(output):
    """What a skipped test printed about why: GoogleTest's message after "Skipped", else the
    last lines it printed (a script that exits with SKIP_RETURN_CODE says why last)."""
    lines = output.splitlines()
    for i, line in enumerate(lines):
        if line.rstrip().endswith(": Skipped"):
            reason = []
            for following in lines[i + 1:]:
                if not following.strip() or following.startswith("[  SKIPPED ]"):
                    break
                reason.append(following.strip())
            return " / ".join(reason) or "GTEST_SKIP without a message"
    printed = [line.strip() for line in lines if line.strip()]
    if not printed:
        return "it printed nothing"
    return " / ".join(printed[-_MAX_REASON_LINES:])


def judge(tier, junit_path):
    """Returns the problems of one tier's run, one line each; empty if it is a real pass."""
    try:
        suite = ET.parse(junit_path).getroot()
    except (OSError, ET.ParseError) as e:
        return [f'tier "{tier}": no readable ctest JUnit report at {junit_path}: {e}']
    cases = suite.findall("testcase")
    if not cases:
        return [f'tier "{tier}" registered no test (a label nothing carries, or tests this '
                f'configuration does not build); a required tier must run tests']
    problems = []
    for case in cases:
        skipped = case.find("skipped")
        if case.get("status") != "notrun" and skipped is None:
            continue
        how = skipped.get("message", "") if skipped is not None else case.get("status", "")
        out = case.find("system-out")
        reason = skip_reason(out.text if out is not None and out.text else "")
        problems.append(f'tier "{tier}": test {case.get("name")} was skipped ({how}): {reason}')
    return problems


def _report(tier, junit_path):
    problems = judge(tier, junit_path)
    for p in problems:
        print(f"scripts/test: {p}", file=sys.stderr)
    return 1 if problems else 0


_SELF_TEST = """<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="(empty)" tests="4" failures="0" disabled="0" skipped="2">
  <testcase name="ran" status="run"><system-out>[  PASSED  ] 1 test.</system-out></testcase>
  <testcase name="multihost_mission" status="notrun"><skipped message="SKIP_RETURN_CODE=77"/>
    <system-out>setting up\nmultihost: cannot create network namespaces here (not root)\n</system-out></testcase>
  <testcase name="McapWriter.FullDisk" status="notrun"><skipped message="SKIP_REGULAR_EXPRESSION_MATCHED"/>
    <system-out>[ RUN      ] McapWriter.FullDisk\nmcap_test.cpp:299: Skipped\nno /dev/full\n\n[  SKIPPED ] McapWriter.FullDisk (0 ms)\n</system-out></testcase>
  <testcase name="also_ran" status="run"><system-out>[  SKIPPED ] is only text here</system-out></testcase>
</testsuite>
"""


def self_test():
    failures = []

    def expect(condition, what):
        if not condition:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        path = f"{tmp}/skips.xml"
        with open(path, "w", encoding="utf-8") as f:
            f.write(_SELF_TEST)
        problems = judge("demo", path)
        expect(len(problems) == 2, f"two skips expected, got {problems}")
        expect(any("multihost_mission was skipped (SKIP_RETURN_CODE=77): setting up / multihost: cannot "
                   "create network namespaces here (not root)" in p for p in problems),
               f"the SKIP_RETURN_CODE skip and its reason: {problems}")
        expect(any("McapWriter.FullDisk was skipped (SKIP_REGULAR_EXPRESSION_MATCHED): no /dev/full" in p
                   for p in problems), f"the GTEST_SKIP and its message: {problems}")

        empty = f"{tmp}/empty.xml"
        with open(empty, "w", encoding="utf-8") as f:
            f.write('<?xml version="1.0"?>\n<testsuite name="(empty)" tests="0"/>\n')
        problems = judge("nosuchtier", empty)
        expect(len(problems) == 1 and 'tier "nosuchtier" registered no test' in problems[0],
               f"an empty tier: {problems}")

        problems = judge("demo", f"{tmp}/missing.xml")
        expect(len(problems) == 1 and "no readable ctest JUnit report" in problems[0], f"no report: {problems}")

        clean = f"{tmp}/clean.xml"
        with open(clean, "w", encoding="utf-8") as f:
            f.write('<testsuite tests="1"><testcase name="ran" status="run"/></testsuite>\n')
        expect(judge("demo", clean) == [], "a tier whose tests all ran passes")
    for f in failures:
        print(f"ctest_report self-test: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(_report(sys.argv[1], sys.argv[2]))
