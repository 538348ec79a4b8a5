# 3D Light-Dark: the domain, its hallway renderer, the top-down picture and the image-folder
# exporter/loader. Included (optionally) from core/CMakeLists.txt.
target_sources(vts_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/domain/detour_field.cc
  ${CMAKE_CURRENT_LIST_DIR}/domain/hallway_renderer.cc
  ${CMAKE_CURRENT_LIST_DIR}/domain/image_dataset.cc
  ${CMAKE_CURRENT_LIST_DIR}/domain/light_dark.cc
)
# The top-down picture belongs with the other pictures (map_picture.h's layers and palette).
target_sources(vts_eval PRIVATE ${CMAKE_CURRENT_LIST_DIR}/domain/light_dark_render.cc)
target_link_libraries(vts_core PUBLIC opencv_core opencv_imgproc opencv_imgcodecs PRIVATE absl::str_format)
target_include_directories(vts_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
