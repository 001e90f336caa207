#!/usr/bin/env python3
"""Fails when the docs or the code's comments name a path of the repository that does not exist,
or when a README links outside the repository. Paths are recognised as words that start with one
of the top-level folders (core/backend/backend.h, server/session.*, tests/data/fuzz/); globs must
match something; build outputs (build/, bundle/, out/) are not checked.

    python3 scripts/check-paths.py        (from anywhere in the repository)
"""
import glob
import os
import re
import subprocess
import sys

ROOT = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                      check=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
TOP = ("client", "core", "kernels", "server", "proto", "deploy", "tests", "scripts", "docs",
       "data", "cmake")
PATH = re.compile(r"(?<![\w/.$-])((?:%s)/[A-Za-z0-9_.*/+-]*[A-Za-z0-9_*/])" % "|".join(TOP))
COMMENT = {
    ".h": r"//.*", ".cpp": r"//.*", ".cu": r"//.*", ".cuh": r"//.*", ".proto": r"//.*",
    ".sh": r"#.*", ".py": r"#.*", ".cmake": r"#.*", ".txt": r"#.*", ".yaml": r"#.*",
}
OUTSIDE_LINK = re.compile(r"\]\((?:[a-z]+://|\.\./|/)[^)]*\)")


def texts(path):
    """The parts of a file that name paths: all of a Markdown file, the comments of code."""
    with open(path, encoding="utf-8", errors="replace") as f:
        body = f.read()
    ext = os.path.splitext(path)[1]
    if ext == ".md":
        return body
    if os.path.basename(path) == "CMakeLists.txt":
        ext = ".txt"
    pattern = COMMENT.get(ext)
    return "\n".join(re.findall(pattern, body)) if pattern else ""


PLACEHOLDER = re.compile(r"\b[A-Z][A-Z_]+\b")  # TARGET, NAME: any name there


def exists(name, folder):
    """From the repository's root, or from the folder of the file that names it or one above it.
    A placeholder (tests/data/fuzz-regressions/TARGET/) needs what comes before it."""
    name = name.rstrip(".")
    placeholder = PLACEHOLDER.search(name)
    if placeholder:
        name = name[:placeholder.start()]
    bases = [ROOT]
    while folder:
        bases.append(os.path.join(ROOT, folder))
        folder = os.path.dirname(folder)
    for base in bases:
        path = os.path.join(base, name)
        if glob.glob(path) if "*" in name else os.path.exists(path):
            return True
    return False


def main():
    files = subprocess.run(["git", "ls-files"], capture_output=True, text=True, check=True,
                           cwd=ROOT).stdout.split()
    problems = []
    for rel in files:
        full = os.path.join(ROOT, rel)
        if not os.path.isfile(full):
            continue
        text = texts(full)
        for line_no, line in enumerate(text.splitlines(), 1):
            for m in PATH.finditer(line):
                name = m.group(1)
                if not exists(name, os.path.dirname(rel)):
                    problems.append(f"{rel}: names {name}, which does not exist")
            if os.path.basename(rel) == "README.md":
                for link in OUTSIDE_LINK.findall(line):
                    problems.append(f"{rel}: links outside the repository: {link}")
    for p in sorted(set(problems)):
        print(p)
    print(f"check-paths: {len(files)} files, {len(set(problems))} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
