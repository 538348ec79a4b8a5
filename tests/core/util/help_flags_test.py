#!/usr/bin/env python3
"""Every binary's --help and --helpshort list its own flags (core/util/command_line.h), including
those of the shared files it links, and not abseil's; abseil's default printed "No flags matched"
for every vts binary.

Arguments: BINARY=FLAG[,FLAG...] for each binary, the flags its help must list."""
import subprocess
import sys


def main():
    failures = []
    for spec in sys.argv[1:]:
        binary, flags = spec.split("=", 1)
        for mode in ("--help", "--helpshort"):
            out = subprocess.run([binary, mode], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 text=True, timeout=60).stdout
            where = f"{binary} {mode}"
            if "No flags matched" in out:
                failures.append(f"{where}: says 'No flags matched'")
            for flag in flags.split(","):
                if f"--{flag} (" not in out:
                    failures.append(f"{where}: does not list --{flag}")
            if "--fromenv (" in out:
                failures.append(f"{where}: lists abseil's own flags (--fromenv)")
    for f in failures:
        print(f)
    if failures:
        sys.exit(1)
    print(f"ok: {len(sys.argv) - 1} binaries list their own flags")


if __name__ == "__main__":
    main()
