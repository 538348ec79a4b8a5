#!/usr/bin/env python3
"""scripts/proto_compat.py can fail: on a temporary copy of the proto, with a reference set dumped
from that unchanged copy, each incompatible edit below must be refused (exit 1, naming the break),
and each compatible one accepted as compatible but stale (exit 2) until the reference is dumped
again (exit 0). Every edit must match the proto exactly once, so a proto that has moved on fails
here instead of silently testing nothing. A protoc error (exit 3) never counts as a refusal."""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

OK, INCOMPATIBLE, STALE = 0, 1, 2

# (name, [(old text, new text), ...], expected exit, a phrase the report must contain)
MUTATIONS = [
    ("remove a field", [("  int32 visits = 3;\n", "")],
     INCOMPATIBLE, "RootAction: field visits = 3 removed"),
    ("renumber a field", [("int32 visits = 3;", "int32 visits = 4;")],
     INCOMPATIBLE, "RootAction: field visits = 3 renumbered to 4"),
    ("change a scalar type", [("int32 visits = 3;", "int64 visits = 3;")],
     INCOMPATIBLE, "visits = 3 changed type: int32 -> int64"),
    ("change a message type", [("  Region goal = 2;", "  FloatVector goal = 2;")],
     INCOMPATIBLE, "changed type: message .vts.v1.Region -> message .vts.v1.FloatVector"),
    ("repeated to singular", [("repeated float weights = 5;", "float weights = 5;")],
     INCOMPATIBLE, "weights = 5 changed label: repeated -> singular"),
    ("drop explicit presence", [("optional int32 queries = 1;", "int32 queries = 1;")],
     INCOMPATIBLE, "queries = 1 changed label: optional (explicit presence) -> singular"),
    ("move a field into a oneof", [("  bool reobserve = 4;  // a further",
                                    "  oneof mode { bool reobserve = 4; }  // a further")],
     INCOMPATIBLE, "reobserve = 4 moved: no oneof -> oneof mode"),
    ("rename a field", [("int32 visits = 3;", "int32 visit_count = 3;")],
     INCOMPATIBLE, "visits = 3 renamed to visit_count"),
    ("remove a message", [("message RootAction {", "message RootMove {"),
                          ("repeated RootAction root_actions", "repeated RootMove root_actions")],
     INCOMPATIBLE, "message vts.v1.RootAction removed"),
    ("remove an enum value", [("    JPEG = 2;\n", "")],
     INCOMPATIBLE, "Image.Encoding: value JPEG = 2 removed"),
    ("renumber an enum value", [("JPEG = 2;", "JPEG = 3;")],
     INCOMPATIBLE, "value JPEG = 2 renumbered to 3"),
    ("remove a method", [("  rpc ListModels(ListModelsRequest) returns (ListModelsResponse);\n", "")],
     INCOMPATIBLE, "rpc vts.v1.PlannerService.ListModels removed"),
    ("change a request type", [("rpc GetBelief(GetBeliefRequest)", "rpc GetBelief(CloseSessionRequest)")],
     INCOMPATIBLE, "GetBelief changed its request type: .vts.v1.GetBeliefRequest -> .vts.v1.CloseSessionRequest"),
    # Both messages are empty: the same bytes on the wire, still another type.
    ("change a response type", [("returns (CloseSessionResponse);", "returns (ListModelsRequest);")],
     INCOMPATIBLE, "CloseSession changed its response type"),
    ("stream a response", [("returns (PlanResponse);", "returns (stream PlanResponse);")],
     INCOMPATIBLE, "Plan: the response is now a stream"),
    ("unreserve a number", [("reserved 10, 12;", "reserved 10;")],
     INCOMPATIBLE, "PlannerSettings: reserved number 12 no longer reserved"),
    ("reuse a reserved number", [("reserved 10, 12;", "reserved 10;\n  optional int32 spare = 12;")],
     INCOMPATIBLE, "reserved number 12 reused by field spare"),
    ("rename the package", [("package vts.v1;", "package vts.v1beta;")],
     INCOMPATIBLE, "package vts.v1 renamed to vts.v1beta"),
    # Compatible: the check passes, the reference is stale until dumped again.
    ("add a field", [("  int32 visits = 3;\n", "  int32 visits = 3;\n  double value_std = 4;\n")],
     STALE, "the committed set is stale"),
    ("add a message and a method",
     [("message ListModelsResponse {", "message PingRequest {}\nmessage ListModelsResponse {"),
      ("  rpc ListModels(", "  rpc Ping(PingRequest) returns (CloseSessionResponse);\n  rpc ListModels(")],
     STALE, "the committed set is stale"),
    ("add an enum value", [("    JPEG = 2;\n", "    JPEG = 2;\n    WEBP = 3;\n")],
     STALE, "the committed set is stale"),
    ("remove a field, reserving its number", [("  int32 visits = 3;\n", "  reserved 3;\n  reserved \"visits\";\n")],
     STALE, "the committed set is stale"),
    ("remove an enum value, reserving its number", [("    JPEG = 2;\n", "    reserved 2;\n")],
     STALE, "the committed set is stale"),
    ("edit only comments", [("// Floor Positioning's observation:", "// Floor's observation:")],
     OK, "which is current"),
    # A new major version owes nothing to vts.v1, even with a field gone.
    ("a new major version", [("package vts.v1;", "package vts.v2;"), ("  int32 visits = 3;\n", "")],
     STALE, "a new major version"),
]


