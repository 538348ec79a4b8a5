#!/usr/bin/python3
"""Process-level tests of the planning service: starts the real vts-server on 127.0.0.1 (port 0,
read back from --port_file), waits for grpc.health.v1 SERVING with vts-health, runs one scenario
and checks that SIGTERM drains the server and it exits 0. Every wait is bounded.

  service_harness.py {drain,client,loadgen,python} --server_bin B --health_bin H --models D ...
"""
import argparse
import atexit
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request

from harness_common import TIMEOUT_SCALE, fail, free_port, run_scenario


def run_rc(cmd, timeout=120, cwd=None):
    """Runs cmd, returns (exit code, output) without failing on a non-zero exit."""
    print("+", " ".join(cmd), flush=True)
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=timeout * TIMEOUT_SCALE, cwd=cwd)
    print(done.stdout, flush=True)
    return done.returncode, done.stdout


def run(cmd, timeout=120, cwd=None):
    """Runs cmd and fails the scenario unless it exits 0; returns its output."""
    rc, output = run_rc(cmd, timeout, cwd)
    if rc != 0:
        fail(f"{cmd[0]} exited {rc}")
    return output


class Server:
    def __init__(self, args, workdir, *extra, client_flags=()):
        self.port_file = os.path.join(workdir, f"port.{os.getpid()}.{time.monotonic_ns()}")
        self.log_path = self.port_file + ".log"
        self.log = open(self.log_path, "w")
        cmd = [args.server_bin, "--listen", "127.0.0.1:0", "--port_file", self.port_file,
               "--models", args.models, "--drain_timeout_s", "10", *extra]
        print("+", " ".join(cmd), flush=True)
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT)
        atexit.register(self.kill)  # a failed scenario must not leave the server running
        give_up = time.monotonic() + 30
        while not os.path.exists(self.port_file):
            if self.proc.poll() is not None or time.monotonic() > give_up:
                self.dump()
                fail("vts-server did not start listening")
            time.sleep(0.05)
        self.address = "127.0.0.1:" + open(self.port_file).read().strip()
        run([args.health_bin, "--server", self.address, "--wait_s", "30", *client_flags],
            timeout=60)

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def dump(self):
        self.log.flush()
        lines = open(self.log_path).read().splitlines()
        print("\n".join(["server log (tail):"] + lines[-30:]), flush=True)

    def stop(self, expect_rc=0):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.dump()
            fail("vts-server did not exit within 30 s of SIGTERM")
        self.dump()
        if rc != expect_rc:
            fail(f"vts-server exited {rc} after SIGTERM, expected {expect_rc}")
        return open(self.log_path).read()


def compare_actions(remote_json, local_json, episodes, what):
    remote, local = json.load(open(remote_json)), json.load(open(local_json))
    if len(remote["per_episode"]) != episodes or len(local["per_episode"]) != episodes:
        fail(f"{what}: expected {episodes} episodes in both reports")
    for r, l in zip(remote["per_episode"], local["per_episode"]):
        if r["actions"] != l["actions"]:
            fail(f"{what}, episode {r.get('episode')}: remote actions differ from in-process")
    print(f"{what}: remote == in-process for {episodes} episodes; service:", remote["service"])
    return remote


def scenario_client(args, workdir):
    flagfile = os.path.join(workdir, "server.flags")  # also exercises --flagfile
    with open(flagfile, "w") as f:
        f.write("--log_requests=false\n--workers=1\n--reflection\n")
    server = Server(args, workdir, "--flagfile", flagfile)
    # Pictures of one episode per domain: Light-Dark's camera images travel to the server too.
    for what, domain, remote_model, local_model, episodes, render in [
            ("oracle", "floor", "floor/oracle", "oracle", 3, True),
            ("learned floor/v1", "floor", "floor/v1", os.path.join(args.models, "floor", "v1"), 3,
             False),
            ("learned lightdark/v3", "lightdark", "lightdark/v3",
             os.path.join(args.models, "lightdark", "v3"), 1, True)]:
        client_json = os.path.join(workdir, f"client.{episodes}.{remote_model.replace('/', '_')}.json")
        eval_json = os.path.join(workdir, "eval." + os.path.basename(client_json)[len("client."):])
        common = ["--domain", domain, "--episodes", str(episodes), "--seed", "5", "--json"]
        client_render, eval_render = client_json + ".pictures", eval_json + ".pictures"
        run([args.client_bin, "--server", server.address, "--model", remote_model,
             "--concurrency", "2", *common, client_json,
             *(["--render", client_render] if render else [])])
        run([args.eval_bin, "--model_dir", local_model, *common, eval_json,
             *(["--render", eval_render] if render else [])])
        remote = compare_actions(client_json, eval_json, episodes, what)
        if "overhead_ms_p50" not in remote["service"]:
            fail("vts-client JSON lacks the service section")
        if render:
            compare_pictures(client_render, eval_render, remote["per_episode"][0]["steps"])
    server.stop()


