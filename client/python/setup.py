"""Generates the gRPC stubs of proto/vts/v1/planner.proto into the package while it is built.

Why at build time and not shipped: the generated code must match the protobuf runtime it is
imported with, and the proto keeps gaining fields. Debian's protoc (protobuf-compiler) and its
python3-protobuf runtime come from one source package, so stubs generated here always match the
runtime they run on and never go stale against the proto. Set VTS_PROTO_DIR when building from a
copy of client/python outside the repository.
"""
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO = "vts/v1/planner.proto"


def find_tool(name, package):
    path = shutil.which(name)
    if path is None:
        raise SystemExit(f"vts-client build: {name} not found on PATH; install Debian's {package} "
                         "(scripts/install_deps.sh does)")
    return path


class BuildWithStubs(build_py):
    def run(self):
        super().run()
        proto_dir = os.environ.get("VTS_PROTO_DIR", os.path.join(HERE, "..", "..", "proto"))
        if not os.path.isfile(os.path.join(proto_dir, PROTO)):
            raise SystemExit(f"vts-client build: {PROTO} not found under {proto_dir}; build from "
                             "the repository's client/python or set VTS_PROTO_DIR")
        protoc = find_tool("protoc", "protobuf-compiler")
        plugin = find_tool("grpc_python_plugin", "protobuf-compiler-grpc")
        subprocess.run([protoc, f"--proto_path={proto_dir}", f"--python_out={self.build_lib}",
                        f"--grpc_out={self.build_lib}", f"--plugin=protoc-gen-grpc={plugin}",
                        PROTO], check=True)
        for package in ["vts", "vts/v1"]:
            open(os.path.join(self.build_lib, package, "__init__.py"), "a").close()


setup(cmdclass={"build_py": BuildWithStubs})
