"""Exit 1 unless two JSON files are equal apart from the top-level keys named after them.

Usage: same_json.py A B [IGNORED_KEY...]   (floats compared exactly: same bits, same text)
"""
import json
import sys

a, b = (json.load(open(path)) for path in sys.argv[1:3])
for key in sys.argv[3:]:
    a.pop(key, None)
    b.pop(key, None)
if a != b:
    diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    sys.exit(f"{sys.argv[1]} and {sys.argv[2]} differ in: {', '.join(diff)}")
