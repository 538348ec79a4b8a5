#!/usr/bin/env python3
"""deploy/docker-compose.yml, as docker-compose resolves it, runs like a production fleet:
every image pinned to a tag other than latest, every long-running service restarted and
CPU/memory-limited, a dependency on a service that has a healthcheck waits for it to be healthy,
and every vts-server replica mounts the models directory read-only."""
import argparse
import subprocess
import sys

import yaml

from check_report import report


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--compose_bin", required=True)
    parser.add_argument("--compose_file", required=True)
    args = parser.parse_args()
    resolved = subprocess.run([args.compose_bin, "-f", args.compose_file, "config"],
                              capture_output=True, text=True)
    if resolved.returncode != 0:
        print("FAIL: docker-compose config:", resolved.stderr.strip()[:500])
        return 1
    config = yaml.safe_load(resolved.stdout)
    services = config["services"]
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
    return report(failures, f"{len(services)} services")


if __name__ == "__main__":
    sys.exit(main())