def scenario_world(args, workdir):
    """Issue 20's end to end: a world file trained in seconds, served with its analytic model,
    driven by vts-client (the same actions as vts-eval in process, for the learned and the
    analytic model), GetWorld and its refusals, task overrides on a world, and the Python
    World driving the served model (examples/own_world.py)."""
    import copy
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    world_file = os.path.join(args.world_dir, "two_rooms.json")
    served = copy.copy(args)
    served.models = os.path.join(workdir, "models")
    bundle = os.path.join(served.models, "two_rooms", "v1")
    run([args.train_bin, "--world", world_file, "--out", bundle, "--steps", "40",
         "--checkpoint_every", "0", "--progress=false"], timeout=900)
    manifest = json.load(open(os.path.join(bundle, "manifest.json")))
    server = Server(served, workdir, "--log_requests=false")
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    models = {m.name: m for m in stub.ListModels(planner_pb2.ListModelsRequest(), timeout=30).models}
    for name in ["two_rooms/v1", "two_rooms/latest", "two_rooms/analytic"]:
        info = models.get(name)
        if info is None or info.error:
            fail(f"{name} is not served: {info}")
        if info.domain != "two_rooms" or info.world_digest != manifest["world_digest"]:
            fail(f"{name}: domain {info.domain!r}, digest {info.world_digest!r}")
        if list(info.state_lower) != [0, 0] or list(info.state_upper) != [2, 1]:
            fail(f"{name}: bounds {list(info.state_lower)} {list(info.state_upper)}")
        if len(info.action_vectors) != 8 or info.observation_dim != 4:
            fail(f"{name}: {len(info.action_vectors)} actions, {info.observation_dim} values")
    if models["two_rooms/analytic"].learned or not models["two_rooms/v1"].learned:
        fail("the analytic model is listed as learned or the bundle as not")
    world = stub.GetWorld(planner_pb2.GetWorldRequest(model="two_rooms/latest"), timeout=30)
    if world.model != "two_rooms/v1" or world.world_json != open(world_file).read():
        fail(f"GetWorld sent {world.model} and another world file")
    if world.digest != manifest["world_digest"] or world.map_png:
        fail("GetWorld's digest is not the bundle's, or a range world came with a map")
    for model, code in [("floor/oracle", grpc.StatusCode.FAILED_PRECONDITION),
                        ("nowhere/v1", grpc.StatusCode.INVALID_ARGUMENT)]:
        try:
            stub.GetWorld(planner_pb2.GetWorldRequest(model=model), timeout=30)
            fail(f"GetWorld({model}) succeeded")
        except grpc.RpcError as e:
            if e.code() != code:
                fail(f"GetWorld({model}): {e.code()}, expected {code}")
    # Task overrides: a rectangle is a trap, a disc is refused and makes no session.
    task = planner_pb2.TaskOverrides(extra_traps=[planner_pb2.Region(x=0.4, y=0.4, width=0.2,
                                                                      height=0.2)])
    reset = stub.Reset(planner_pb2.ResetRequest(model="two_rooms/v1", seed=3, task=task),
                       timeout=30)
    if reset.world_digest != manifest["world_digest"] or list(reset.state_upper) != [2, 1]:
        fail("ResetResponse lacks the world digest or the bounds")
    try:
        stub.Reset(planner_pb2.ResetRequest(model="two_rooms/v1", task=planner_pb2.TaskOverrides(
            extra_traps=[planner_pb2.Region(x=0.5, y=0.5, radius=0.1)])), timeout=30)
        fail("a disc trap on a world was accepted")
    except grpc.RpcError as e:
        if e.code() != grpc.StatusCode.INVALID_ARGUMENT or "rectangles" not in e.details():
            fail(f"a disc trap: {e.code()} {e.details()}")
    for what, remote_model, local in [
            ("learned two_rooms/v1", "two_rooms/v1", ["--model_dir", bundle]),
            ("two_rooms/analytic", "two_rooms/analytic",
             ["--world", os.path.join(bundle, "world.json"), "--model_dir", "analytic"])]:
        tag = remote_model.replace("/", "_")
        client_json = os.path.join(workdir, f"client.{tag}.json")
        eval_json = os.path.join(workdir, f"eval.{tag}.json")
        common = ["--episodes", "2", "--seed", "5", "--json"]
        run([args.client_bin, "--server", server.address, "--model", remote_model, *common,
             client_json, "--render", client_json + ".pictures"], timeout=300)
        run([args.eval_bin, *local, *common, eval_json], timeout=300)
        compare_actions(client_json, eval_json, 2, what)
        if not os.path.exists(os.path.join(client_json + ".pictures", "episode_0.png")):
            fail(f"{what}: no episode picture")
    # The Python World drives the served model, its world fetched with GetWorld.
    package = os.path.join(workdir, "package")
    shutil.copytree(args.python_package, package, ignore=shutil.ignore_patterns(
        "build", "*.egg-info", "__pycache__"))
    venv = os.path.join(workdir, "venv")
    run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv])
    python = os.path.join(venv, "bin", "python")
    os.environ["VTS_PROTO_DIR"] = args.proto_dir
    run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--quiet", package],
        timeout=300)
    out = run([python, os.path.join(package, "examples", "own_world.py"), "--server",
               server.address, "--model", "two_rooms/v1", "--episodes", "2", "--seed", "4"],
              timeout=300)
    if out.count("episode") < 2:
        fail("own_world.py did not report two episodes")
    server.stop()


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        fail(f"{path} is not a PNG")
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def compare_pictures(remote_dir, local_dir, steps):
    """vts-client --render draws the remote episode 0 exactly as vts-eval draws it in-process: the
    same belief, plan and root-action values arrive over the wire, so the PNGs match byte for byte."""
    expected = [f"episode_0_step_{t:03d}.png" for t in range(steps)] + ["episode_0.png"]
    for where in (remote_dir, local_dir):
        names = sorted(os.listdir(where)) if os.path.isdir(where) else []
        if names != sorted(expected):
            fail(f"{where}: expected {len(expected)} pictures of episode 0, found {names[:5]}...")
    for name in expected:
        remote = open(os.path.join(remote_dir, name), "rb").read()
        if not remote.startswith(b"\x89PNG\r\n\x1a\n"):
            fail(f"{name} from vts-client is not a PNG")
        if remote != open(os.path.join(local_dir, name), "rb").read():
            fail(f"{name}: vts-client's picture differs from vts-eval's")
    print(f"vts-client --render == vts-eval --render for {len(expected)} pictures")


def scenario_loadgen(args, workdir):
    server = Server(args, workdir, "--log_requests=false", "--max_sessions", "3")
    out = os.path.join(workdir, "load.json")
    base = [args.loadgen_bin, "--server", server.address, "--warmup_s", "0.3", "--measure_s", "1",
            "--json", out]
    run(base + ["--concurrency", "2"])
    report = json.load(open(out))
    if report["rpcs"]["ObserveAndPlan"]["ok"] < 1 or report["domain"] != "floor":
        fail("no successful ObserveAndPlan under load")
    width, height = png_size(os.path.join(workdir, "load.png"))
    print(f"latency histogram load.png: {width}x{height}")
    # Light-Dark: the domain comes from ListModels, so the observations are its camera frames.
    run(base + ["--model", "lightdark/v3", "--concurrency", "2", "--queries", "20",
                "--max_error_rate", "0"], timeout=180)
    report = json.load(open(out))
    if report["domain"] != "lightdark" or report["failed"] != 0 or \
            report["rpcs"]["ObserveAndPlan"]["ok"] < 1:
        fail(f"loadgen on lightdark/v3: expected successes and no failure, got {report}")
    # Open loop: a fixed schedule of sends, whatever the answers.
    run(base + ["--concurrency", "2", "--request_rate", "20"])
    report = json.load(open(out))
    if report["mode"] != "open" or report["rpcs"]["ObserveAndPlan"]["ok"] < 1:
        fail(f"open-loop run: expected successful calls, got {report}")
    # Every call failing (a model the server does not have) is a failed run.
    rc, _ = run_rc(base + ["--model", "nope/v1", "--domain", "floor", "--concurrency", "1"])
    if rc == 0 or json.load(open(out))["failed"] < 1:
        fail(f"loadgen exited {rc} although every call failed")
    rc, output = run_rc(base + ["--model", "nope/v1", "--concurrency", "1"])
    if rc == 0 or "not served" not in output:
        fail(f"loadgen on an unknown model exited {rc} without naming the problem")
    rc, output = run_rc(base[:-1] + [os.path.join(workdir, "no_such_dir", "load.json"),
                                     "--measure_s", "0.3"])
    if rc == 0 or "failed to write" not in output:
        fail(f"loadgen exited {rc} although its --json could not be written")
    # More sessions than the cap of 3: the refusals are the point, so any error rate passes.
    run(base + ["--concurrency", "6", "--max_error_rate", "1"])
    report = json.load(open(out))
    codes = report["rpcs"].get("Reset", {}).get("codes", {})
    if codes.get("RESOURCE_EXHAUSTED", 0) < 1:
        fail(f"expected RESOURCE_EXHAUSTED at the session cap, got {codes}")
    server.stop()


