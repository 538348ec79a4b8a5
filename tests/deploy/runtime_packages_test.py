#!/usr/bin/env python3
"""deploy/Dockerfile's package lists are real and sufficient.

1. Every stage's `apt-get install` list resolves on this Debian release (`apt-get install
   --simulate`), so a misspelt or renamed package fails here rather than in an image build.
2. The runtime stage's list covers every shared library that the given binaries load directly
   (readelf NEEDED → path via ldd → package via dpkg -S): a library added to the build without its
   runtime package fails here rather than at container start.
Exit 77 (skipped) when apt has no package lists to resolve against.
"""
import argparse
import os
import re
import subprocess
import sys

from check_report import report

# Packages every Debian base image has (Essential/required), so the runtime stage needs not list.
BASE_IMAGE_PACKAGES = {"libc6", "libgcc-s1"}


def logical_lines(text):
    joined, current = [], ""
    for raw in text.splitlines():
        line = raw.rstrip()
        if line.lstrip().startswith("#"):
            continue
        if line.endswith("\\"):
            current += line[:-1] + " "
            continue
        joined.append(current + line)
        current = ""
    if current:
        joined.append(current)
    return joined


def install_lists(dockerfile_text):
    """{stage name: [packages]} from every `apt-get install` in each stage's RUN lines."""
    stages, stage = {}, None
    for line in logical_lines(dockerfile_text):
        words = line.split()
        if not words:
            continue
        if words[0].upper() == "FROM":
            stage = words[3] if len(words) >= 4 and words[2].upper() == "AS" else f"#{len(stages)}"
            stages.setdefault(stage, [])
        elif words[0].upper() == "RUN" and stage is not None:
            for command in re.split(r"&&|;|\|\|", line):
                tokens = command.split()
                if "apt-get" in tokens and "install" in tokens:
                    after = tokens[tokens.index("install") + 1:]
                    stages[stage] += [t for t in after if not t.startswith("-")]
    return stages


def apt_has_lists():
    out = subprocess.run(["apt-cache", "policy", "libc6"], capture_output=True, text=True).stdout
    return "Candidate:" in out and "(none)" not in out.split("Candidate:")[1].split("\n")[0]


def needed_libraries(binary):
    dynamic = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True, check=True)
    names = re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dynamic.stdout)
    resolved = {}
    for line in subprocess.run(["ldd", binary], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        match = re.match(r"\s*(\S+) => (\S+)", line)
        if match:
            resolved[match.group(1)] = match.group(2)
    return {name: resolved.get(name) for name in names}


def owning_packages(paths):
    """{path: Debian package or None}, in one dpkg query (each one reads the whole database)."""
    # Debian's merged /usr: dpkg knows a file under the name its package shipped it with.
    aliases = {}
    for path in paths:
        for name in {path, os.path.realpath(path)}:
            for candidate in (name, "/usr" + name if name.startswith("/lib/") else name):
                aliases[candidate] = path
    found = subprocess.run(["dpkg", "-S"] + sorted(aliases), capture_output=True, text=True)
    owners = {path: None for path in paths}
    for line in found.stdout.splitlines():
        package, _, file = line.partition(": ")
        if file in aliases:
            owners[aliases[file]] = package.split(":")[0]
    return owners


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--dockerfile", required=True)
    parser.add_argument("--runtime_stage", default="runtime")
    parser.add_argument("binaries", nargs="+", help="binaries the runtime stage runs")
    args = parser.parse_args()
    with open(args.dockerfile) as f:
        stages = install_lists(f.read())
    if args.runtime_stage not in stages or not stages[args.runtime_stage]:
        print(f"FAIL: no apt-get install list in stage '{args.runtime_stage}' of {args.dockerfile}")
        return 1
    if not apt_has_lists():
        print("SKIP: apt has no package lists here (run apt-get update)")
        return 77

    failures = []
    for stage, packages in stages.items():
        if not packages:
            continue
        sim = subprocess.run(["apt-get", "install", "--simulate", "--no-install-recommends"] +
                             packages, capture_output=True, text=True)
        if sim.returncode != 0:
            errors = [l for l in (sim.stdout + sim.stderr).splitlines() if l.startswith("E:")]
            failures.append(f"stage '{stage}': apt-get install --simulate failed: "
                            + "; ".join(errors or [sim.stderr.strip()[:300]]))
        else:
            print(f"ok: stage '{stage}' resolves ({len(packages)} packages)")

    runtime = set(stages[args.runtime_stage]) | BASE_IMAGE_PACKAGES
    needed = {binary: needed_libraries(binary) for binary in args.binaries}
    owners = owning_packages({path for libs in needed.values() for path in libs.values() if path})
    for binary, libraries in needed.items():
        for library, path in libraries.items():
            package = owners.get(path) if path else None
            if path is None:
                failures.append(f"{binary}: {library} is not found by ldd here")
            elif package is None:
                failures.append(f"{binary}: {library} ({path}) belongs to no Debian package")
            elif package not in runtime:
                failures.append(f"{binary}: {library} comes from '{package}', which stage "
                                f"'{args.runtime_stage}' does not install")
    return report(failures, f"stage '{args.runtime_stage}' covers the libraries of "
                            f"{len(args.binaries)} binaries")


if __name__ == "__main__":
    sys.exit(main())
