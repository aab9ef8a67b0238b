#!/usr/bin/env python3
"""Checks that each layer of poise_core includes only the layers it may use
(native/src/<layer>/README.md says the same): every `#include "poise/L/..."`
in native/src/<layer>/ and native/include/poise/<layer>/. Also checks that
every poise_core header and source is in a layer folder, and that poise_core
never includes poise_eval's or poise_learn's headers.

    scripts/check_layers.py [NATIVE_DIR]

Prints each offending include with its file and line; exit 1 if any.
"""

import os
import re
import sys

# What each layer may include besides itself (a DAG: rig at the bottom).
MAY_USE = {
    "rig": set(),
    "io": {"rig"},
    "measure": {"rig"},
    "net": {"rig"},
    "motion": {"rig", "net", "measure"},
    "target": {"rig", "io"},
}
INCLUDE = re.compile(r'^\s*#include "poise/([a-z_]+)/[a-z_]+\.h"', re.M)


def problems(native):
    out = []
    for base in (os.path.join(native, "src"), os.path.join(native, "include", "poise")):
        for entry in sorted(os.listdir(base)):
            path = os.path.join(base, entry)
            if not os.path.isdir(path):
                out.append("%s: not in a layer folder (%s)" % (path, ", ".join(MAY_USE)))
                continue
            if entry not in MAY_USE:
                out.append("%s: a folder that is not a layer (%s)" % (path, ", ".join(MAY_USE)))
                continue
            for name in sorted(os.listdir(path)):
                if not name.endswith((".h", ".cpp")):
                    continue
                file = os.path.join(path, name)
                text = open(file).read()
                for m in INCLUDE.finditer(text):
                    used = m.group(1)
                    if used != entry and used not in MAY_USE[entry]:
                        line = text.count("\n", 0, m.start()) + 1
                        allowed = ", ".join(sorted(MAY_USE[entry])) or "no other layer"
                        out.append("%s:%d: %s/ includes poise/%s/ (it may use %s)"
                                   % (file, line, entry, used, allowed))
    return out


def main():
    native = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "native")
    found = problems(os.path.normpath(native))
    for p in found:
        print(p)
    if found:
        print("FAIL: %d include(s) cross the layers (scripts/check_layers.py MAY_USE)" % len(found))
        return 1
    print("OK: every poise_core include stays within its layer's uses")
    return 0


if __name__ == "__main__":
    sys.exit(main())
