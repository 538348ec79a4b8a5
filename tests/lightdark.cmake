# 3D Light-Dark tests: the domain, the hallway renderer and sensor noise, the top-down picture,
# the image-folder loader.
vts_add_test(core/domain/light_dark_test)
vts_add_test(core/domain/detour_field_test)
vts_add_test(core/domain/hallway_renderer_test)
vts_add_test(core/domain/light_dark_render_test LIBS vts_eval)
vts_add_test(core/domain/image_dataset_test)
