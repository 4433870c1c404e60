# hfdib_geometry: level-set shapes, meshes, CT import, mass properties (issue 3).
add_library(hfdib_geometry INTERFACE)
target_link_libraries(hfdib_geometry INTERFACE hfdib_engine)
