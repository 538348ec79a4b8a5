#!/usr/bin/env python3
"""deploy/docker-compose.yml, as docker-compose resolves it, runs like a production fleet:
every image pinned to a tag other than latest, every long-running service restarted and
CPU/memory-limited, a dependency on a service that has a healthcheck waits for it to be healthy,
and every vts-server replica mounts the models directory read-only.

And it is closed to the network but for the proxy: only the proxy's client port is published on
a non-loopback address; the replicas take their tenant tokens and their session-store URL from
compose secrets (never from the command line, which `ps` shows); Redis gets `requirepass` from a
secret and its healthcheck authenticates; the client jobs send a token from a secret; every
secret file is kept out of git. With --secrets_script, the script that writes the secrets is run
into a temporary directory: it writes every file the compose file names, the replicas' store URL
carries Redis's password and names the Redis service, and the client's token is in the tokens
file."""
import argparse
import os
import re
import shlex
import stat
import subprocess
import sys
import tempfile
from urllib.parse import unquote, urlsplit

import yaml

from check_report import report

LOOPBACK = {"127.0.0.1", "::1", "[::1]", "localhost"}


def command_words(service):
    """The service's command (and entrypoint) as words; a shell string (sh -c '...') is split."""
    words = []
    for key in ("entrypoint", "command"):
        value = service.get(key) or []
        for part in ([value] if isinstance(value, str) else value):
            try:
                words.extend(shlex.split(part))
            except ValueError:
                words.extend(part.split())
    return words


def command_text(service):
    parts = []
    for key in ("entrypoint", "command"):
        value = service.get(key) or []
        parts.extend([value] if isinstance(value, str) else value)
    return "\n".join(parts)


def flag_values(words, flag):
    """Every value of --flag in `words` (as "--flag value" or "--flag=value")."""
    values = []
    for i, word in enumerate(words):
        if word == flag and i + 1 < len(words):
            values.append(words[i + 1])
        elif word.startswith(flag + "="):
            values.append(word[len(flag) + 1:])
    return values


def published_ports(service):
    """(host ip or "", published port, target port) of every published port. docker-compose 1.x
    prints "[ip:]published:target/proto" strings (or mappings without an ip), 2.x mappings with
    host_ip."""
    ports = []
    for port in service.get("ports") or []:
        if isinstance(port, dict):
            if port.get("published") in (None, ""):
                continue
            ports.append((str(port.get("host_ip") or ""), str(port["published"]),
                          str(port["target"])))
            continue
        text = str(port).split("/")[0]
        if text.startswith("["):  # [::1]:8404:8404
            ip, rest = text[1:].split("]", 1)
            fields = [ip] + rest.lstrip(":").split(":")
        else:
            fields = text.split(":")
        if len(fields) == 1:  # "8404": a random host port on every interface
            ports.append(("", "", fields[0]))
        elif len(fields) == 2:
            ports.append(("", fields[0], fields[1]))
        else:
            ports.append((":".join(fields[:-2]), fields[-2], fields[-1]))
    return ports


def mounted_secrets(service):
    """Path inside the container → secret name, for every secret the service mounts."""
    mounts = {}
    for secret in service.get("secrets") or []:
        source = secret if isinstance(secret, str) else secret["source"]
        target = source if isinstance(secret, str) else secret.get("target") or source
        mounts[target if target.startswith("/") else "/run/secrets/" + target] = source
    return mounts


def secret_named_by(path, name, service, secrets, failures, what):
    """The top-level secret mounted at `path` in `service`, or None (and a failure)."""
    source = mounted_secrets(service).get(path)
    if source is None:
        failures.append(f"{name}: {what} '{path}' is not a secret the service mounts")
        return None
    if "file" not in (secrets.get(source) or {}):
        failures.append(f"{name}: secret '{source}' has no file")
        return None
    return source


def check_ports(services, failures):
    for name, service in services.items():
        if service.get("network_mode") == "host":
            failures.append(f"{name}: network_mode host publishes every port it listens on")
        is_proxy = service.get("image", "").startswith("haproxy:")
        listen = (service.get("environment") or {}).get("VTS_PROXY_LISTEN", "")
        client_port = listen.rsplit(":", 1)[-1] if is_proxy else None
        for ip, published, target in published_ports(service):
            if ip in LOOPBACK:
                continue
            if is_proxy and target == client_port:
                continue
            failures.append(f"{name}: port {published or '(any)'}:{target} is published on "
                            f"{ip or 'every interface'}; only the proxy's client port may be "
                            "(bind the others to 127.0.0.1)")


