"""The client's TLS and token options against an in-process gRPC server that checks them (a
stand-in for vts-server's own TLS and token flags): certificates made with openssl."""
import os
import subprocess
import tempfile
import unittest
from concurrent import futures

import grpc
from vts.v1 import planner_pb2, planner_pb2_grpc

from vts_client import PlannerClient, RetryPolicy, TlsOptions


def read(path):
    with open(path, "rb") as f:
        return f.read()


def make_certificate(directory, name):
    cert, key = os.path.join(directory, name + ".pem"), os.path.join(directory, name + ".key")
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2",
                    "-subj", f"/CN={name}", "-addext", f"subjectAltName=DNS:{name}",
                    "-keyout", key, "-out", cert], check=True, capture_output=True)
    return cert, key


class RecordingPlanner(planner_pb2_grpc.PlannerServiceServicer):
    def __init__(self):
        self.metadata = []

    def ListModels(self, request, context):
        self.metadata.append(dict(context.invocation_metadata()))
        return planner_pb2.ListModelsResponse(models=[planner_pb2.ModelInfo(name="floor/oracle")])


class Security(unittest.TestCase):
    def serve(self, credentials=None):
        self.planner = RecordingPlanner()
        server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
        planner_pb2_grpc.add_PlannerServiceServicer_to_server(self.planner, server)
        port = (server.add_secure_port("127.0.0.1:0", credentials) if credentials
                else server.add_insecure_port("127.0.0.1:0"))
        server.start()
        self.addCleanup(server.stop, None)
        return f"127.0.0.1:{port}"

    def client(self, address, **kwargs):
        client = PlannerClient(address, retry=RetryPolicy(max_attempts=1), **kwargs)
        self.addCleanup(client.close)
        return client

    def test_token_is_sent_as_bearer_metadata(self):
        address = self.serve()
        self.client(address, token="s3cret").list_models()
        self.client(address).list_models()
        self.assertEqual(self.planner.metadata[0].get("authorization"), "Bearer s3cret")
        self.assertNotIn("authorization", self.planner.metadata[1])

    def test_tls_with_a_private_ca_and_mutual_tls(self):
        directory = tempfile.mkdtemp(prefix="vts-tls-")
        server_cert, server_key = make_certificate(directory, "vts-server")
        client_cert, client_key = make_certificate(directory, "vts-client")
        address = self.serve(grpc.ssl_server_credentials(
            [(read(server_key), read(server_cert))], root_certificates=read(client_cert),
            require_client_auth=True))
        tls = TlsOptions(ca_file=server_cert, cert_file=client_cert, key_file=client_key,
                         server_name="vts-server")
        names = [m.name for m in self.client(address, tls=tls, token="t").list_models()]
        self.assertEqual(names, ["floor/oracle"])
        self.assertEqual(self.planner.metadata[0].get("authorization"), "Bearer t")
        without_client_cert = TlsOptions(ca_file=server_cert, server_name="vts-server")
        for refused in [dict(), dict(tls=without_client_cert)]:
            with self.assertRaises(grpc.RpcError) as raised:
                self.client(address, deadline_s=10, **refused).list_models()
            self.assertEqual(raised.exception.code(), grpc.StatusCode.UNAVAILABLE)

    def test_a_certificate_without_its_key_is_refused(self):
        with self.assertRaises(ValueError):
            PlannerClient("127.0.0.1:1", tls=TlsOptions(cert_file="c.pem"))


if __name__ == "__main__":
    unittest.main()
