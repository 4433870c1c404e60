hfdib_add_test(NAME engine_parameters LABEL unit SOURCES test_parameters.cc LIBS hfdib_engine)
hfdib_add_test(NAME engine_topology LABEL unit SOURCES test_topology.cc LIBS hfdib_engine)
hfdib_add_test(NAME engine_steady_statistics LABEL unit SOURCES test_steady_statistics.cc
  LIBS hfdib_engine)
hfdib_add_test(NAME engine_amr_hierarchy LABEL unit SOURCES test_amr_hierarchy.cc LIBS hfdib_engine)