def scenario_python(args, workdir):
    """client/python installed into a clean venv (Debian's Python, offline), its tests run from a
    copy (so that the installed package is what they import), then both examples."""
    package = os.path.join(workdir, "package")
    shutil.copytree(args.python_package, package, ignore=shutil.ignore_patterns(
        "build", "*.egg-info", "__pycache__"))
    venv = os.path.join(workdir, "venv")
    run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv])
    python = os.path.join(venv, "bin", "python")
    os.environ["VTS_PROTO_DIR"] = args.proto_dir
    run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--quiet", package],
        timeout=300)
    tests = os.path.join(workdir, "tests_only")
    shutil.copytree(os.path.join(package, "tests"), os.path.join(tests, "tests"))
    os.environ.update(VTS_SERVER_BIN=args.server_bin, VTS_WORLD_BIN=args.world_bin,
                      VTS_MODELS=args.models, VTS_WORLD_GOLDEN_BIN=args.world_golden_bin,
                      VTS_WORLD_FILES=args.world_files)
    run([python, "-c", "import vts_client, sys; assert '/venv/' in vts_client.__file__, "
         "vts_client.__file__"])
    run([python, "-m", "unittest", "discover", "-s", os.path.join(tests, "tests"), "-t", tests],
        timeout=600)
    server = Server(args, workdir, "--log_requests=false")
    examples = os.path.join(package, "examples")
    out = run([python, os.path.join(examples, "floor_episode.py"), "--server", server.address,
               "--episodes", "2", "--seed", "3", "--require_goal"])
    if out.count("reached the goal") != 2:
        fail("the Floor example did not report two outcomes")
    out = run([python, os.path.join(examples, "light_dark_episode.py"), "--server", server.address,
               "--world", args.world_bin, "--model", "lightdark/v3", "--seed", "2",
               "--require_goal"], timeout=300)
    if "reached the goal" not in out:
        fail("the Light-Dark example did not report an outcome")
    if args.world_files:  # own_world.py on a world file, no server (no world model served yet)
        out = run([python, os.path.join(examples, "own_world.py"), "--world",
                   os.path.join(args.world_files, "edges.json"), "--random", "--episodes", "2"])
        if out.count("episode ") != 2:
            fail("own_world.py did not report two episodes")
    server.stop()


def scenario_node(args, workdir):
    """client/node: `npm ci` from the committed lockfile (the npm cache kept under the build tree,
    so later runs need no network), then a Floor episode against the real server."""
    node, npm = shutil.which("node"), shutil.which("npm")
    if not node or not npm:
        print("SKIP: node or npm not on PATH; scripts/install_deps.sh installs nodejs and npm")
        sys.exit(77)
    package = os.path.join(workdir, "node")
    shutil.copytree(args.node_package, package, ignore=shutil.ignore_patterns("node_modules"))
    run([npm, "ci", "--cache", args.npm_cache, "--prefer-offline", "--no-audit", "--no-fund"],
        cwd=package, timeout=300)
    server = Server(args, workdir, "--log_requests=false")
    out = run([node, os.path.join(package, "floor_episode.js"), "--server", server.address,
               "--world", args.world_bin, "--proto", args.proto_dir, "--episodes", "2",
               "--seed", "3", "--require_goal"])
    if out.count("reached the goal") != 2:
        fail("the Node.js client did not report two outcomes")
    server.stop()


