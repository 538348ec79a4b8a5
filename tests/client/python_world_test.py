#!/usr/bin/python3
"""ctest client_python_world_golden: the Python package's World tests (test_world_golden.py,
test_world.py) against the C++ World domain, run with Debian's Python straight from the source
tree (no venv, no server): the gRPC stubs the package imports are generated into --workdir with
Debian's protoc, and world_golden (--golden_bin) writes the C++ answers. Then
examples/own_world.py plays random episodes in two world files of --worlds (no server).

  python_world_test.py --golden_bin B --worlds tests/client/worlds --python_package client/python
                       --proto_dir proto --workdir build/tests/python_world
"""
import argparse
import os
import shutil
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for flag in ("golden_bin", "worlds", "python_package", "proto_dir", "workdir"):
        parser.add_argument("--" + flag, required=True)
    args = parser.parse_args()
    for flag in ("golden_bin", "worlds", "python_package", "proto_dir", "workdir"):
        setattr(args, flag, os.path.abspath(getattr(args, flag)))
    stubs = os.path.join(args.workdir, "stubs")
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(stubs)
    plugin = shutil.which("grpc_python_plugin")
    if shutil.which("protoc") is None or plugin is None:
        print("protoc and grpc_python_plugin are needed (scripts/install_deps.sh installs them)")
        return 1
    subprocess.run(["protoc", f"--proto_path={args.proto_dir}", f"--python_out={stubs}",
                    f"--grpc_out={stubs}", f"--plugin=protoc-gen-grpc={plugin}",
                    "vts/v1/planner.proto"], check=True)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([stubs, args.python_package]),
               PYTHONDONTWRITEBYTECODE="1", VTS_WORLD_GOLDEN_BIN=args.golden_bin,
               VTS_WORLD_FILES=args.worlds, TMPDIR=args.workdir)
    rc = subprocess.run(["/usr/bin/python3", "-m", "unittest", "-v", "tests.test_world_golden",
                         "tests.test_world"], cwd=args.python_package, env=env).returncode
    if rc != 0:
        return rc
    # examples/own_world.py without a server (random actions): the world file path end to end.
    example = os.path.join(args.python_package, "examples", "own_world.py")
    for world in ("edges.json", "painted_edges.json"):
        out = subprocess.run(["/usr/bin/python3", example, "--world",
                              os.path.join(args.worlds, world), "--random", "--episodes", "3"],
                             env=env, stdout=subprocess.PIPE, text=True, check=True).stdout
        print(out, end="")
        if out.count("episode ") != 3:
            print(f"own_world.py on {world} did not report 3 episodes")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
