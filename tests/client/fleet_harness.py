#!/usr/bin/python3
"""Process-level tests of a vts-server fleet: redis-server, three replicas that keep their sessions
in it, and HAProxy in front (deploy/haproxy.cfg), all on free loopback ports. Two vts-client runs of
24 concurrent Floor episodes each go through the proxy and through client-side balancing
(--server a,b,c) at the same time while the fleet is disturbed; every episode must finish and act
exactly as one in-process vts-eval run with the same seed.

  failover       kill -9 one replica once it has served some of the run's decisions
  rolling        SIGTERM each replica in turn, start it again, then the next (--rounds times)
  redis_restart  kill -9 redis-server (append-only file, fsync always), replicas go NOT_SERVING,
                 start it again on the same files: they serve again and no session is lost

Disturbances are triggered by counts of served decisions (the replicas' metrics), never by wall
time, and a run that ends before its disturbance is a failure, not a pass. Every wait is bounded.

  fleet_harness.py SCENARIO --server_bin B --health_bin H --client_bin C --eval_bin E
                   --models D --haproxy_cfg deploy/haproxy.cfg --workdir W [--model floor/v1]
"""
import argparse
import atexit
import json
import os
import re
import signal
import subprocess
import sys
import time
import urllib.request

from harness_common import TIMEOUT_SCALE, fail, free_port, run_scenario


EPISODES = 24  # per run, all concurrent: one session each
SEED = 17


def bounded_wait(predicate, what, timeout_s, alive=None, poll_s=0.05):
    """Polls predicate until true; fails after timeout_s or once alive() turns false first."""
    give_up = time.monotonic() + timeout_s * TIMEOUT_SCALE
    while not predicate():
        if alive is not None and not alive():
            fail(f"the runs ended before {what}")
        if time.monotonic() > give_up:
            fail(f"timed out after {timeout_s} s waiting for {what}")
        time.sleep(poll_s)


class Process:
    """A child process with its output in a log file; killed when the harness exits."""

    def __init__(self, name, workdir):
        self.name, self.proc = name, None
        self.log_path = os.path.join(workdir, name + ".log")
        atexit.register(self.kill)

    def spawn(self, cmd, env=None):
        print("+", " ".join(cmd), flush=True)
        log = open(self.log_path, "a")
        self.proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)

    def running(self):
        return self.proc is not None and self.proc.poll() is None

    def kill(self):
        if self.running():
            self.proc.kill()
            self.proc.wait()

    def stop(self, sig=signal.SIGTERM, timeout_s=30):
        self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout_s * TIMEOUT_SCALE)
        except subprocess.TimeoutExpired:
            self.kill()
            self.dump()
            fail(f"{self.name} did not exit within {timeout_s} s of signal {sig}")

    def dump(self, lines=30):
        tail = open(self.log_path).read().splitlines()[-lines:]
        print("\n".join([f"{self.name} log (tail):"] + tail), flush=True)


class Redis(Process):
    def __init__(self, workdir, persistent):
        super().__init__("redis", workdir)
        self.port = free_port()
        self.dir = os.path.join(workdir, "redis")
        os.makedirs(self.dir, exist_ok=True)
        # Persistence only where the scenario restarts Redis; fsync always, so even kill -9 loses
        # no acknowledged write.
        persistence = ["--appendonly", "yes", "--appendfsync", "always"] if persistent else \
                      ["--appendonly", "no"]
        self.cmd = ["redis-server", "--port", str(self.port), "--bind", "127.0.0.1",
                    "--dir", self.dir, "--save", "", "--daemonize", "no", *persistence]
        self.start()

    def start(self):
        self.spawn(self.cmd)
        bounded_wait(lambda: self.cli("PING") == "PONG", "redis-server to answer PING", 20)

    def cli(self, *args):
        done = subprocess.run(["redis-cli", "-p", str(self.port), *args], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, timeout=10)
        return done.stdout.strip()

    def url(self):
        return f"redis://127.0.0.1:{self.port}"