def run(checker, protoc, root, proto, *args):
    r = subprocess.run([sys.executable, checker, args[0], "--protoc", protoc, "--proto_path", root,
                        "--proto", proto, *args[1:]], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--checker", required=True, help="scripts/proto_compat.py")
    parser.add_argument("--proto_root", required=True, help="the repository's proto/ folder")
    parser.add_argument("--proto", default="vts/v1/planner.proto")
    parser.add_argument("--protoc", default="protoc")
    args = parser.parse_args()
    with open(os.path.join(args.proto_root, args.proto), encoding="utf-8") as f:
        pristine = f.read()
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        root = os.path.join(tmp, "proto")
        path = os.path.join(root, args.proto)
        baseline = os.path.join(tmp, "reference.txtpb")
        shutil.copytree(args.proto_root, root)
        code, out = run(args.checker, args.protoc, root, args.proto, "dump", "--out", baseline)
        if code != OK:
            print(f"cannot dump the reference:\n{out}", file=sys.stderr)
            return 1
        code, out = run(args.checker, args.protoc, root, args.proto, "check", "--baseline", baseline)
        if code != OK:
            failures.append(f"unchanged proto: exit {code}, expected 0\n{out}")
        for name, edits, expected, phrase in MUTATIONS:
            known = len(failures)
            text = pristine
            for old, new in edits:
                if text.count(old) != 1:
                    failures.append(f"{name}: {old!r} occurs {text.count(old)} times in the proto, not once")
                    break
                text = text.replace(old, new)
            else:
                with open(path, "w", encoding="utf-8") as f:
                    f.write(text)
                code, out = run(args.checker, args.protoc, root, args.proto, "check", "--baseline", baseline)
                if code != expected or phrase not in out:
                    failures.append(f"{name}: exit {code} (expected {expected}), "
                                    f"looking for {phrase!r} in:\n{out}")
                elif expected == STALE:
                    # Dumped again, the compatible change is the reference and the check passes.
                    again = os.path.join(tmp, "again.txtpb")
                    run(args.checker, args.protoc, root, args.proto, "dump", "--out", again)
                    code, out = run(args.checker, args.protoc, root, args.proto, "check", "--baseline", again)
                    if code != OK:
                        failures.append(f"{name}: after dumping again, exit {code}, expected 0\n{out}")
            if len(failures) == known:
                print(f"ok   {name}: exit {expected}" + (f" ({phrase})" if expected == INCOMPATIBLE else ""))
            with open(path, "w", encoding="utf-8") as f:
                f.write(pristine)
    for failure in failures:
        print(f"FAIL {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