def check_secrets(compose_file, services, secrets, failures):
    """The replicas', Redis's and the client jobs' secrets; returns what --secrets_script's check
    needs: {"redis": service name, "password": secret, "store": secret, "tokens": secret,
    "client_token": secret}."""
    wiring = {}
    replicas = {n: s for n, s in services.items() if "--models" in command_words(s)}
    for name, service in replicas.items():
        words = command_words(service)
        tokens = flag_values(words, "--auth_tokens_file")
        if not tokens:
            failures.append(f"{name}: no --auth_tokens_file (every caller would be admitted)")
        for path in tokens:
            source = secret_named_by(path, name, service, secrets, failures, "--auth_tokens_file")
            if source:
                wiring["tokens"] = source
        for url in flag_values(words, "--session_store"):
            if url != "memory":
                failures.append(f"{name}: --session_store on the command line (a Redis password "
                                "there is visible in ps); use --session_store_file with a secret")
        stores = flag_values(words, "--session_store_file")
        if not stores:
            failures.append(f"{name}: no --session_store_file (the store URL, with Redis's "
                            "password, from a secret)")
        for path in stores:
            source = secret_named_by(path, name, service, secrets, failures,
                                     "--session_store_file")
            if source:
                wiring["store"] = source
    for name, service in services.items():
        if not service.get("image", "").startswith("redis:"):
            continue
        wiring["redis"] = name
        text = command_text(service)
        if "requirepass" not in text:
            failures.append(f"{name}: Redis runs without requirepass")
        if "--requirepass" in text:
            failures.append(f"{name}: --requirepass on the command line is visible in ps; feed "
                            "it from a secret")
        paths = [p for p in re.findall(r"/run/secrets/[\w.-]+", text)]
        if not paths:
            failures.append(f"{name}: Redis's password does not come from a secret")
        for path in paths:
            source = secret_named_by(path, name, service, secrets, failures, "the password file")
            if source:
                wiring["password"] = source
        check = " ".join((service.get("healthcheck") or {}).get("test") or [])
        if "PONG" not in check or "REDISCLI_AUTH" not in check:
            failures.append(f"{name}: the healthcheck must authenticate (REDISCLI_AUTH) and expect "
                            "PONG (redis-cli exits 0 on a NOAUTH error)")
    for name, service in services.items():
        words = command_words(service)
        if not any(w.endswith(("vts-client", "vts-loadgen")) for w in words):
            continue
        paths = flag_values(words, "--token_file")
        if not paths:
            failures.append(f"{name}: sends no token (--token_file from a secret)")
        for path in paths:
            source = secret_named_by(path, name, service, secrets, failures, "--token_file")
            if source:
                wiring["client_token"] = source
    # A secret file must never be committed: every one is ignored by git.
    directory = os.path.dirname(os.path.abspath(compose_file))
    inside_git = subprocess.run(["git", "-C", directory, "rev-parse", "--is-inside-work-tree"],
                                capture_output=True, text=True).returncode == 0
    for secret, spec in secrets.items():
        path = spec.get("file")
        if not path:
            continue
        ignored = subprocess.run(["git", "-C", directory, "check-ignore", "-q", path])
        if inside_git and ignored.returncode != 0:
            failures.append(f"secret '{secret}': {path} is not ignored by git")
    return wiring


