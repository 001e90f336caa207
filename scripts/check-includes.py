#!/usr/bin/env python3
"""The include rule the build enforces (cmake/CheckIncludes.cmake runs this at configure time):
a target's files include only headers of the target itself and of the targets it links, so
including another layer's private header (a thin client including the renderer's, core
including the server's) fails the configuration, naming the file, the header and the targets.

    python3 scripts/check-includes.py TARGETS_FILE SOURCE_ROOT GENERATED_ROOT

TARGETS_FILE has a line per target: name, its sources (absolute, ';'-separated), the targets it
links directly or not (';'-separated), its source folder; tab-separated.

A header belongs to the target that compiles the source of the same name (a/b/store.h to
whatever compiles a/b/store.cpp); a header with no such source belongs to every target
with sources in its folder, and to a target with no sources (an interface library such as
kernels/) every header under the target's folder.
"""
import os
import re
import sys
from collections import defaultdict

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE_EXT = (".cpp", ".cc", ".cu")
HEADER_EXT = (".h", ".cuh", ".hpp")


def stem(path):
    return os.path.splitext(path)[0]


def main(targets_file, source_root, generated_root):
    roots = [os.path.realpath(source_root), os.path.realpath(generated_root)]

    def relative(path):
        p = os.path.realpath(path)
        # The generated root first: it may lie inside the source tree (a build folder there).
        for r in (roots[1], roots[0]):
            if p.startswith(r + os.sep):
                return os.path.relpath(p, r)
        return None

    targets = {}
    for line in open(targets_file, encoding="utf-8"):
        name, sources, links, folder = (line.rstrip("\n").split("\t") + ["", "", ""])[:4]
        targets[name] = {
            "sources": [s for s in sources.split(";") if s],
            "links": set(l for l in links.split(";") if l),
            "folder": relative(folder) or "",
        }
    by_stem = defaultdict(set)     # "a/b/store" -> the targets compiling a/b/store.cpp
    by_folder = defaultdict(set)   # "a/b" -> the targets with sources there
    whole_folders = {}             # interface targets: folder -> target
    for name, t in targets.items():
        rels = [relative(s) for s in t["sources"]]
        rels = [r for r in rels if r and r.endswith(SOURCE_EXT)]
        for r in rels:
            by_stem[stem(r)].add(name)
            by_folder[os.path.dirname(r)].add(name)
        if not rels and t["folder"]:
            whole_folders[t["folder"]] = name

    def owners(header):
        if stem(header) in by_stem:
            return by_stem[stem(header)]
        for folder, name in whole_folders.items():
            if header.startswith(folder + "/"):
                return {name}
        return by_folder.get(os.path.dirname(header), set())

    def resolve(includer_rel, name):
        here = os.path.join(os.path.dirname(includer_rel), name)
        for candidate in (here, name):
            for r in roots:
                if os.path.isfile(os.path.join(r, candidate)):
                    return os.path.normpath(candidate)
        if stem(name) in by_stem:  # generated, not made yet
            return name
        return None

    problems = []
    for name, t in sorted(targets.items()):
        allowed = t["links"] | {name}
        files = set()
        for s in t["sources"]:
            r = relative(s)
            if r is None or r.startswith("..") or not os.path.isfile(os.path.join(roots[0], r)):
                continue  # generated or outside the tree
            files.add(r)
            for ext in HEADER_EXT:
                if os.path.isfile(os.path.join(roots[0], stem(r) + ext)):
                    files.add(stem(r) + ext)
        for f in sorted(files):
            with open(os.path.join(roots[0], f), encoding="utf-8", errors="replace") as src:
                text = src.read()
            for inc in INCLUDE.findall(text):
                header = resolve(f, inc)
                if header is None:
                    continue
                own = owners(header)
                if own and not (own & allowed):
                    problems.append(f"{f} (target {name}) includes {inc}, a header of "
                                    f"{', '.join(sorted(own))}, which {name} does not link")
    for p in problems:
        print(f"include rule broken: {p}")
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
