"""What service_harness.py and fleet_harness.py share: failing a scenario, the timeout scale of
sanitizer builds, a free loopback port, running the scenario a command line names."""
import os
import socket
import sys
import tempfile

# Sanitizer builds run several times slower (scripts/sanitize.sh sets the scale).
TIMEOUT_SCALE = float(os.environ.get("VTS_TIMEOUT_SCALE", "1"))


def fail(message):
    print("FAIL:", message, flush=True)
    sys.exit(1)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_scenario(args, scenario):
    """Runs scenario(args, workdir) in a fresh folder under --workdir (else the system's temporary
    folder), named after args.scenario, and prints PASS when it returns."""
    os.makedirs(args.workdir or tempfile.gettempdir(), exist_ok=True)
    workdir = tempfile.mkdtemp(prefix=args.scenario + ".", dir=args.workdir or None)
    scenario(args, workdir)
    print("PASS")