class Replica(Process):
    """One vts-server on a fixed port, so that a restarted replica is where the proxy and the
    clients' balancer expect it."""

    def __init__(self, args, workdir, index, redis):
        super().__init__(f"replica{index}", workdir)
        self.args, self.redis = args, redis
        self.port, self.metrics_port = free_port(), free_port()
        self.address = f"127.0.0.1:{self.port}"
        self.port_file = os.path.join(workdir, f"replica{index}.port")
        self.start()

    def start(self):
        if os.path.exists(self.port_file):
            os.remove(self.port_file)
        # A replica keeps no session of its own, so a drain need not wait for sessions: the
        # others serve them. The lame duck outlasts HAProxy's checks taking it out (inter 500 ms
        # + fastinter 200 ms) several times over; balancing clients leave it at once (health
        # watch).
        lame_duck = ["--lame_duck_s", str(self.args.lame_duck_s)] if self.args.lame_duck_s else []
        self.spawn([self.args.server_bin, "--listen", self.address, "--port_file", self.port_file,
                    "--models", self.args.models,
                    "--metrics_address", f"127.0.0.1:{self.metrics_port}",
                    "--session_store", self.redis.url(), "--drain_sessions_s", "0",
                    *lame_duck, "--drain_timeout_s", "10"])
        bounded_wait(lambda: os.path.exists(self.port_file) or not self.running(),
                     f"{self.name} to listen", 30)
        if not self.running():
            self.dump()
            fail(f"{self.name} exited while starting")
        self.wait_health(serving=True)

    def healthy(self):
        done = subprocess.run([self.args.health_bin, "--server", self.address, "--timeout_s", "2"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=10)
        return done.returncode == 0

    def wait_health(self, serving, timeout_s=30):
        state = "SERVING" if serving else "NOT_SERVING"
        bounded_wait(lambda: self.healthy() == serving, f"{self.name} to report {state}",
                     timeout_s, poll_s=0.1)

    def decisions(self):
        """ObserveAndPlan calls this process has answered OK (0 when it is not up)."""
        try:
            text = urllib.request.urlopen(f"http://127.0.0.1:{self.metrics_port}/metrics",
                                          timeout=5).read().decode()
        except OSError:
            return 0
        # Summed over every series of the call (other labels, e.g. the model, may split it).
        total = 0
        for labels, value in re.findall(r'^vts_requests_total\{([^}]*)\} (\S+)$', text, re.M):
            if 'code="OK"' in labels and 'method="ObserveAndPlan"' in labels:
                total += int(float(value))
        return total


class Proxy(Process):
    def __init__(self, args, workdir, replicas):
        super().__init__("haproxy", workdir)
        self.port, self.stats_port = free_port(), free_port()
        self.address = f"127.0.0.1:{self.port}"
        env = dict(os.environ, VTS_PROXY_LISTEN=self.address,
                   VTS_PROXY_STATS=f"127.0.0.1:{self.stats_port}")
        env.pop("VTS_DNS_RESOLVER", None)
        for i, replica in enumerate(replicas, 1):
            env[f"VTS_REPLICA_{i}"] = replica.address
        self.spawn([args.haproxy_bin, "-db", "-f", args.haproxy_cfg], env=env)
        bounded_wait(lambda: self.servers_up() == len(replicas) or not self.running(),
                     "HAProxy to see every replica UP", 30, poll_s=0.1)
        if not self.running():
            self.dump()
            fail("haproxy exited while starting")

    def stats(self):
        try:
            text = urllib.request.urlopen(f"http://127.0.0.1:{self.stats_port}/stats;csv",
                                          timeout=5).read().decode()
        except OSError:
            return []
        header, *rows = text.splitlines()
        names = header.lstrip("# ").split(",")
        return [dict(zip(names, row.split(","))) for row in rows
                if row.startswith("replicas,") and not row.startswith("replicas,BACKEND")]

    def servers_up(self):
        return sum(1 for row in self.stats() if row["status"] == "UP")


class Fleet:
    def __init__(self, args, workdir, persistent_redis=False):
        self.redis = Redis(workdir, persistent_redis)
        self.replicas = [Replica(args, workdir, i, self.redis) for i in (1, 2, 3)]
        self.proxy = Proxy(args, workdir, self.replicas)

    def decisions(self):
        return sum(r.decisions() for r in self.replicas)

    def dump(self):
        for p in [self.redis, *self.replicas, self.proxy]:
            p.dump(15)


def eval_model(args):
    if args.model.endswith("/oracle"):
        return "oracle"
    return os.path.join(args.models, *args.model.split("/"))


class Runs:
    """The two concurrent vts-client runs (through the proxy, through client-side balancing) and
    the in-process vts-eval run they must match. With `continuous`, a run that finishes is started
    again (same seed, so the same expected actions) until finish(): the workload then outlasts
    disturbances that take wall time (a replica's restart) however fast the machine plans."""

    def __init__(self, args, workdir, fleet, continuous=False):
        self.args, self.workdir, self.continuous, self.stopping = args, workdir, continuous, False
        targets = {"proxy": fleet.proxy.address,
                   "balanced": ",".join(r.address for r in fleet.replicas)}
        self.targets = {name: targets[name] for name in args.paths.split(",")}
        self.batches = {name: [] for name in self.targets}  # (process, json) per run, in order
        for name in self.targets:
            self.spawn(name)
        self.eval_json = os.path.join(workdir, "eval.json")
        self.eval = Process("eval", workdir)
        self.eval.spawn([args.eval_bin, "--model_dir", eval_model(args), "--episodes",
                         str(EPISODES), "--seed", str(SEED), "--queries", str(args.queries),
                         "--json", self.eval_json])

    def spawn(self, name):
        n = len(self.batches[name])
        client = Process(f"client_{name}_{n}", self.workdir)
        out = os.path.join(self.workdir, f"{name}_{n}.json")
        client.spawn([self.args.client_bin, "--server", self.targets[name], "--model",
                      self.args.model, "--episodes", str(EPISODES), "--concurrency", str(EPISODES),
                      "--seed", str(SEED), "--queries", str(self.args.queries), "--max_retries",
                      str(self.args.max_retries), "--json", out])
        self.batches[name].append((client, out))

    def check_exit(self, client, fleet=None):
        if client.proc.returncode != 0:
            client.dump()
            if fleet is not None:
                fleet.dump()
            fail(f"{client.name} exited {client.proc.returncode}: an episode failed")

    def all_running(self):
        """True while every run is live; in continuous mode, restarts those that finished well."""
        ended = []
        for name, batches in self.batches.items():
            client = batches[-1][0]
            if client.running():
                continue
            self.check_exit(client)
            if self.continuous and not self.stopping:
                self.spawn(name)
            else:
                client.dump(5)
                ended.append(client)
        return not ended

    def finish(self, fleet):
        self.stopping = True
        for client in [b[-1][0] for b in self.batches.values()] + [self.eval]:
            try:
                client.proc.wait(timeout=240 * TIMEOUT_SCALE)
            except subprocess.TimeoutExpired:
                fleet.dump()
                fail(f"{client.name} did not finish within 240 s")
            self.check_exit(client, fleet)
        local = json.load(open(self.eval_json))["per_episode"]
        if len(local) != EPISODES:
            fail(f"vts-eval reported {len(local)} episodes, expected {EPISODES}")
        for name, batches in self.batches.items():
            for client, out in batches:
                episodes = json.load(open(out))["per_episode"]
                if len(episodes) != EPISODES:
                    fail(f"{client.name}: expected {EPISODES} episodes, got {len(episodes)}")
                for r, l in zip(episodes, local):
                    if r["actions"] != l["actions"]:
                        fail(f"{client.name}, episode {r.get('episode')}: actions differ from "
                             "vts-eval's")
            service = json.load(open(batches[-1][1]))["service"]
            print(f"{name}: {len(batches)} run(s) of {EPISODES} episodes finished, actions == "
                  f"vts-eval; last run: {service}", flush=True)


def wait_for_decisions(fleet, runs, count, what):
    bounded_wait(lambda: fleet.decisions() >= count, f"{count} served decisions ({what})", 120,
                 alive=runs.all_running)


def scenario_failover(args, workdir):
    fleet = Fleet(args, workdir)
    runs = Runs(args, workdir, fleet)
    victim = fleet.replicas[1]
    # Its share of the run so far proves it held live sessions' state when it died.
    bounded_wait(lambda: victim.decisions() >= args.disturb_after,
                 f"{victim.name} to serve {args.disturb_after} decisions", 120,
                 alive=runs.all_running)
    victim.proc.kill()
    victim.proc.wait()
    survivors = [r for r in fleet.replicas if r is not victim]
    base = sum(r.decisions() for r in survivors)
    print(f"kill -9 {victim.name}; the others had served {base} decisions", flush=True)
    wait_for_decisions_of(survivors, runs, base + args.disturb_after, "after the kill")
    runs.finish(fleet)
    print_proxy_retries(fleet.proxy)


def wait_for_decisions_of(replicas, runs, count, what):
    bounded_wait(lambda: sum(r.decisions() for r in replicas) >= count,
                 f"{count} served decisions {what}", 120, alive=runs.all_running)


def scenario_rolling(args, workdir):
    fleet = Fleet(args, workdir)
    runs = Runs(args, workdir, fleet, continuous=True)
    for replica in fleet.replicas * args.rounds:
        # Counted on the others: a restarted replica's counter starts again at 0.
        others = [r for r in fleet.replicas if r is not replica]
        base = sum(r.decisions() for r in others)
        wait_for_decisions_of(others, runs, base + args.disturb_after,
                              f"before restarting {replica.name}")
        rc = replica.stop(signal.SIGTERM)
        if rc != 0:
            replica.dump()
            fail(f"{replica.name} exited {rc} after SIGTERM, expected 0")
        print(f"{replica.name} drained and exited 0; starting it again", flush=True)
        replica.start()
        bounded_wait(lambda: fleet.proxy.servers_up() == 3, "HAProxy to see every replica UP",
                     30, alive=runs.all_running, poll_s=0.1)
    runs.finish(fleet)
    print_proxy_retries(fleet.proxy)


def scenario_redis_restart(args, workdir):
    fleet = Fleet(args, workdir, persistent_redis=True)
    runs = Runs(args, workdir, fleet)
    wait_for_decisions(fleet, runs, args.disturb_after, "before the Redis restart")
    fleet.redis.proc.kill()
    fleet.redis.proc.wait()
    print("kill -9 redis-server", flush=True)
    for replica in fleet.replicas:
        replica.wait_health(serving=False)
    served_while_down = fleet.decisions()
    if not runs.all_running():
        fail("the runs ended before Redis came back")
    fleet.redis.start()
    print(f"redis-server started again on its append-only file: {fleet.redis.cli('DBSIZE')} keys",
          flush=True)
    for replica in fleet.replicas:
        replica.wait_health(serving=True)
    wait_for_decisions(fleet, runs, served_while_down + args.disturb_after,
                       "after the Redis restart")
    runs.finish(fleet)


def print_proxy_retries(proxy):
    rows = proxy.stats()
    print("haproxy per replica (status, retries, redispatches, connection errors):",
          [(r["svname"], r["status"], r["wretr"], r["wredis"], r["econ"]) for r in rows],
          flush=True)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("scenario", choices=["failover", "rolling", "redis_restart"])
    for flag in ["server_bin", "health_bin", "client_bin", "eval_bin", "models", "haproxy_cfg",
                 "workdir"]:
        parser.add_argument("--" + flag, default="")
    parser.add_argument("--haproxy_bin", default="haproxy")
    parser.add_argument("--model", default="floor/oracle")
    parser.add_argument("--queries", type=int, default=100)
    parser.add_argument("--max_retries", type=int, default=12)
    parser.add_argument("--paths", default="proxy,balanced",
                        help="the runs: through the proxy, balancing over the replicas, or both")
    parser.add_argument("--lame_duck_s", type=float, default=2,
                        help="the replicas' --lame_duck_s (0 shows what the lame duck prevents)")
    parser.add_argument("--rounds", type=int, default=1,
                        help="rolling: restarts of every replica, one after the other")
    parser.add_argument("--disturb_after", type=int, default=40,
                        help="decisions served before (and after) each disturbance")
    args = parser.parse_args()
    run_scenario(args, globals()["scenario_" + args.scenario])


if __name__ == "__main__":
    main()
