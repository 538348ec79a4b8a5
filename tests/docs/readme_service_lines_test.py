#!/usr/bin/python3
"""The README's "start the service and drive it" lines work as printed: the fenced block between
the `service-lines:begin` and `service-lines:end` markers is run verbatim by bash -e in a fresh
directory laid out like a checkout after the build (build/bin -> the build tree's binaries,
models/ -> the shipped bundles, copies of client/python and proto/ so that pip's in-tree build
writes nothing into the source tree). The only thing set from outside is VTS_PORT, which the
block documents. Checks exit 0 (the block ends by waiting for the SIGTERM-drained server), the
health line, the remote episodes' summary, report and pictures, and the Python client's episode.
Every wait is bounded: the block's own (vts-health --wait_s) and this test's timeout, after which
the block's whole process group is killed.

  readme_service_lines_test.py --readme README.md --repo ROOT --bin_dir build/bin --workdir DIR
"""
import argparse
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile

BEGIN = "<!-- service-lines:begin -->"
END = "<!-- service-lines:end -->"
TIMEOUT_SCALE = float(os.environ.get("VTS_TIMEOUT_SCALE", "1"))


def fail(message):
    print("FAIL:", message, flush=True)
    sys.exit(1)


def service_lines(readme_path):
    with open(readme_path, encoding="utf-8") as f:
        text = f.read()
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        fail(f"{readme_path} needs exactly one {BEGIN} and one {END}")
    between = text[text.index(BEGIN) + len(BEGIN):text.index(END)]
    fence = re.fullmatch(r"\s*```sh\n(.*?)```\s*", between, re.DOTALL)
    if fence is None:
        fail(f"between the markers of {readme_path} there must be one ```sh fenced block and "
             f"nothing else; found {between[:80]!r}")
    return fence.group(1)


def checkout_like(root, repo, bin_dir):
    os.makedirs(os.path.join(root, "build"))
    os.symlink(os.path.abspath(bin_dir), os.path.join(root, "build", "bin"))
    os.symlink(os.path.join(repo, "models"), os.path.join(root, "models"))
    shutil.copytree(os.path.join(repo, "proto"), os.path.join(root, "proto"))
    shutil.copytree(os.path.join(repo, "client", "python"), os.path.join(root, "client", "python"),
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_block(block, cwd):
    env = dict(os.environ, VTS_PORT=str(free_port()))
    print(f"+ (in {cwd}, VTS_PORT={env['VTS_PORT']}) bash -e\n{block}", flush=True)
    # Output to a file, not a pipe: a block that fails half-way leaves vts-server (which inherits
    # stdout) running, and a pipe would stay open until it died. Its own process group, so that
    # the server goes down with the block.
    output_path = os.path.join(cwd, "block.out")
    with open(output_path, "w") as output_file:
        proc = subprocess.Popen(["bash", "-e", "-c", block], cwd=cwd, env=env,
                                stdout=output_file, stderr=subprocess.STDOUT,
                                start_new_session=True)
        try:
            rc = proc.wait(timeout=160 * TIMEOUT_SCALE)
        except subprocess.TimeoutExpired:
            rc = None
        finally:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait()
    with open(output_path, encoding="utf-8", errors="replace") as f:
        output = f.read()
    print(output, flush=True)
    if rc is None:
        fail("the README's service lines did not finish within the timeout")
    return rc, output


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--readme", required=True)
    parser.add_argument("--repo", required=True)
    parser.add_argument("--bin_dir", required=True)
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()

    block = service_lines(args.readme)
    os.makedirs(args.workdir, exist_ok=True)
    root = tempfile.mkdtemp(prefix="readme.", dir=args.workdir)
    checkout_like(root, os.path.abspath(args.repo), args.bin_dir)
    rc, output = run_block(block, root)
    log_path = os.path.join(root, "out", "vts-server.log")
    if rc != 0:
        if os.path.exists(log_path):
            with open(log_path, encoding="utf-8", errors="replace") as f:
                print("vts-server log:\n" + f.read()[-4000:])
        fail(f"the README's service lines exited {rc}")

    expected = {
        "vts-health's SERVING line": r"(?m)^SERVING$",
        "vts-client's remote episodes on floor/v3": r"floor vts/floor/v3 \(remote\)",
        "every remote episode reaching its goal": r"(\d+)/\1 succeeded",
        "the Python client's episode": r"episode 0: reached the goal in \d+ steps",
    }
    for what, pattern in expected.items():
        if re.search(pattern, output) is None:
            fail(f"no {what} in the output (pattern {pattern!r})")

    report_path = os.path.join(root, "out", "remote.json")
    with open(report_path, encoding="utf-8") as f:
        report = json.load(f)
    if not report.get("per_episode"):
        fail(f"{report_path} lists no episodes")
    picture = os.path.join(root, "out", "remote", "episode_0.png")
    if not os.path.isfile(picture) or os.path.getsize(picture) == 0:
        fail(f"vts-client --render drew no {picture}")
    with open(log_path, encoding="utf-8") as f:
        if '"event":"stopped"' not in f.read():
            fail(f"{log_path} has no stopped event: the server did not drain on SIGTERM")
    shutil.rmtree(root)
    print("OK: the README's service lines ran verbatim")


if __name__ == "__main__":
    main()
