#!/usr/bin/env python3
"""Summarises the JUnit XML files catkin writes for gtest and rostest runs.

Prints one line per test suite, every failing test case with its message, and last the line
'N passed, N failed' (', N skipped' when some were). Exits 1 when a test failed or none ran.
"""
import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET


# How much of a failing case's messages the summary shows: CI keeps only this summary, and a
# gtest message's first line is just file:line.
MAX_PROBLEMS = 3
MAX_CHARS = 500  # per failure


def describe(problems):
    """The first failures of a test case, each on one line (cut at MAX_CHARS), joined with ' | '."""
    parts = []
    for problem in problems[:MAX_PROBLEMS]:
        message = (problem.get("message") or problem.text or "").strip()
        text = " / ".join(line.strip() for line in message.splitlines() if line.strip())
        parts.append(text if len(text) <= MAX_CHARS else text[:MAX_CHARS] + "...")
    if len(problems) > MAX_PROBLEMS:
        parts.append(f"and {len(problems) - MAX_PROBLEMS} more")
    return " | ".join(parts)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results_dir", help="folder of catkin's test_results")
    args = parser.parse_args()
    passed = failed = skipped = 0
    for path in sorted(glob.glob(os.path.join(args.results_dir, "**", "*.xml"), recursive=True)):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as error:
            print(f"  FAIL {os.path.basename(path)}: unreadable result file ({error})")
            failed += 1
            continue
        cases = root.iter("testcase")
        suite_pass = suite_fail = suite_skip = 0
        for case in cases:
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            problems = case.findall("failure") + case.findall("error")
            if problems:
                suite_fail += 1
                print(f"  FAIL {name}: {describe(problems)}")
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                suite_skip += 1
            else:
                suite_pass += 1
        if suite_pass + suite_fail + suite_skip == 0:
            # A suite with no test case: a binary that crashed before writing any, or a
            # rostest whose launch failed.
            if root.get("failures", "0") != "0" or root.get("errors", "0") != "0":
                print(f"  FAIL {os.path.basename(path)}: no test case ran")
                suite_fail = 1
        print(f"{os.path.basename(path)}: {suite_pass} passed, {suite_fail} failed"
              + (f", {suite_skip} skipped" if suite_skip else ""))
        passed += suite_pass
        failed += suite_fail
        skipped += suite_skip
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
