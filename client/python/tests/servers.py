"""Real vts-server processes for the tests, on loopback ports; every wait is bounded.

VTS_SERVER_BIN, VTS_MODELS and VTS_WORLD_BIN name the build's binaries and the model folder
(ctest sets them; see tests/client/CMakeLists.txt)."""
import os
import signal
import subprocess
import tempfile
import time
import unittest

import grpc

SERVER_BIN = os.environ.get("VTS_SERVER_BIN", "")
WORLD_BIN = os.environ.get("VTS_WORLD_BIN", "")
MODELS = os.environ.get("VTS_MODELS", "")
TIMEOUT_SCALE = float(os.environ.get("VTS_TIMEOUT_SCALE", "1"))


def require_binaries(test: unittest.TestCase):
    for name, path in [("VTS_SERVER_BIN", SERVER_BIN), ("VTS_WORLD_BIN", WORLD_BIN),
                       ("VTS_MODELS", MODELS)]:
        if not path or not os.path.exists(path):
            test.fail(f"{name} must name the build's file (got {path!r})")


def _read(path):
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        return f.read().strip()


class Server:
    """vts-server on 127.0.0.1; `listen` defaults to a port the server picks."""

    def __init__(self, listen="127.0.0.1:0", *extra):
        self.dir = tempfile.mkdtemp(prefix="vts-py-")
        port_file = os.path.join(self.dir, "port")
        self.log_path = os.path.join(self.dir, "server.log")
        with open(self.log_path, "w") as log:
            self.proc = subprocess.Popen(
                [SERVER_BIN, "--listen", listen, "--port_file", port_file, "--models", MODELS,
                 "--drain_timeout_s", "5", *extra], stdout=log, stderr=subprocess.STDOUT)
        give_up = time.monotonic() + 60 * TIMEOUT_SCALE
        while not _read(port_file):
            if self.proc.poll() is not None or time.monotonic() > give_up:
                self.stop()
                raise RuntimeError("vts-server did not start:\n" + self.log())
            time.sleep(0.05)
        self.address = "127.0.0.1:" + _read(port_file)
        self._wait_until_models_are_warm(give_up)

    def _wait_until_models_are_warm(self, give_up):
        # The server answers UNAVAILABLE until its models are loaded and warmed up.
        from vts.v1 import planner_pb2, planner_pb2_grpc
        with grpc.insecure_channel(self.address) as channel:
            stub = planner_pb2_grpc.PlannerServiceStub(channel)
            while True:
                try:
                    stub.ListModels(planner_pb2.ListModelsRequest(), timeout=10 * TIMEOUT_SCALE)
                    return
                except grpc.RpcError as e:
                    if e.code() != grpc.StatusCode.UNAVAILABLE or time.monotonic() > give_up:
                        self.stop()
                        raise RuntimeError(f"vts-server is not ready ({e.code()}):\n" + self.log())
                time.sleep(0.1)

    def log(self) -> str:
        with open(self.log_path) as f:
            return f.read()

    def stop(self) -> str:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=30 * TIMEOUT_SCALE)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.log()
