"""What service_harness.py and fleet_harness.py share: failing a scenario, the timeout scale of
sanitizer builds, a free loopback port."""
import os
import socket
import sys

# Sanitizer builds run several times slower (scripts/sanitize.sh sets the scale).
TIMEOUT_SCALE = float(os.environ.get("VTS_TIMEOUT_SCALE", "1"))


def fail(message):
    print("FAIL:", message, flush=True)
    sys.exit(1)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
