"""Exit 1 unless two JSON files are equal apart from the keys named after them.

Usage: same_json.py A B [IGNORED...]   (floats compared exactly: same bits, same text)
IGNORED is a top-level key, or **/PATTERN: every key at any depth that matches the shell
pattern (for example **/*seconds* for the timings inside every run).
"""
import fnmatch
import json
import sys

a, b = (json.load(open(path)) for path in sys.argv[1:3])
top = [k for k in sys.argv[3:] if not k.startswith("**/")]
anywhere = [k[3:] for k in sys.argv[3:] if k.startswith("**/")]


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items()
                if not any(fnmatch.fnmatchcase(k, p) for p in anywhere)}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


for key in top:
    a.pop(key, None)
    b.pop(key, None)
a, b = strip(a), strip(b)
if a != b:
    diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    sys.exit(f"{sys.argv[1]} and {sys.argv[2]} differ in: {', '.join(diff)}")
