"""Turns a server address list and security options into a gRPC channel.

`host:port` connects to one server; `host:port,host:port,...` spreads calls over all of them with
client-side round_robin (gRPC's `ipv4:` target, so names are resolved to IPv4 addresses here),
and each connection watches its replica's gRPC health, so a replica that reports NOT_SERVING
(draining, or its session store away) gets no calls until it serves again.
"""
import dataclasses
import json
import socket
from typing import List, Optional, Tuple

import grpc


@dataclasses.dataclass
class TlsOptions:
    """Server authentication with `ca_file` (PEM); add `cert_file` + `key_file` for mutual TLS.
    `server_name` overrides the name checked against the server's certificate."""
    ca_file: Optional[str] = None
    cert_file: Optional[str] = None
    key_file: Optional[str] = None
    server_name: Optional[str] = None


BALANCED_SERVICE_CONFIG = json.dumps({"loadBalancingConfig": [{"round_robin": {}}],
                                      "healthCheckConfig": {"serviceName": ""}})


def _split(address: str) -> Tuple[str, int]:
    host, sep, port = address.strip().rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"server address {address[:64]!r} is not host:port")
    return host.strip("[]"), int(port)


def grpc_target(servers: str) -> Tuple[str, List[Tuple[str, str]]]:
    """The gRPC target and channel options for `servers` ("host:port" or a comma-separated list)."""
    addresses = [a for a in servers.split(",") if a.strip()]
    if not addresses:
        raise ValueError("no server address given")
    if len(addresses) == 1:
        host, port = _split(addresses[0])
        return f"{host}:{port}", []
    resolved = []
    for address in addresses:
        host, port = _split(address)
        try:
            ip = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_STREAM)[0][4][0]
        except socket.gaierror as e:
            raise ValueError(f"cannot resolve server {host[:64]!r} to IPv4: {e}") from None
        resolved.append(f"{ip}:{port}")
    return "ipv4:" + ",".join(resolved), [("grpc.service_config", BALANCED_SERVICE_CONFIG)]


def _read(path: Optional[str]) -> Optional[bytes]:
    if path is None:
        return None
    with open(path, "rb") as f:
        return f.read()


def make_channel(servers: str, tls: Optional[TlsOptions] = None,
                 options: Tuple[Tuple[str, object], ...] = ()) -> grpc.Channel:
    target, channel_options = grpc_target(servers)
    channel_options = channel_options + list(options)
    if tls is None:
        return grpc.insecure_channel(target, options=channel_options)
    if (tls.cert_file is None) != (tls.key_file is None):
        raise ValueError("mutual TLS needs both a client certificate and its key")
    credentials = grpc.ssl_channel_credentials(root_certificates=_read(tls.ca_file),
                                               private_key=_read(tls.key_file),
                                               certificate_chain=_read(tls.cert_file))
    if tls.server_name:
        channel_options.append(("grpc.ssl_target_name_override", tls.server_name))
    return grpc.secure_channel(target, credentials, options=channel_options)
