#!/usr/bin/env bash
# Rewrites the committed descriptor set of the public protocol, proto/vts/v1/planner.descriptor.txtpb,
# from proto/vts/v1/planner.proto. Run it after adding fields, messages or methods and commit its
# output with the proto: ctest's wire_proto_compat fails until then. It refuses a wire-incompatible
# change (CONTRIBUTING.md, "The protocol"); FORCE=1 skips that check, for a deliberate new reference.
# Needs protoc and Debian's python3-protobuf (scripts/install_deps.sh), no build.
set -euo pipefail
cd "$(dirname "$0")/.."
proto=vts/v1/planner.proto
committed=proto/vts/v1/planner.descriptor.txtpb
check=(/usr/bin/python3 scripts/proto_compat.py check --proto_path proto --proto "$proto" --baseline "$committed")
if [[ "${FORCE:-0}" != 1 && -f "$committed" ]]; then
  rc=0
  out=$("${check[@]}" 2>&1) || rc=$?
  if [[ $rc == 1 || $rc == 3 ]]; then
    echo "$out" >&2
    echo "$committed left as it is" >&2
    exit 1
  fi
fi
/usr/bin/python3 scripts/proto_compat.py dump --proto_path proto --proto "$proto" --out "$committed"