def scenario_drain(args, workdir):
    metrics_port = free_port()
    server = Server(args, workdir, "--metrics_address", f"127.0.0.1:{metrics_port}",
                    "--drain_sessions_s", "60")
    text = urllib.request.urlopen(f"http://127.0.0.1:{metrics_port}/metrics", timeout=10).read()
    for name in [b"vts_sessions_active", b"vts_network_inference_seconds_count",
                 b"vts_tree_search_seconds_count", b"vts_queue_wait_seconds_count",
                 b"vts_requests_in_flight", b"vts_queue_depth", b'vts_build_info{version="']:
        if name not in text:
            fail(f"metrics endpoint lacks {name.decode()}")
    load_json = os.path.join(workdir, "drain_load.json")
    # Long enough to outlast the wait below, the SIGTERM and the refused client's start on a loaded
    # machine (4 s was not: the load closed its sessions, the drain ended and the server was gone
    # before the refused client connected).
    load = subprocess.Popen([args.loadgen_bin, "--server", server.address, "--concurrency", "2",
                             "--warmup_s", "0", "--measure_s", "15", "--queries", "2000",
                             "--json", load_json],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Wait until requests are in flight; on a loaded machine the first may take a while.
    # Without --auth_tokens_file every call is tenant "".
    counted = b'vts_requests_total{code="OK",method="ObserveAndPlan",model="floor/oracle",tenant=""}'
    deadline = time.monotonic() + 30
    text = b""
    while counted not in text and time.monotonic() < deadline and load.poll() is None:
        time.sleep(0.2)
        text = urllib.request.urlopen(f"http://127.0.0.1:{metrics_port}/metrics", timeout=10).read()
    if counted not in text:
        fail("metrics lack request counts by method, model, tenant and code")
    if (b'vts_request_latency_seconds_count{method="ObserveAndPlan",model="floor/oracle",tenant=""}'
            not in text):
        fail("metrics lack the request latency by method, model and tenant")
    if b'vts_sessions_active_by_model{model="floor/oracle"} ' not in text:
        fail("metrics lack the live sessions by model")
    # SIGTERM while the load's two sessions are live: they keep being served (session grace),
    # a new session is refused, and the server exits soon after the load closes its sessions.
    if load.poll() is not None:
        fail("the load ended before the SIGTERM: nothing left to drain")
    server.proc.send_signal(signal.SIGTERM)
    signalled = time.monotonic()
    time.sleep(0.5)
    # Two seconds, so that a slow start (a loaded machine, a sanitizer build) still makes calls.
    refused = subprocess.run([args.loadgen_bin, "--server", server.address, "--concurrency", "1",
                              "--warmup_s", "0", "--measure_s", "2", "--json",
                              os.path.join(workdir, "drain_new.json")],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
    print(refused.stdout)
    codes = json.load(open(os.path.join(workdir, "drain_new.json")))["rpcs"].get("Reset", {})
    if codes.get("codes", {}).get("UNAVAILABLE", 0) < 1 or codes.get("ok", 0) != 0:
        fail(f"a new session during the drain should get UNAVAILABLE, got {codes}")
    load_out, _ = load.communicate(timeout=60)
    print(load_out)
    report = json.load(open(load_json))["rpcs"]["ObserveAndPlan"]
    if set(report["codes"]) != {"OK"}:
        fail(f"live sessions were not served during the drain: {report['codes']}")
    log = server.stop(expect_rc=0)
    waited = time.monotonic() - signalled
    if waited > 40:
        fail(f"the server took {waited:.1f} s to stop after its sessions closed (grace 60 s)")
    print(f"stopped {waited:.1f} s after SIGTERM; the load's sessions were served throughout")
    records = log_records(log)  # every line one JSON object with a timestamp and a level
    events = {r.get("event") for r in records}
    if not {"listening", "serving", "draining", "stopped"} <= events:
        fail(f"server log lacks startup/draining/stopped events: {sorted(map(str, events))}")
    if not any(r.get("rpc") == "ObserveAndPlan" and r.get("code") == "OK" for r in records):
        fail("server log lacks per-request lines")


def scenario_config(args, workdir):
    """A flag on the command line overrides the same flag in a --flagfile, even when the file
    comes later; a flag only in the file applies."""
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    flagfile = os.path.join(workdir, "server.flags")
    with open(flagfile, "w") as f:
        f.write("--max_sessions=1\n--log_requests=false\n")
    server = Server(args, workdir, "--max_sessions", "2", "--flagfile", flagfile)
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    codes = []
    for seed in range(3):
        try:
            stub.Reset(planner_pb2.ResetRequest(model="floor/oracle", seed=seed), timeout=30)
            codes.append("OK")
        except grpc.RpcError as e:
            codes.append(e.code().name)
    if codes != ["OK", "OK", "RESOURCE_EXHAUSTED"]:
        server.dump()
        fail(f"expected the command line's --max_sessions 2 (two sessions, the third refused), "
             f"got {codes}")
    records = log_records(server.stop())
    if any("rpc" in r for r in records):
        fail("--log_requests=false from the flagfile was not applied: request lines were logged")
    print("command line over flagfile: --max_sessions 2 held; the file's --log_requests applied")


def scenario_bad_mount(args, workdir):
    """A models directory that is missing, empty or holds a broken bundle: with --require_models
    the server refuses to start (it never answers SERVING); without it, a broken manifest.json is
    an error line in the log and a ListModels entry with its error, and the rest is served."""
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    empty = os.path.join(workdir, "empty_models")
    os.makedirs(empty)
    broken = os.path.join(workdir, "broken_models")
    shutil.copytree(os.path.join(args.models, "floor", "v1"), os.path.join(broken, "floor", "v1"))
    os.makedirs(os.path.join(broken, "floor", "v2"))
    with open(os.path.join(broken, "floor", "v2", "manifest.json"), "w") as f:
        f.write('{"domain": "floor", "architecture": ')  # cut short, as by a failed copy
    for models, what in [(os.path.join(workdir, "not_mounted"), "a missing directory"),
                         (empty, "an empty directory"), (broken, "a broken bundle")]:
        cmd = [args.server_bin, "--listen", "127.0.0.1:0", "--models", models, "--require_models",
               "--port_file", os.path.join(workdir, "port.unused")]
        try:
            rc, output = run_rc(cmd, timeout=30)
        except subprocess.TimeoutExpired:
            fail(f"--require_models with {what}: the server started and kept running")
        if rc == 0:
            fail(f"--require_models with {what} started")
        records = log_records(output)
        if not any(r["level"] == "error" and models in r.get("detail", "") for r in records):
            fail(f"--require_models with {what}: no error line naming {models}")
    server = Server(args, workdir, "--models", broken)
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    listed = {m.name: m for m in stub.ListModels(planner_pb2.ListModelsRequest(), timeout=10).models}
    if "floor/v2" not in listed or "manifest" not in listed["floor/v2"].error:
        fail(f"ListModels should report floor/v2 with its manifest error, got {listed}")
    if listed["floor/v1"].error or not listed["floor/v1"].learned:
        fail("the intact bundle floor/v1 should be served")
    stub.Reset(planner_pb2.ResetRequest(model="floor/v1", seed=1), timeout=30)
    try:
        stub.Reset(planner_pb2.ResetRequest(model="floor/v2", seed=1), timeout=30)
        fail("a session was created on the broken bundle")
    except grpc.RpcError as e:
        if e.code() != grpc.StatusCode.INVALID_ARGUMENT:
            fail(f"Reset on the broken bundle: expected INVALID_ARGUMENT, got {e.code()}")
    records = log_records(server.stop())
    if not any(r["level"] == "error" and r.get("event") == "model_failed" and
               r.get("model") == "floor/v2" for r in records):
        fail("the broken bundle was not logged as an error")
    print("bad mounts refused with --require_models; a broken bundle logged and listed")


def scenario_hot_reload(args, workdir):
    """The model repository changes under a running server: a version copied in is loaded,
    warmed and listed (and becomes floor/latest) while a session on another version goes on
    planning; a removed version refuses new sessions while the live one finishes; SIGHUP reloads
    without polling. Every wait polls ListModels, bounded."""
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    models = os.path.join(workdir, "models")
    shutil.copytree(os.path.join(args.models, "floor", "v1"), os.path.join(models, "floor", "v1"))

    def add_version(version):
        # Copied under a dot name (not listed) and renamed: the server never sees half a bundle.
        staging = os.path.join(models, "floor", "." + version)
        shutil.copytree(os.path.join(args.models, "floor", "v1"), staging)
        os.rename(staging, os.path.join(models, "floor", version))

    def listed(stub):
        return {m.name: m for m in stub.ListModels(planner_pb2.ListModelsRequest(), timeout=10).models}

    def wait_for(stub, what, condition, on_each=lambda: None):
        give_up = time.monotonic() + 60 * TIMEOUT_SCALE
        while True:
            models_now = listed(stub)
            if condition(models_now):
                return models_now
            if time.monotonic() > give_up:
                fail(f"ListModels never showed {what}: {sorted(models_now)}")
            on_each()
            time.sleep(0.05)

    observation = planner_pb2.Observation(
        vector=planner_pb2.FloatVector(values=[0.7, 0.25, 0.7, 0.25]))
    server = Server(args, workdir, "--models", models, "--model_poll_s", "0.2",
                    "--log_requests=false")
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    first = listed(stub)
    if first.get("floor/latest") is None or first["floor/latest"].alias_of != "floor/v1":
        fail(f"floor/latest should resolve to floor/v1 at start: {first}")
    live = stub.Reset(planner_pb2.ResetRequest(model="floor/latest", seed=3), timeout=30)
    if live.model != "floor/v1":
        fail(f"a session on floor/latest should run on floor/v1, got {live.model}")
    steps = [0]

    def plan_live():
        request = planner_pb2.ObserveAndPlanRequest(session_id=live.session_id,
                                                    observation=observation)
        if steps[0] > 0:
            request.executed_action = 0
        stub.ObserveAndPlan(request, timeout=30)
        steps[0] += 1

    plan_live()
    add_version("v2")
    now = wait_for(stub, "floor/v2", lambda m: "floor/v2" in m and not m["floor/v2"].error,
                   on_each=plan_live)
    if now["floor/latest"].alias_of != "floor/v2" or not now["floor/v2"].learned:
        fail(f"after adding floor/v2, floor/latest should give it: {now}")
    on_v2 = stub.Reset(planner_pb2.ResetRequest(model="floor/v2", seed=1), timeout=30)
    on_latest = stub.Reset(planner_pb2.ResetRequest(model="floor/latest", seed=1), timeout=30)
    if on_v2.model != "floor/v2" or on_latest.model != "floor/v2":
        fail(f"new sessions: floor/v2 gave {on_v2.model}, floor/latest gave {on_latest.model}")
    plan_live()

    shutil.rmtree(os.path.join(models, "floor", "v1"))
    wait_for(stub, "floor/v1 retired", lambda m: "floor/v1" in m and m["floor/v1"].retired)
    try:
        stub.Reset(planner_pb2.ResetRequest(model="floor/v1", seed=1), timeout=30)
        fail("a new session was created on the removed floor/v1")
    except grpc.RpcError as e:
        if e.code() != grpc.StatusCode.FAILED_PRECONDITION or "floor/v1" not in e.details():
            fail(f"Reset on the removed floor/v1: expected FAILED_PRECONDITION naming it, got "
                 f"{e.code()} {e.details()}")
    for _ in range(3):  # the live session on floor/v1 finishes its episode
        plan_live()
    stub.CloseSession(planner_pb2.CloseSessionRequest(session_id=live.session_id), timeout=30)
    print(f"hot reload: floor/v2 added and floor/v1 retired while a session planned {steps[0]} "
          "steps on floor/v1")
    records = log_records(server.stop())
    for event, model in [("model_loaded", "floor/v2"), ("model_retired", "floor/v1")]:
        if not any(r.get("event") == event and r.get("model") == model for r in records):
            fail(f"no {event} log line for {model}")

    # Without polling, SIGHUP looks at the repository.
    server = Server(args, workdir, "--models", models, "--log_requests=false")
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    add_version("v3")
    server.proc.send_signal(signal.SIGHUP)
    now = wait_for(stub, "floor/v3 after SIGHUP", lambda m: "floor/v3" in m)
    if now["floor/latest"].alias_of != "floor/v3":
        fail(f"after SIGHUP floor/latest should give floor/v3: {now}")
    server.stop()
    print("SIGHUP: floor/v3 loaded without polling")


def scenario_bad_manifest(args, workdir):
    """Manifest fields of the wrong kind never end the server (issue 21: a copy of floor/v3 with
    "domain": 1 aborted it with nlohmann's type_error, at start-up and at a --model_poll_s
    reload). A bad bundle present at start-up, then three more copied in while it polls: each is
    listed by ListModels with an error naming the field and the rule and logged as model_failed,
    none takes sessions or becomes floor/latest, and floor/v1 goes on serving throughout."""
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    models = os.path.join(workdir, "models")
    shutil.copytree(os.path.join(args.models, "floor", "v1"), os.path.join(models, "floor", "v1"))

    def add_bad(version, edit):
        """A copy of the shipped floor/v3 with its manifest edited, copied in under a dot name
        and renamed (as an operator would)."""
        staging = os.path.join(models, "floor", "." + version)
        shutil.copytree(os.path.join(args.models, "floor", "v3"), staging)
        path = os.path.join(staging, "manifest.json")
        manifest = json.load(open(path))
        edit(manifest)
        with open(path, "w") as f:
            json.dump(manifest, f)
        os.rename(staging, os.path.join(models, "floor", version))

    def listed(stub):
        return {m.name: m for m in stub.ListModels(planner_pb2.ListModelsRequest(), timeout=10).models}

    observation = planner_pb2.Observation(
        vector=planner_pb2.FloatVector(values=[0.7, 0.25, 0.7, 0.25]))

    def decide(stub, model):
        session = stub.Reset(planner_pb2.ResetRequest(model=model, seed=2), timeout=30)
        stub.ObserveAndPlan(planner_pb2.ObserveAndPlanRequest(session_id=session.session_id,
                                                              observation=observation), timeout=30)
        stub.CloseSession(planner_pb2.CloseSessionRequest(session_id=session.session_id),
                          timeout=30)
        return session.model

    def check_failed(now, name, fragment):
        if name not in now or fragment not in now[name].error:
            fail(f"ListModels should list {name} with an error containing {fragment!r}: "
                 f"{now.get(name)}")
        try:
            stub.Reset(planner_pb2.ResetRequest(model=name, seed=1), timeout=30)
            fail(f"a session was created on the broken {name}")
        except grpc.RpcError as e:
            if e.code() != grpc.StatusCode.INVALID_ARGUMENT or fragment not in e.details():
                fail(f"Reset on {name}: expected INVALID_ARGUMENT with {fragment!r}, got "
                     f"{e.code()} {e.details()}")

    bad = {"v2": (lambda m: m.update(domain=1), "domain is 1; must be a string")}
    add_bad("v2", bad["v2"][0])
    server = Server(args, workdir, "--models", models, "--model_poll_s", "0.2",
                    "--log_requests=false")
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    now = listed(stub)
    check_failed(now, "floor/v2", bad["v2"][1])
    if now["floor/v1"].error or now["floor/latest"].alias_of != "floor/v1":
        fail(f"floor/v1 should be served and be floor/latest: {now}")
    if decide(stub, "floor/latest") != "floor/v1":
        fail("floor/latest should give floor/v1")

    bad.update({
        "v3": (lambda m: m.update(domain=1), "domain is 1; must be a string"),
        "v4": (lambda m: m["architecture"].update(latent_dim="64"),
               'architecture.latent_dim is "64"; must be an integer in [1, 65536]'),
        "v5": (lambda m: m["agent_defaults"]["filter"].update(mirrored_start="yes"),
               'agent_defaults.filter.mirrored_start is "yes"; must be true or false'),
    })
    for version in ["v3", "v4", "v5"]:
        add_bad(version, bad[version][0])
    give_up = time.monotonic() + 60 * TIMEOUT_SCALE
    while not all(f"floor/{v}" in listed(stub) for v in bad):
        if server.proc.poll() is not None:
            server.dump()
            fail(f"vts-server exited ({server.proc.returncode}) on the hot reload of bad manifests")
        if time.monotonic() > give_up:
            fail(f"the reload never listed the bad versions: {sorted(listed(stub))}")
        time.sleep(0.05)
    time.sleep(1)  # a few more polls: the failures are not retried, nothing changes
    if server.proc.poll() is not None:
        server.dump()
        fail(f"vts-server exited ({server.proc.returncode}) after the reload of bad manifests")
    now = listed(stub)
    for version, (_, fragment) in bad.items():
        check_failed(now, f"floor/{version}", fragment)
    if now["floor/latest"].alias_of != "floor/v1":
        fail(f"a broken version became floor/latest: {now['floor/latest']}")
    for model in ["floor/v1", "floor/latest", "floor/oracle"]:
        if decide(stub, model) not in ("floor/v1", "floor/oracle"):
            fail(f"{model} was not served after the reload")
    records = log_records(server.stop())
    for version in bad:
        if not any(r["level"] == "error" and r.get("event") == "model_failed" and
                   r.get("model") == f"floor/{version}" for r in records):
            fail(f"no model_failed error line for floor/{version}")
    print(f"bad manifests at start-up and at a hot reload: {len(bad)} listed with their errors, "
          "floor/v1 served throughout, clean exit")


def http_exchange(port, request_bytes, host="127.0.0.2"):
    """Sends raw bytes to the metrics port; returns the status code (None: no answer)."""
    reply = b""
    with socket.create_connection((host, port), timeout=10) as s:
        try:  # the server may answer and close before it read everything (a reset here)
            s.sendall(request_bytes)
            s.shutdown(socket.SHUT_WR)
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                reply += chunk
        except OSError:
            pass
    first = reply.split(b"\r\n", 1)[0].split(b" ")
    return int(first[1]) if len(first) >= 2 and first[1].isdigit() else None


def scenario_metrics_port(args, workdir):
    """A browser, port scanner or liveness probe on the metrics port must not kill the server.
    The metrics listen on their own address (127.0.0.2, another loopback host than --listen's)."""
    metrics_port = free_port()
    server = Server(args, workdir, "--metrics_address", f"127.0.0.2:{metrics_port}")
    for request, expected in [(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n", 404),
                              (b"GET /x HTTP/1.1\r\n\r\n", 404),
                              (b"\x16\x03\x01garbage\r\n\r\n", 400),
                              (b"GET\r\n\r\n", 400),
                              (b"POST /metrics HTTP/1.1\r\n\r\n", 405),
                              (b"GET /metrics/../x HTTP/1.0\r\n\r\n", 404)]:
        try:
            code = http_exchange(metrics_port, request)
        except OSError as e:
            code = f"no answer ({e})"
        if code != expected:
            server.dump()
            fail(f"{request[:30]!r} on the metrics port: expected {expected}, got {code}")
        if server.proc.poll() is not None:
            server.dump()
            fail(f"vts-server died after {request[:30]!r} on the metrics port")
    # A connection that sends nothing and one that sends a huge head are cut off, not served forever.
    with socket.create_connection(("127.0.0.2", metrics_port), timeout=10):
        pass
    if http_exchange(metrics_port, b"GET /" + b"a" * 100000) not in (400, None):
        fail("an oversized request head should get 400 or a closed connection")
    text = urllib.request.urlopen(f"http://127.0.0.2:{metrics_port}/metrics", timeout=10).read()
    if b"vts_sessions_active" not in text:
        fail("the metrics endpoint stopped serving after bad requests")
    run([args.health_bin, "--server", server.address, "--wait_s", "10"], timeout=30)
    server.stop()


def log_records(log_text):
    """Every line of a server log as JSON; fails on a line that is not one object with ts/level."""
    records = []
    for line in log_text.splitlines():
        try:
            record = json.loads(line)
        except ValueError:
            fail(f"server log line is not JSON: {line[:200]!r}")
        if not isinstance(record, dict) or "ts" not in record or "level" not in record:
            fail(f"server log line lacks ts/level: {line[:200]!r}")
        records.append(record)
    return records


def planner_stubs(args, workdir):
    """planner_pb2, planner_pb2_grpc generated from --proto_dir with Debian's protoc."""
    out = os.path.join(workdir, "stubs")
    os.makedirs(out, exist_ok=True)
    run(["protoc", f"--proto_path={args.proto_dir}", f"--python_out={out}", f"--grpc_out={out}",
         "--plugin=protoc-gen-grpc=" + shutil.which("grpc_python_plugin"), "vts/v1/planner.proto"])
    sys.path.insert(0, out)
    from vts.v1 import planner_pb2, planner_pb2_grpc
    return planner_pb2, planner_pb2_grpc


def scenario_hostile(args, workdir):
    """Client strings that try to forge log lines or bloat replies and logs."""
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    server = Server(args, workdir)
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))
    forged = 'x"}\n{"rpc":"forged","level":"info","ts":"0"}\n{"a":"'
    for session_id in [forged, "s" * (1 << 20)]:
        try:
            stub.Observe(planner_pb2.ObserveRequest(session_id=session_id), timeout=10)
            fail("an unknown session was accepted")
        except grpc.RpcError as e:
            if e.code() not in (grpc.StatusCode.NOT_FOUND, grpc.StatusCode.INVALID_ARGUMENT):
                fail(f"unknown session id: expected NOT_FOUND or INVALID_ARGUMENT, got {e.code()}")
            if len(e.details()) > 300:
                fail(f"the error quotes {len(e.details())} characters of the client's id")
    log = server.stop()
    records = log_records(log)
    if any(r.get("rpc") == "forged" for r in records):
        fail("a session id forged a log line")
    observes = [r for r in records if r.get("rpc") == "Observe"]
    if len(observes) != 2:
        fail(f"expected two Observe log lines, got {len(observes)}")
    longest = max(len(line) for line in log.splitlines())
    if longest > 2000:
        fail(f"a log line of {longest} characters: the client's id reached the log whole")
    print("hostile ids: escaped, short replies and log lines; longest line", longest)


def make_certificates(workdir):
    """A throwaway CA, a server certificate for 127.0.0.1 and a client certificate, with the
    openssl CLI; returns their paths."""
    d = os.path.join(workdir, "pki")
    os.makedirs(d)
    p = {name: os.path.join(d, name) for name in
         ["ca.key", "ca.pem", "server.key", "server.csr", "server.pem", "client.key",
          "client.csr", "client.pem", "other_ca.key", "other_ca.pem", "server.ext"]}
    with open(p["server.ext"], "w") as f:
        f.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    for ca in ["ca", "other_ca"]:
        run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1",
             "-subj", f"/CN=vts test {ca}", "-keyout", p[ca + ".key"], "-out", p[ca + ".pem"]])
    for who, ext in [("server", ["-extfile", p["server.ext"]]), ("client", [])]:
        run(["openssl", "req", "-newkey", "rsa:2048", "-nodes", "-subj", f"/CN=vts {who}",
             "-keyout", p[who + ".key"], "-out", p[who + ".csr"]])
        run(["openssl", "x509", "-req", "-in", p[who + ".csr"], "-CA", p["ca.pem"],
             "-CAkey", p["ca.key"], "-CAcreateserial", "-days", "1", "-out", p[who + ".pem"],
             *ext])
    return p


