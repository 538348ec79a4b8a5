"""Python client of the vts planning service: PlannerClient/Session, observation builders for
Floor Positioning (4-value vectors) and 3D Light-Dark (camera frames, raw or PNG), a Floor
Positioning world simulated exactly as the C++ one, and World: any vts.world/v1 world file,
simulated in numpy with the C++ World domain's rules."""
from vts_client.channel import TlsOptions, grpc_target
from vts_client.client import PlannerClient, RetryPolicy, Session
from vts_client.floor import FloorWorld
from vts_client.observations import floor_observation, image_observation, vector_observation
from vts_client.png import decode_png, encode_png
from vts_client.world import World, WorldError, load_world_file, parse_world
from vts_client.world_process import WorldProcess

__all__ = ["PlannerClient", "RetryPolicy", "Session", "TlsOptions", "grpc_target", "FloorWorld",
           "floor_observation", "image_observation", "vector_observation", "encode_png",
           "decode_png", "World", "WorldError", "load_world_file", "parse_world", "WorldProcess"]
