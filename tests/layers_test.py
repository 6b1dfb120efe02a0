#!/usr/bin/env python3
"""The include rules between the top-level folders (ctest `layers`).

The folders are floors, bottom to top:

    common -> sim -> idl -> actor -> learner

A file may include project headers of its own floor or of a floor below it, never of one above.
`idl/` is the DDS contract: copo.idl and the headers fastddsgen generates from it in the build
dir (included as "idl/copo.h", "idl/copoPubSubTypes.h"). The simulator also stays free of
transport and learning: no Fast DDS / Fast CDR or oneDNN headers, nothing of common/dds,
common/nn or common/rl.

Project includes are the quoted ones (`#include "sim/scene.h"`); a quoted name is looked up
beside the including file first, then from the project root, and its floor is its first folder.
Angle-bracket includes are system or library headers and only checked for sim/. tests/ and
deploy/ are exempt, and so is generated code (it lives in the build dir, which is not scanned).

Usage: layers_test.py [PROJECT_ROOT]. Prints one line per violation,
`file:line: includes X (floor F above floor G)`, and exits 1 if there is any.
"""

import os
import re
import sys

FLOORS = ["common", "sim", "idl", "actor", "learner"]
SOURCE_SUFFIXES = (".h", ".hpp", ".hh", ".inl", ".ipp", ".c", ".cc", ".cpp", ".cxx", ".idl")

# What sim/ must not include, of either kind: transport (DDS) and learning.
SIM_FORBIDDEN_SYSTEM = ("fastdds/", "fastrtps/", "fastcdr/", "dnnl", "oneapi/dnnl")
SIM_FORBIDDEN_PROJECT = ("common/dds/", "common/nn/", "common/rl/")

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def include_lines(path):
    """(line number, delimiter, name) of each #include outside a /* */ comment."""
    in_comment = False
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            if in_comment:
                end = line.find("*/")
                if end < 0:
                    continue
                line = line[end + 2:]
                in_comment = False
            match = INCLUDE.match(line)
            if match:
                yield number, match.group(1), match.group(2)
            # A block comment opened (and not closed) on this line hides the lines that follow.
            code = line.split("//", 1)[0]
            if code.rfind("/*") > code.rfind("*/"):
                in_comment = True


def floor_of(root, including_dir, name):
    """The floor a quoted include resolves to, or None when it is under none of them."""
    beside = os.path.normpath(os.path.join(including_dir, name))
    if os.path.isfile(os.path.join(root, beside)):
        relative = beside
    else:
        relative = os.path.normpath(name)  # from the root, or generated into the build dir
    top = relative.split(os.sep, 1)[0]
    return top if top in FLOORS else None


def check(root):
    violations = []
    files = 0
    includes = 0
    for floor in FLOORS:
        for directory, subdirs, names in os.walk(os.path.join(root, floor)):
            subdirs.sort()
            for name in sorted(names):
                if not name.endswith(SOURCE_SUFFIXES):
                    continue
                path = os.path.join(directory, name)
                relative = os.path.relpath(path, root)
                files += 1
                for number, delimiter, included in include_lines(path):
                    where = f"{relative}:{number}: includes {included}"
                    if delimiter == "<":
                        if floor == "sim" and included.startswith(SIM_FORBIDDEN_SYSTEM):
                            violations.append(f"{where} (sim must not include DDS or learning headers)")
                        continue
                    includes += 1
                    target = floor_of(root, os.path.dirname(relative), included)
                    if target is None:
                        violations.append(f"{where} (under none of the floors {', '.join(FLOORS)})")
                    elif FLOORS.index(target) > FLOORS.index(floor):
                        violations.append(f"{where} (floor {target} above floor {floor})")
                    elif floor == "sim" and included.startswith(SIM_FORBIDDEN_PROJECT):
                        violations.append(f"{where} (sim must not include DDS or learning code)")
    return files, includes, violations


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), os.pardir))
    files, includes, violations = check(root)
    if files == 0:
        print(f"layers: no source files under {root}; wrong project root?")
        return 1
    for violation in violations:
        print(violation)
    print(f"layers: {files} files, {includes} project includes, {len(violations)} violations "
          f"(floors bottom to top: {' -> '.join(FLOORS)})")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
