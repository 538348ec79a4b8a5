"""PlannerClient and Session against real vts-server processes."""
import json
import signal
import socket
import time
import unittest

import grpc
from vts.v1 import planner_pb2

from vts_client.channel import BALANCED_SERVICE_CONFIG
from vts_client import (FloorWorld, PlannerClient, RetryPolicy, WorldProcess, floor_observation,
                        grpc_target, image_observation)

from tests import servers


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WithServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = servers.Server()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def setUp(self):
        servers.require_binaries(self)
        self.client = PlannerClient(self.server.address)
        self.addCleanup(self.client.close)

    def test_floor_episode_reaches_the_goal(self):
        world = FloorWorld(3)
        with self.client.session("floor/oracle", seed=3) as session:
            self.assertEqual((session.info.domain, session.info.num_actions), ("floor", 8))
            done = False
            while not done:
                _, done = world.step(session.step(floor_observation(*world.sense())))
            self.assertEqual(len(session.particles()[0]), 2)
        self.assertTrue(world.reached_goal, f"stopped at ({world.x}, {world.y})")

    def test_leaving_the_with_block_closes_the_session(self):
        with self.client.session("floor/oracle") as session:
            session.belief()
        with self.assertRaises(grpc.RpcError) as raised:
            session.belief()
        self.assertEqual(raised.exception.code(), grpc.StatusCode.NOT_FOUND)

    def test_bad_observation_is_invalid_argument_not_retried(self):
        attempts = []
        client = PlannerClient(self.server.address, sleep=attempts.append)
        self.addCleanup(client.close)
        with client.session("floor/oracle") as session:
            with self.assertRaises(grpc.RpcError) as raised:
                session.step(floor_observation(0.1, 0.2, 0.3, float("nan")))
            self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(attempts, [])

    def test_png_and_raw_frames_give_the_same_belief(self):
        with WorldProcess(servers.WORLD_BIN, "lightdark") as world:
            frame = world.reset(4)
        model = self.client.model_info("lightdark/v3")
        self.assertEqual((model.image_height, model.image_width, model.image_channels), (32, 32, 3))
        beliefs = []
        for encoding in ["png", "raw"]:
            with self.client.session("lightdark/v3", seed=9) as session:
                observation = image_observation(frame.rgb(), 32, 32, encoding)
                session.observe(observation)
                belief = session.belief()
                beliefs.append((list(belief.states), list(belief.weights)))
        self.assertEqual(beliefs[0], beliefs[1])

    def test_settings_reach_the_server(self):
        with self.client.session("floor/oracle", settings={"queries": 7}) as session:
            self.assertEqual(session.info.settings.queries, 7)
            plan = session.observe_and_plan(floor_observation(1.0, 0.2, 1.0, 0.3)).plan
            self.assertEqual(plan.diagnostics.queries, 7)


class Retries(unittest.TestCase):
    def setUp(self):
        servers.require_binaries(self)

    def test_unavailable_is_retried_with_exponential_backoff_then_raised(self):
        waits = []
        client = PlannerClient(f"127.0.0.1:{free_port()}", sleep=waits.append,
                               retry=RetryPolicy(max_attempts=5, initial_backoff_s=0.1,
                                                 max_backoff_s=0.5))
        self.addCleanup(client.close)
        with self.assertRaises(grpc.RpcError) as raised:
            client.list_models()
        self.assertEqual(raised.exception.code(), grpc.StatusCode.UNAVAILABLE)
        self.assertEqual(waits, [0.1, 0.2, 0.4, 0.5])

    def test_a_call_succeeds_once_the_server_is_up(self):
        address = f"127.0.0.1:{free_port()}"
        started = []

        def start_server_instead_of_waiting(_):
            if not started:
                started.append(servers.Server(address))

        client = PlannerClient(address, sleep=start_server_instead_of_waiting,
                               retry=RetryPolicy(max_attempts=20))
        self.addCleanup(client.close)
        try:
            names = [m.name for m in client.list_models()]
        finally:
            for server in started:
                server.stop()
        self.assertEqual(len(started), 1)
        self.assertIn("floor/oracle", names)


class Addresses(unittest.TestCase):
    def test_one_address_is_a_plain_target(self):
        self.assertEqual(grpc_target("127.0.0.1:5"), ("127.0.0.1:5", []))

    def test_an_address_list_is_round_robin_over_ipv4(self):
        self.assertEqual(grpc_target("127.0.0.1:5, localhost:6"),
                         ("ipv4:127.0.0.1:5,127.0.0.1:6",
                          [("grpc.service_config", BALANCED_SERVICE_CONFIG)]))
        config = json.loads(BALANCED_SERVICE_CONFIG)
        self.assertEqual(config["loadBalancingConfig"], [{"round_robin": {}}])
        self.assertEqual(config["healthCheckConfig"], {"serviceName": ""})

    def test_bad_addresses_say_which(self):
        for bad in ["", "nohost", "h:0", "h:99999", "h:x"]:
            with self.assertRaises(ValueError):
                grpc_target(bad)

    def test_round_robin_reaches_every_server(self):
        servers.require_binaries(self)
        pair = [servers.Server(), servers.Server()]
        try:
            client = PlannerClient(",".join(s.address for s in pair))
            for _ in range(40):  # round_robin uses a server once its connection is ready
                client.list_models()
            client.close()
        finally:
            logs = [s.stop() for s in pair]
        for address, log in zip([s.address for s in pair], logs):
            self.assertIn('"rpc":"ListModels"', log, f"{address} got no ListModels call")

    def test_round_robin_skips_a_replica_that_is_not_serving(self):
        # A SIGTERM'd server with a lame duck reports NOT_SERVING but still answers calls: only the
        # balancer's health watch keeps calls away from it.
        servers.require_binaries(self)
        pair = [servers.Server(), servers.Server("127.0.0.1:0", "--lame_duck_s", "120")]
        draining = pair[1]
        try:
            client = PlannerClient(",".join(s.address for s in pair))
            for _ in range(40):
                client.list_models()
            self.assertIn('"rpc":"ListModels"', draining.log(), "the pair was not balanced")
            draining.proc.send_signal(signal.SIGTERM)
            give_up = time.monotonic() + 30 * servers.TIMEOUT_SCALE
            while "lame duck for" not in draining.log():
                self.assertLess(time.monotonic(), give_up, "no lame duck:\n" + draining.log())
                time.sleep(0.05)
            with PlannerClient(draining.address, retry=RetryPolicy(max_attempts=1)) as direct:
                self.assertTrue(direct.list_models(), "a lame duck still serves calls")
            # The watch's NOT_SERVING reaches the client soon after; from then on, batches of calls
            # must all land on the serving one.
            while True:
                before = draining.log().count('"rpc":"ListModels"')
                for _ in range(10):
                    client.list_models()
                if draining.log().count('"rpc":"ListModels"') == before:
                    break
                self.assertLess(time.monotonic(), give_up,
                                "calls kept reaching the NOT_SERVING server")
            client.close()
        finally:
            for s in pair:
                s.stop()  # for the lame duck one, a second SIGTERM ends the lame duck


if __name__ == "__main__":
    unittest.main()
