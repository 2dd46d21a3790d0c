#!/usr/bin/env python3
"""compare_studies.py A B: two Monte Carlo study directories hold the same set of trials and
reference runs with the same results (wall-clock timings aside), none twice. Prints the number of
records; exits non-zero with a one-line reason otherwise."""
import json, sys
def load(d):
    out, lines = {}, 0
    for name in ("trials.jsonl", "filter.jsonl"):
        for l in open(d + "/" + name):
            j = json.loads(l)
            for k in ("planning_s", "first_solution_s"):
                j.pop(k, None)
            key = (name, j["zones"], j["scenario"], j.get("planner"), j.get("checker"), j.get("threads", 1))
            if key in out:
                sys.exit("%s: %s appears twice" % (d, key))
            out[key] = j
    return out
a, b = load(sys.argv[1]), load(sys.argv[2])
if a != b:
    diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    sys.exit("%s and %s differ: %d records, first %s" % (sys.argv[1], sys.argv[2], len(diff), diff[:1]))
print(len(a))