def check_generated(script, secrets, wiring, failures):
    """Runs the secrets script into a temporary directory and checks what it wrote."""
    with tempfile.TemporaryDirectory() as parent:
        out = os.path.join(parent, "secrets")
        run = subprocess.run([script, out], capture_output=True, text=True)
        if run.returncode != 0:
            failures.append(f"{script} failed: {run.stderr.strip()[:300]}")
            return
        if stat.S_IMODE(os.stat(out).st_mode) & 0o077:
            failures.append(f"{script}: the secrets directory is open to other users")
        files = {}
        for secret, spec in secrets.items():
            path = os.path.join(out, os.path.basename(spec["file"]))
            if not os.path.isfile(path):
                failures.append(f"{script} does not write '{os.path.basename(spec['file'])}' "
                                f"(secret '{secret}')")
                continue
            with open(path) as f:
                files[secret] = f.read().strip()
        again = subprocess.run([script, out], capture_output=True, text=True)
        if again.returncode == 0:
            failures.append(f"{script} overwrites existing secrets")
        if "password" in wiring and "store" in wiring and wiring["password"] in files and \
                wiring["store"] in files:
            password, url = files[wiring["password"]], urlsplit(files[wiring["store"]])
            if url.scheme != "redis" or unquote(url.password or "") != password:
                failures.append("the replicas' store URL does not carry Redis's requirepass "
                                "password")
            if url.hostname != wiring.get("redis"):
                failures.append(f"the replicas' store URL names host '{url.hostname}', not the "
                                f"Redis service '{wiring.get('redis')}'")
            if password in files.get(wiring.get("tokens"), ""):
                failures.append("the Redis password is also a tenant token")
        if "tokens" in wiring and wiring["tokens"] in files:
            lines = [line.split() for line in files[wiring["tokens"]].splitlines()
                     if line.strip() and not line.startswith("#")]
            if not lines or any(len(f) not in (2, 3) or len(f[0]) < 16 for f in lines):
                failures.append("the tokens file is not `token tenant [max_sessions]` lines with "
                                "tokens of 16+ characters")
            token = files.get(wiring.get("client_token"))
            if token is not None and token not in [f[0] for f in lines]:
                failures.append("the client job's token is not in the tokens file")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--compose_bin", required=True)
    parser.add_argument("--compose_file", required=True)
    parser.add_argument("--secrets_script", help="scripts/make_compose_secrets.sh")
    args = parser.parse_args()
    resolved = subprocess.run([args.compose_bin, "-f", args.compose_file, "config"],
                              capture_output=True, text=True)
    if resolved.returncode != 0:
        print("FAIL: docker-compose config:", resolved.stderr.strip()[:500])
        return 1
    config = yaml.safe_load(resolved.stdout)
    services = config["services"]
    secrets = config.get("secrets") or {}
    failures = []
    with open(args.compose_file) as f:
        if "version" in yaml.safe_load(f):
            failures.append("the file has a version key (obsolete in the Compose specification)")
    for name, service in services.items():
        image = service.get("image", "")
        tag = image.rsplit(":", 1)[1] if ":" in image.split("/")[-1] else ""
        if not tag or tag == "latest":
            failures.append(f"{name}: image '{image}' is not pinned to a tag")
        one_shot = service.get("restart") == "no"
        if not one_shot and service.get("restart") not in ("always", "unless-stopped",
                                                          "on-failure"):
            failures.append(f"{name}: no restart policy")
        limits = service.get("deploy", {}).get("resources", {}).get("limits", {})
        if "cpus" not in limits or "memory" not in limits:
            failures.append(f"{name}: no CPU and memory limits")
        for dependency, condition in (service.get("depends_on") or {}).items():
            wanted = "service_healthy" if "healthcheck" in services[dependency] else None
            if wanted and condition.get("condition") != wanted:
                failures.append(f"{name}: starts before {dependency} is healthy")
        if "vts-server" in " ".join(service.get("entrypoint") or []) or \
                "--models" in (service.get("command") or []):
            # docker-compose 1.x prints short "source:target:mode" strings, 2.x long mappings.
            mounts = [v if isinstance(v, dict) else
                      {"target": v.split(":")[1], "read_only": v.endswith(":ro")}
                      for v in service.get("volumes", [])]
            mounts = [m for m in mounts if m.get("target") == "/opt/vts/models"]
            if not mounts or not mounts[0].get("read_only"):
                failures.append(f"{name}: does not mount the models directory read-only")
    check_ports(services, failures)
    wiring = check_secrets(args.compose_file, services, secrets, failures)
    if args.secrets_script:
        check_generated(args.secrets_script, secrets, wiring, failures)
    return report(failures, f"{len(services)} services, {len(secrets)} secrets")


if __name__ == "__main__":
    sys.exit(main())
