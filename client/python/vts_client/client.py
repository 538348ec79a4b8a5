"""PlannerClient and Session: the vts planning service from Python.

    with PlannerClient("127.0.0.1:50051") as client:
        with client.session("floor/oracle", seed=1) as session:
            action = session.step(floor_observation(*reading))   # once per control step

A Session is one episode's belief on the server; leaving its `with` block closes it. Every call has
a deadline (`deadline_s`) and is retried on UNAVAILABLE (server starting, draining, or a replica
going away), ABORTED (another call changed the session at the same moment) and CANCELLED (this
client never cancels its calls, so that is a server that stopped before running the call) with
exponential backoff. Observations carry `expected_step`, so a retry of one the server already applied gets the
stored answer instead of being applied twice.
"""
import dataclasses
import time
from typing import Callable, Dict, List, Optional, Sequence, Union

import grpc
from vts.v1 import planner_pb2, planner_pb2_grpc

from vts_client.channel import TlsOptions, make_channel

SettingsLike = Union[None, planner_pb2.PlannerSettings, Dict[str, float]]


RETRYABLE = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.ABORTED, grpc.StatusCode.CANCELLED)


@dataclasses.dataclass
class RetryPolicy:
    """UNAVAILABLE, ABORTED and CANCELLED are retried up to `max_attempts` calls in all, waiting initial_backoff_s,
    then multiplier times longer each time, never more than max_backoff_s."""
    max_attempts: int = 9
    initial_backoff_s: float = 0.1
    max_backoff_s: float = 2.0
    multiplier: float = 2.0

    def backoffs(self):
        wait = self.initial_backoff_s
        for _ in range(self.max_attempts - 1):
            yield wait
            wait = min(wait * self.multiplier, self.max_backoff_s)


def _settings(settings: SettingsLike) -> Optional[planner_pb2.PlannerSettings]:
    if settings is None or isinstance(settings, planner_pb2.PlannerSettings):
        return settings
    return planner_pb2.PlannerSettings(**settings)


class PlannerClient:
    """A connection to one vts-server, or to several ("host:port,host:port", round_robin).

    tls: TlsOptions (or True for the system's root certificates); token: sent as
    `authorization: Bearer <token>` on every call; deadline_s: per call, None for none;
    sleep: how backoff waits (tests pass a recorder).
    """

    def __init__(self, servers: str = "127.0.0.1:50051", *,
                 tls: Union[None, bool, TlsOptions] = None, token: Optional[str] = None,
                 deadline_s: Optional[float] = 10.0, retry: RetryPolicy = RetryPolicy(),
                 sleep: Callable[[float], None] = time.sleep):
        if deadline_s is not None and deadline_s <= 0:
            raise ValueError(f"deadline_s must be positive or None, got {deadline_s}")
        self._channel = make_channel(servers, TlsOptions() if tls is True else (tls or None))
        self._stub = planner_pb2_grpc.PlannerServiceStub(self._channel)
        self._metadata = (("authorization", f"Bearer {token}"),) if token else ()
        self.deadline_s = deadline_s
        self.retry = retry
        self._sleep = sleep

    def call(self, method: str, request, deadline_s: Optional[float] = None):
        """Calls RPC `method` with this client's deadline, metadata and retries."""
        rpc = getattr(self._stub, method)
        timeout = deadline_s if deadline_s is not None else self.deadline_s
        backoffs = self.retry.backoffs()
        while True:
            try:
                return rpc(request, timeout=timeout, metadata=self._metadata)
            except grpc.RpcError as e:
                if e.code() not in RETRYABLE:
                    raise
                wait = next(backoffs, None)
                if wait is None:
                    raise
                self._sleep(wait)

    def list_models(self) -> List[planner_pb2.ModelInfo]:
        return list(self.call("ListModels", planner_pb2.ListModelsRequest()).models)

    def model_info(self, name: str) -> planner_pb2.ModelInfo:
        for model in self.list_models():
            if model.name == name:
                return model
        raise KeyError(f"the server has no model {name[:64]!r}")

    def session(self, model: str, *, seed: int = 0, settings: SettingsLike = None,
                task: Optional[planner_pb2.TaskOverrides] = None,
                filter: Optional[Dict[str, int]] = None) -> "Session":
        """Starts an episode (Reset) on `model`, e.g. "floor/oracle" or "lightdark/v3".
        `filter`: the belief's FilterSettings, e.g. {"num_particles": 300}."""
        request = planner_pb2.ResetRequest(model=model, seed=seed, settings=_settings(settings),
                                           task=task,
                                           filter=planner_pb2.FilterSettings(**(filter or {})))
        return Session(self, self.call("Reset", request))

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Session:
    """One episode on the server. `info` is the ResetResponse: domain, num_actions,
    observation_dim (and the image shape for image domains), the effective settings."""

    def __init__(self, client: PlannerClient, info: planner_pb2.ResetResponse):
        self.client = client
        self.info = info
        self.id = info.session_id
        self.last_action: Optional[int] = None  # the action the last plan chose
        self.step_count = 0  # the session's step as last seen: expected_step of the next call
        self.closed = False

    def observe(self, observation: planner_pb2.Observation,
                executed_action: Optional[int] = None) -> planner_pb2.ObserveResponse:
        """Updates the belief; executed_action is the action taken since the previous observation
        (None for the episode's first)."""
        request = planner_pb2.ObserveRequest(session_id=self.id, observation=observation,
                                             expected_step=self.step_count)
        if executed_action is not None:
            request.executed_action = executed_action
        response = self.client.call("Observe", request)
        self.step_count = response.step
        return response

    def plan(self, settings: SettingsLike = None) -> planner_pb2.PlanResponse:
        response = self.client.call("Plan", planner_pb2.PlanRequest(
            session_id=self.id, settings=_settings(settings)))
        self.last_action = response.action
        return response

    def observe_and_plan(self, observation: planner_pb2.Observation,
                         executed_action: Optional[int] = None,
                         settings: SettingsLike = None) -> planner_pb2.ObserveAndPlanResponse:
        request = planner_pb2.ObserveAndPlanRequest(session_id=self.id, observation=observation,
                                                    settings=_settings(settings),
                                                    expected_step=self.step_count)
        if executed_action is not None:
            request.executed_action = executed_action
        response = self.client.call("ObserveAndPlan", request)
        self.step_count = response.observe.step
        self.last_action = response.plan.action
        return response

    def step(self, observation: planner_pb2.Observation, settings: SettingsLike = None) -> int:
        """The usual control step: reports the previous planned action as executed, updates the
        belief with `observation` and returns the next action."""
        return self.observe_and_plan(observation, self.last_action, settings).plan.action

    def belief(self) -> planner_pb2.GetBeliefResponse:
        return self.client.call("GetBelief", planner_pb2.GetBeliefRequest(session_id=self.id))

    def particles(self) -> List[Sequence[float]]:
        """The belief's particle states, one row of state_dim values each."""
        b = self.belief()
        return [b.states[i * b.state_dim:(i + 1) * b.state_dim] for i in range(b.num_particles)]

    def restart(self, seed: int = 0) -> planner_pb2.ResetResponse:
        """A new episode in the same session, on the same model."""
        self.info = self.client.call("Reset", planner_pb2.ResetRequest(
            model=self.info.model, seed=seed, session_id=self.id))
        self.last_action = None
        self.step_count = 0
        return self.info

    def close(self):
        if not self.closed:
            self.client.call("CloseSession", planner_pb2.CloseSessionRequest(session_id=self.id))
            self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
