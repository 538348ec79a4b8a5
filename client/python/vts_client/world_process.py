"""WorldProcess: the C++ simulators (vts-world) as a Python object, for worlds not simulated in
Python (3D Light-Dark's camera) and for checking FloorWorld against the C++ Floor world."""
import base64
import json
import subprocess
from typing import Optional, Sequence

from vts.v1 import planner_pb2

from vts_client.observations import image_observation, vector_observation


class WorldReply(dict):
    """One vts-world reply: step, state, observation, and after a step reward/reached_goal/done."""

    def observation(self, encoding: str = "png") -> planner_pb2.Observation:
        """The reading as the service takes it (images raw or PNG-encoded)."""
        o = self["observation"]
        if "vector" in o:
            return vector_observation(o["vector"])
        return image_observation(base64.b64decode(o["rgb8_base64"]), o["height"], o["width"],
                                 encoding)

    def rgb(self) -> bytes:
        return base64.b64decode(self["observation"]["rgb8_base64"])


class WorldProcess:
    def __init__(self, binary: str = "vts-world", domain: str = "floor"):
        self._proc = subprocess.Popen([binary, "--domain", domain], stdin=subprocess.PIPE,
                                      stdout=subprocess.PIPE, text=True)

    def _ask(self, line: str) -> WorldReply:
        self._proc.stdin.write(line + "\n")
        self._proc.stdin.flush()
        text = self._proc.stdout.readline()
        if not text:
            raise RuntimeError(f"vts-world exited (code {self._proc.poll()}) on {line!r}")
        reply = WorldReply(json.loads(text))
        if "error" in reply:
            raise ValueError(f"vts-world: {reply['error']}")
        return reply

    def reset(self, seed: int) -> WorldReply:
        return self._ask(f"reset {int(seed)}")

    def step(self, action: int) -> WorldReply:
        return self._ask(f"step {int(action)}")

    def set_state(self, state: Sequence[float]) -> WorldReply:
        return self._ask("set " + " ".join(repr(float(v)) for v in state))

    def close(self):
        if self._proc.poll() is None:
            self._proc.stdin.close()
            self._proc.wait(timeout=10)
        self._proc.stdout.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
