#!/usr/bin/env python3
"""Every numeric flag has a range (core/util/flag_ranges.h): a binary given a value outside it
refuses to start, exit code 1, naming the flag, the value and the range, and vts-server never
listens. Values at the bounds are taken: the server starts with them and exits 0 on SIGTERM.

Arguments: --server_bin B --client_bin C --loadgen_bin L --health_bin H --workdir D"""
import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time

# (flags, what the refusal must say). The first two are issue 21's: a shift that overflowed and a
# negative idle timeout that expired every session.
SERVER_REFUSALS = [
    (["--max_message_mb", "2048"], "--max_message_mb is 2048; must be in [1, 1024] (MiB)"),
    (["--idle_timeout_s", "-1"], "--idle_timeout_s is -1; must be in [1, 604800] (s)"),
    (["--idle_timeout_s", "0"], "--idle_timeout_s is 0; must be in [1, 604800] (s)"),
    (["--idle_timeout_s", "nan"], "--idle_timeout_s is nan; must be in [1, 604800] (s)"),
    (["--workers", "0"], "--workers is 0; must be in [1, 256]"),
    (["--search_threads", "9"], "--search_threads is 9; must be in [1, 8]"),
    (["--queue_capacity", "-5"], "--queue_capacity is -5; must be in [1, 1000000]"),
    (["--max_sessions", "0"], "--max_sessions is 0; must be in [1, 1000000]"),
    (["--max_sessions_per_tenant", "-1"], "--max_sessions_per_tenant is -1; must be in [0, 1000000]"),
    (["--model_poll_s", "-1"], "--model_poll_s is -1; must be in [0, 86400]"),
    (["--lame_duck_s", "inf"], "--lame_duck_s is inf; must be in [0, 3600] (s)"),
    (["--drain_timeout_s", "1e9"], "--drain_timeout_s is 1e+09; must be in [0, 3600] (s)"),
    (["--drain_sessions_s", "-0.5"], "--drain_sessions_s is -0.5; must be in [0, 86400] (s)"),
]
AT_THE_BOUNDS = ["--max_message_mb", "1024", "--idle_timeout_s", "1", "--workers", "1",
                 "--search_threads", "8", "--queue_capacity", "1", "--max_sessions", "1",
                 "--model_poll_s", "0", "--lame_duck_s", "0", "--drain_timeout_s", "0"]


def run(cmd, timeout=30):
    print("+", " ".join(cmd), flush=True)
    try:
        done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, "(still running after the timeout: it started)"
    return done.returncode, done.stdout


def main():
    parser = argparse.ArgumentParser()
    for flag in ["server_bin", "client_bin", "loadgen_bin", "health_bin", "workdir"]:
        parser.add_argument("--" + flag, required=True)
    args = parser.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    workdir = tempfile.mkdtemp(prefix="flag_ranges.", dir=args.workdir)
    failures = []

    def expect_refusal(cmd, message, port_file=None):
        rc, out = run(cmd)
        if rc != 1 or message not in out:
            failures.append(f"{' '.join(cmd[1:])}: expected exit 1 saying {message!r}, got "
                            f"{rc}: {out.strip()[-300:]}")
        if port_file is not None and os.path.exists(port_file):
            failures.append(f"{' '.join(cmd[1:])}: the server listened before refusing")

    for i, (flags, message) in enumerate(SERVER_REFUSALS):
        port_file = os.path.join(workdir, f"port.{i}")
        expect_refusal([args.server_bin, "--listen", "127.0.0.1:0", "--port_file", port_file,
                        "--models", os.path.join(workdir, "none"), *flags], message, port_file)
    for cmd, message in [
            ([args.client_bin, "--queries", "0"], "--queries is 0; must be in [1, 100000]"),
            ([args.client_bin, "--deadline_ms", "-1"], "--deadline_ms is -1; must be in [0, 600000]"),
            ([args.loadgen_bin, "--concurrency", "0"], "--concurrency is 0; must be in [1, 1024]"),
            ([args.loadgen_bin, "--max_error_rate", "2"], "--max_error_rate is 2; must be in [0, 1]"),
            ([args.health_bin, "--timeout_s", "-1"], "--timeout_s is -1; must be in [0.001, 3600]")]:
        expect_refusal(cmd, message)

    # The bounds themselves are in range: the server starts, listens and drains.
    port_file = os.path.join(workdir, "port.bounds")
    cmd = [args.server_bin, "--listen", "127.0.0.1:0", "--port_file", port_file, "--models",
           os.path.join(workdir, "none"), *AT_THE_BOUNDS]
    print("+", " ".join(cmd), flush=True)
    server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    give_up = time.monotonic() + 30
    while not os.path.exists(port_file) and server.poll() is None and time.monotonic() < give_up:
        time.sleep(0.05)
    if not os.path.exists(port_file):
        failures.append("the server did not start with every flag at a bound of its range")
    else:
        # SIGTERM once SERVING: before that, a SIGTERM can land on a thread that a library started
        # before main() blocked the signal, and end the process without its drain.
        address = "127.0.0.1:" + open(port_file).read().strip()
        rc, out = run([args.health_bin, "--server", address, "--wait_s", "30"], timeout=60)
        if rc != 0:
            failures.append(f"the server at the bounds never turned SERVING: {out.strip()[-300:]}")
    if server.poll() is None:
        server.send_signal(signal.SIGTERM)
    try:
        out, _ = server.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        server.kill()
        out, _ = server.communicate()
    if server.returncode != 0:
        failures.append(f"the server at the bounds exited {server.returncode}: {out[-300:]}")

    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"ok: {len(SERVER_REFUSALS)} server flags and 5 client flags out of range refused; "
          "the server starts at the bounds")


if __name__ == "__main__":
    main()
