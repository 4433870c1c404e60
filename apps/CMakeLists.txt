add_subdirectory(hfdib)
