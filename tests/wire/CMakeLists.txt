# Tests of wire/: proto <-> core conversion, the status table, client text, image headers, and
# the compatibility of the public protocol.
vts_add_test(proto_convert_test LIBS vts_wire)
vts_add_test(status_convert_test LIBS vts_wire)
vts_add_test(image_header_test LIBS vts_wire)
vts_add_test(client_text_test LIBS vts_wire)

# The public protocol only grows compatibly: proto/vts/v1/planner.proto, compiled now, against the
# committed descriptor set (scripts/update_proto_descriptor.sh rewrites it); fails on a break and
# on a stale set. The self-test proves the checker refuses each kind of break on a temporary copy.
find_program(VTS_PROTOC protoc REQUIRED)
set(vts_proto_compat /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/proto_compat.py)
add_test(NAME wire_proto_compat
         COMMAND ${vts_proto_compat} check --protoc ${VTS_PROTOC} --proto_path ${PROJECT_SOURCE_DIR}/proto
                 --proto vts/v1/planner.proto
                 --baseline ${PROJECT_SOURCE_DIR}/proto/vts/v1/planner.descriptor.txtpb)
add_test(NAME wire_proto_compat_selftest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/proto_compat_selftest.py
                 --checker ${PROJECT_SOURCE_DIR}/scripts/proto_compat.py --protoc ${VTS_PROTOC}
                 --proto_root ${PROJECT_SOURCE_DIR}/proto)
