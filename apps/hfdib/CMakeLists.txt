add_executable(hfdib main.cc Ct2Vdb.cc SynthWall.cc)
target_link_libraries(hfdib PRIVATE hfdib_run hfdib_geometry CLI11::CLI11)
target_include_directories(hfdib PRIVATE ${PROJECT_SOURCE_DIR})