def expect_refused(cmd, what):
    print("+", " ".join(cmd), flush=True)
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=60 * TIMEOUT_SCALE)
    print(done.stdout, flush=True)
    if done.returncode == 0:
        fail(f"{what} was served")


def scenario_tls(args, workdir):
    """TLS, then mTLS: a client that trusts the CA is served; a plaintext client, a client that
    trusts another CA and (mTLS) a client without a certificate are refused."""
    pki = make_certificates(workdir)
    trusting = ["--tls_ca_file", pki["ca.pem"]]
    with_cert = trusting + ["--tls_cert_file", pki["client.pem"], "--tls_key_file", pki["client.key"]]
    server_tls = ["--tls_cert_file", pki["server.pem"], "--tls_key_file", pki["server.key"]]
    health = lambda server, *flags: [args.health_bin, "--server", server.address, "--timeout_s",
                                     "5", *flags]

    server = Server(args, workdir, "--log_requests=false", *server_tls, client_flags=trusting)
    expect_refused(health(server), "a plaintext client of a TLS server")
    expect_refused(health(server, "--tls_ca_file", pki["other_ca.pem"]),
                   "a client that does not trust the server's CA")
    out = os.path.join(workdir, "tls_load.json")
    run([args.loadgen_bin, "--server", server.address, "--concurrency", "1", "--warmup_s", "0",
         "--measure_s", "0.5", "--json", out, *trusting])
    if json.load(open(out))["rpcs"]["ObserveAndPlan"]["ok"] < 1:
        fail("no successful ObserveAndPlan over TLS")
    server.stop()

    server = Server(args, workdir, "--log_requests=false", *server_tls, "--tls_client_ca_file",
                    pki["ca.pem"], client_flags=with_cert)
    expect_refused(health(server, *trusting), "an mTLS client without a certificate")
    expect_refused(health(server), "a plaintext client of an mTLS server")
    run(health(server, *with_cert))
    if "mTLS" not in server.stop():
        fail("the server log does not say it listens with mTLS")


