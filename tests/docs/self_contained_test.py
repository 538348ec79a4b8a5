#!/usr/bin/env python3
"""The repository explains itself: no file names the spec folder that lives outside it (a reader
of the repository could not follow such a pointer), and every pointer of the form
`docs/<name>.md §N` names a document that exists and a section heading `## §N` (or `### §N`) in
it. Walks the source tree (build folders, out/ and .git skipped), so it needs no git."""
import argparse
import os
import re
import sys

# Spelled in two pieces so that this file does not trip its own check.
OUTSIDE = ("shared" + "/").encode()
SKIPPED_DIRS = {".git", "out", "__pycache__"}
CITATION = re.compile(r"docs/([\w-]+\.md)`?,? §(\d+(?:\.\d+)?)")


def source_files(root):
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not d.startswith("build")]
        for name in files:
            yield os.path.join(folder, name)


def sections(doc_path):
    with open(doc_path, encoding="utf-8") as f:
        return set(re.findall(r"^#{2,3} §(\d+(?:\.\d+)?) ", f.read(), re.MULTILINE))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", required=True, help="the repository's top folder")
    args = parser.parse_args()
    problems = []
    known = {}
    for path in source_files(args.root):
        with open(path, "rb") as f:
            data = f.read()
        rel = os.path.relpath(path, args.root)
        for lineno, line in enumerate(data.split(b"\n"), 1):
            if OUTSIDE in line:
                problems.append(f"{rel}:{lineno}: names the folder outside the repository")
            if b"docs/" not in line:
                continue
            for doc, section in CITATION.findall(line.decode("utf-8", "replace")):
                doc_path = os.path.join(args.root, "docs", doc)
                if doc not in known:
                    known[doc] = sections(doc_path) if os.path.isfile(doc_path) else None
                if known[doc] is None:
                    problems.append(f"{rel}:{lineno}: cites docs/{doc}, which does not exist")
                elif section not in known[doc]:
                    problems.append(f"{rel}:{lineno}: cites docs/{doc} §{section}, "
                                    f"which has no such section")
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
