add_executable(hfdib main.cc)
target_link_libraries(hfdib PRIVATE hfdib_solvers CLI11::CLI11)