def scenario_auth(args, workdir):
    """--auth_tokens_file: every RPC needs a valid bearer token, health does not; SIGHUP reloads.
    Each tenant has its own session cap (the file's third field, else --max_sessions_per_tenant),
    and the metrics count requests by tenant."""
    import grpc
    planner_pb2, planner_pb2_grpc = planner_stubs(args, workdir)
    tokens = os.path.join(workdir, "tokens")
    with open(tokens, "w") as f:
        f.write("# token tenant [max_sessions]\nalpha-token-0123456789 alpha\n"
                "gamma-token-0123456789 gamma 1\n")
    metrics_port = free_port()
    server = Server(args, workdir, "--auth_tokens_file", tokens, "--max_sessions_per_tenant", "2",
                    "--metrics_address", f"127.0.0.1:{metrics_port}")  # vts-health without a token
    stub = planner_pb2_grpc.PlannerServiceStub(grpc.insecure_channel(server.address))

    def call(rpc, request, token):
        metadata = [] if token is None else [("authorization", "Bearer " + token)]
        try:
            rpc(request, metadata=metadata, timeout=30)
            return "OK"
        except grpc.RpcError as e:
            return e.code().name

    def list_models(token):
        return call(stub.ListModels, planner_pb2.ListModelsRequest(), token)

    for token, expected in [(None, "UNAUTHENTICATED"), ("wrong-token-0123456789", "UNAUTHENTICATED"),
                            ("alpha-token-0123456789", "OK")]:
        if list_models(token) != expected:
            fail(f"token {token}: expected {expected}")
    try:
        stub.Observe(planner_pb2.ObserveRequest(session_id="s"), timeout=10)
        fail("Observe without a token was served")
    except grpc.RpcError as e:
        if e.code() != grpc.StatusCode.UNAUTHENTICATED:
            fail(f"Observe without a token: expected UNAUTHENTICATED, got {e.code()}")
    reset = planner_pb2.ResetRequest(model="floor/oracle", seed=1)
    codes = {tenant: [call(stub.Reset, reset, f"{tenant}-token-0123456789") for _ in range(3)]
             for tenant in ["gamma", "alpha"]}
    if codes != {"gamma": ["OK", "RESOURCE_EXHAUSTED", "RESOURCE_EXHAUSTED"],
                 "alpha": ["OK", "OK", "RESOURCE_EXHAUSTED"]}:
        fail(f"expected gamma's cap of 1 (its line) and alpha's of 2 (the flag), got {codes}")
    text = urllib.request.urlopen(f"http://127.0.0.1:{metrics_port}/metrics", timeout=10).read()
    for series in [b'vts_requests_total{code="OK",method="Reset",model="floor/oracle",tenant="alpha"} 2',
                   b'vts_requests_total{code="RESOURCE_EXHAUSTED",method="Reset",model="floor/oracle",'
                   b'tenant="gamma"} 2',
                   b'vts_requests_total{code="UNAUTHENTICATED",method="ListModels",model="",tenant=""} 2',
                   b'vts_sessions_rejected_total{tenant="gamma"} 2',
                   b'vts_sessions_active_by_model{model="floor/oracle"} 3', b"vts_sessions_active 3"]:
        if series not in text:
            fail(f"metrics lack {series.decode()}")
    with open(tokens, "w") as f:
        f.write("beta-token-0123456789 beta\n")
    server.proc.send_signal(signal.SIGHUP)
    give_up = time.monotonic() + 30
    while list_models("beta-token-0123456789") != "OK":
        if time.monotonic() > give_up or server.proc.poll() is not None:
            fail("the rewritten token file was not taken on SIGHUP")
        time.sleep(0.1)
    if list_models("alpha-token-0123456789") != "UNAUTHENTICATED":
        fail("a token removed from the file still works after SIGHUP")
    records = log_records(server.stop())
    if not any(r.get("rpc") == "ListModels" and r.get("tenant") == "beta" for r in records):
        fail("request log lines lack the tenant")
    # A per-tenant cap without tenants is refused at start-up.
    rc, out = run_rc([args.server_bin, "--listen", "127.0.0.1:0", "--models", args.models,
                      "--max_sessions_per_tenant", "2"], timeout=60)
    if rc == 0 or "needs --auth_tokens_file" not in out:
        fail(f"--max_sessions_per_tenant without --auth_tokens_file: expected a refusal, got {rc}")


