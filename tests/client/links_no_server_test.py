#!/usr/bin/env python3
"""The client binaries talk to a server only over the wire: none of them may contain or import a
symbol of the server (vts::server::) or of prometheus, the server's metrics library. Reads every
symbol, defined and undefined, static and dynamic, so a statically linked server library and a
shared prometheus library are both caught."""
import argparse
import subprocess
import sys

FORBIDDEN = ("vts::server::", "prometheus::")


def symbols(binary):
    names = []
    for extra in ([], ["-D"]):
        out = subprocess.run(["nm", "-C", *extra, binary], capture_output=True, text=True,
                             timeout=60)
        if out.returncode != 0 and "no symbols" not in out.stderr:
            sys.exit(f"FAIL: nm {binary}: {out.stderr.strip()}")
        names += out.stdout.splitlines()
    return names


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binaries", nargs="+")
    args = parser.parse_args()
    failed = False
    for binary in args.binaries:
        names = symbols(binary)
        if not names:
            sys.exit(f"FAIL: {binary} has no symbol table to check")
        bad = [n for n in names if any(f in n for f in FORBIDDEN)]
        if bad:
            failed = True
            print(f"FAIL: {binary} holds {len(bad)} server/prometheus symbols, e.g.:")
            for n in bad[:5]:
                print("   ", n.strip())
        else:
            print(f"ok: {binary}: {len(names)} symbols, none of the server's")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
