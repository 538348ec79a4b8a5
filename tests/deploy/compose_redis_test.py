#!/usr/bin/env python3
"""The compose file's Redis, run here with Debian's redis-server (no container engine runs on the
development machines): its command and healthcheck as `docker-compose config` resolves them, with
/run/secrets/ pointed at secrets that scripts/make_compose_secrets.sh writes, the image's
docker-entrypoint.sh replaced by a shim that adds a free loopback port. Checks that Redis then
requires the secret's password, which is in none of its process's arguments; that the healthcheck
passes with it and fails with another; that the replicas' store URL (its host made 127.0.0.1)
authenticates; and that the wrapper refuses a password too short or with characters it cannot
pass on, without starting Redis."""
import argparse
import os
import socket
import subprocess
import sys
import tempfile
import time
from urllib.parse import unquote, urlsplit

import yaml

from check_report import report


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--compose_bin", required=True)
    parser.add_argument("--compose_file", required=True)
    parser.add_argument("--secrets_script", required=True)
    args = parser.parse_args()
    resolved = subprocess.run([args.compose_bin, "-f", args.compose_file, "config"],
                              capture_output=True, text=True, check=True)
    services = yaml.safe_load(resolved.stdout)["services"]
    name, redis = next((n, s) for n, s in services.items()
                       if s.get("image", "").startswith("redis:"))
    command = [part.replace("$$", "$") for part in redis["command"]]  # compose's escape
    check = [part.replace("$$", "$") for part in redis["healthcheck"]["test"]]
    if command[:2] != ["sh", "-c"] or check[0] != "CMD-SHELL":
        return report([f"{name}: expected command sh -c SCRIPT and a CMD-SHELL healthcheck"], "")
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        secrets = os.path.join(tmp, "secrets")
        subprocess.run([args.secrets_script, secrets], check=True, capture_output=True)
        password = open(os.path.join(secrets, "redis_password")).read().strip()
        store_url = urlsplit(open(os.path.join(secrets, "session_store")).read().strip())
        shim = os.path.join(tmp, "bin")
        os.makedirs(shim)
        with open(os.path.join(shim, "docker-entrypoint.sh"), "w") as f:
            f.write('#!/bin/sh\nexec "$@" --port "$TEST_PORT" --bind 127.0.0.1 --dir "$TEST_DIR"\n')
        os.chmod(os.path.join(shim, "docker-entrypoint.sh"), 0o755)
        port = free_port()
        env = dict(os.environ, PATH=shim + ":" + os.environ["PATH"], TEST_PORT=str(port),
                   TEST_DIR=tmp)

        def with_secrets(text, directory):
            return text.replace("/run/secrets/", directory + "/")

        def healthcheck(directory):
            script = with_secrets(check[1], directory).replace("redis-cli", f"redis-cli -p {port}")
            return subprocess.run(["sh", "-c", script], env=env, capture_output=True).returncode

        # Passwords the wrapper must refuse before it starts anything.
        for bad in ["", "short-1234", "has a space 0123456789", "quote\"0123456789abcdef",
                    "dollar$0123456789abcdef"]:
            directory = os.path.join(tmp, "bad")
            os.makedirs(directory, exist_ok=True)
            with open(os.path.join(directory, "redis_password"), "w") as f:
                f.write(bad + "\n")
            done = subprocess.run(["sh", "-c", with_secrets(command[2], directory)], env=env,
                                  capture_output=True, text=True, timeout=10)
            if done.returncode == 0 or "redis_password" not in done.stderr:
                failures.append(f"the wrapper took the password {bad!r} (exit {done.returncode}, "
                                f"{done.stderr.strip()[:200]!r})")

        log = open(os.path.join(tmp, "redis.log"), "w")
        proc = subprocess.Popen(["sh", "-c", with_secrets(command[2], secrets)], env=env,
                                stdout=log, stderr=subprocess.STDOUT)
        try:
            give_up = time.monotonic() + 20
            while healthcheck(secrets) != 0:
                if proc.poll() is not None or time.monotonic() > give_up:
                    print(open(os.path.join(tmp, "redis.log")).read()[-2000:])
                    return report([f"{name}: the healthcheck never passed (Redis exited "
                                   f"{proc.poll()})"], "")
                time.sleep(0.1)
            # The wrapper execs into redis-server: same process, whose arguments hold no password.
            with open(f"/proc/{proc.pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
            if not argv[0].endswith(b"redis-server") and b"redis-server" not in argv[0]:
                failures.append(f"the wrapper did not exec redis-server: {argv[:3]}")
            if password.encode() in b" ".join(argv):
                failures.append("the Redis password is in redis-server's arguments")
            cli = ["redis-cli", "-p", str(port)]
            noauth = subprocess.run(cli + ["ping"], capture_output=True, text=True).stdout
            if "NOAUTH" not in noauth:
                failures.append(f"Redis answers without a password: {noauth.strip()!r}")
            wrong = os.path.join(tmp, "wrong")
            os.makedirs(wrong)
            with open(os.path.join(wrong, "redis_password"), "w") as f:
                f.write("0" * 48 + "\n")
            if healthcheck(wrong) == 0:
                failures.append("the healthcheck passes with a wrong password")
            # As vts-server reads it (redis-cli -u would send AUTH "" PASSWORD for an empty user).
            user = ["--user", unquote(store_url.username)] if store_url.username else []
            pong = subprocess.run(cli + user + ["ping"], capture_output=True, text=True,
                                  env=dict(os.environ,
                                           REDISCLI_AUTH=unquote(store_url.password or ""))
                                  ).stdout.strip()
            if store_url.hostname != name:
                failures.append(f"the replicas' store URL names {store_url.hostname}, not {name}")
            if pong != "PONG":
                failures.append(f"the replicas' store URL does not authenticate: {pong!r}")
        finally:
            proc.kill()
            proc.wait()
    return report(failures, f"{name}: requirepass from the secret, healthcheck, store URL")


if __name__ == "__main__":
    sys.exit(main())
