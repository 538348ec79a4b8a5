# Tests of wire/: proto <-> core conversion, the status table, client text, image headers.
vts_add_test(proto_convert_test LIBS vts_wire)
vts_add_test(status_convert_test LIBS vts_wire)
vts_add_test(image_header_test LIBS vts_wire)
vts_add_test(client_text_test LIBS vts_wire)