def scenario_redis_password(args, workdir):
    """A Redis with requirepass: vts-server given the URL with the password by
    --session_store_file (or on the command line) serves, and its log names the store with the
    password as ***; a wrong password keeps it NOT_SERVING with a log line that says the
    credentials were refused; a malformed URL in the file, or both flags, stop it at start-up with
    an error that does not quote the password. The password appears in no log line."""
    password = "harness-password-9e1f7c"
    port = free_port()
    redis_log = open(os.path.join(workdir, "redis.log"), "w")
    redis = subprocess.Popen(["redis-server", "--port", str(port), "--bind", "127.0.0.1", "--dir",
                              workdir, "--save", "", "--appendonly", "no", "--requirepass",
                              password], stdout=redis_log, stderr=subprocess.STDOUT)
    atexit.register(lambda: redis.poll() is None and (redis.kill(), redis.wait()))
    cli = ["redis-cli", "-p", str(port)]
    env = dict(os.environ, REDISCLI_AUTH=password)
    give_up = time.monotonic() + 20 * TIMEOUT_SCALE
    while subprocess.run(cli + ["PING"], env=env, capture_output=True, text=True).stdout.strip() \
            != "PONG":
        if redis.poll() is not None or time.monotonic() > give_up:
            fail("redis-server did not answer PING")
        time.sleep(0.05)

    def store_file(url):
        path = os.path.join(workdir, f"store.{time.monotonic_ns()}")
        with open(path, "w") as f:
            f.write(url + "\n")
        return path

    def check_log(text, what):
        if password in text or "wrong-password" in text:
            fail(f"{what}: the server log holds the password")
        return log_records(text)

    url = f"redis://:{password}@127.0.0.1:{port}"
    for flags in (["--session_store_file", store_file(url)], ["--session_store", url]):
        server = Server(args, workdir, *flags)  # waits for SERVING: the store answered PING
        run([args.health_bin, "--server", server.address, "--timeout_s", "5"])
        records = check_log(server.stop(), flags[0])
        shown = f"redis://:***@127.0.0.1:{port}/0"
        if not any(r.get("event") == "sessions" and r.get("detail") == shown for r in records):
            fail(f"{flags[0]}: no 'sessions' log line naming the store as {shown}")

    # A wrong password: listening, but NOT_SERVING, and the log says why.
    port_file = os.path.join(workdir, "port.wrong")
    log_path = port_file + ".log"
    with open(log_path, "w") as log:
        proc = subprocess.Popen([args.server_bin, "--listen", "127.0.0.1:0", "--port_file",
                                 port_file, "--models", args.models, "--session_store_file",
                                 store_file(f"redis://:wrong-password@127.0.0.1:{port}")],
                                stdout=log, stderr=subprocess.STDOUT)
    atexit.register(lambda: proc.poll() is None and (proc.kill(), proc.wait()))
    give_up = time.monotonic() + 30 * TIMEOUT_SCALE
    while not os.path.exists(port_file):
        if proc.poll() is not None or time.monotonic() > give_up:
            fail("vts-server with a wrong Redis password did not start listening")
        time.sleep(0.05)
    address = "127.0.0.1:" + open(port_file).read().strip()
    expect_refused([args.health_bin, "--server", address, "--wait_s", "3", "--timeout_s", "2"],
                   "health of a replica whose Redis password is wrong")
    proc.send_signal(signal.SIGTERM)
    if proc.wait(timeout=30 * TIMEOUT_SCALE) != 0:
        fail("vts-server with a wrong Redis password did not drain and exit 0")
    records = check_log(open(log_path).read(), "a wrong password")
    refused = [r for r in records if r.get("event") == "store_unavailable"]
    if not refused or "refused the credentials" not in refused[0].get("detail", ""):
        fail(f"no store_unavailable line saying the credentials were refused: {refused}")
    print("wrong password:", refused[0]["detail"])

    # Refused at start-up, without quoting the password.
    for flags, says in [
            (["--session_store_file", store_file(f"redis://:{password}@127.0.0.1:99999")],
             "bad port"),
            (["--session_store_file", store_file(f"redis://{password}@127.0.0.1:{port}")],
             "credentials must be"),
            (["--session_store_file", os.path.join(workdir, "missing")], "cannot read"),
            (["--session_store_file", store_file(f"{url}\n{url}")], "must hold one line"),
            (["--session_store_file", store_file(url), "--session_store", url], "give one")]:
        rc, out = run_rc([args.server_bin, "--listen", "127.0.0.1:0", "--models", args.models,
                          *flags], timeout=60)
        if rc == 0 or says not in out:
            fail(f"{flags}: expected a refusal saying '{says}', got {rc}")
        if password in out:
            fail(f"{flags}: the refusal quotes the password")
    keys = subprocess.run(cli + ["DBSIZE"], env=env, capture_output=True, text=True).stdout
    print("redis keys after the runs:", keys.strip())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("scenario", choices=["drain", "client", "loadgen", "python", "node",
                                             "metrics_port", "hostile", "config", "tls", "auth",
                                             "bad_mount", "hot_reload", "redis_password",
                                             "bad_manifest", "world"])
    for flag in ["server_bin", "health_bin", "models", "workdir", "client_bin", "eval_bin",
                 "loadgen_bin", "world_bin", "python_package", "proto_dir", "node_package",
                 "npm_cache", "world_golden_bin", "world_files", "train_bin", "world_dir"]:
        parser.add_argument("--" + flag, default="")
    args = parser.parse_args()
    run_scenario(args, globals()["scenario_" + args.scenario])


if __name__ == "__main__":
    main()
