# Tests of geometry/ (issue 3). unit: API and kernels; validation: accuracy against closed forms.
find_package(TIFF REQUIRED)  # imported targets are directory-scoped; geometry/ finds it too
hfdib_add_test(NAME geometry_mass_properties LABEL validation TIMEOUT 120
  SOURCES test_mass_properties.cc LIBS hfdib_geometry)
hfdib_add_test(NAME geometry_shapes LABEL unit TIMEOUT 60
  SOURCES test_shapes.cc LIBS hfdib_geometry)
hfdib_add_test(NAME geometry_contact LABEL validation TIMEOUT 120
  SOURCES test_contact.cc LIBS hfdib_geometry TBB::tbb)
hfdib_add_test(NAME geometry_mesh LABEL unit TIMEOUT 120 FILTER "GeometryMeshUnit.*"
  SOURCES test_mesh.cc LIBS hfdib_geometry)
hfdib_add_test(NAME geometry_mesh LABEL validation TIMEOUT 120 FILTER "GeometryMeshValidation.*"
  SOURCES test_mesh.cc LIBS hfdib_geometry)
hfdib_add_test(NAME geometry_ct_import LABEL unit TIMEOUT 120 FILTER "GeometryCtUnit.*"
  SOURCES test_ct_import.cc LIBS hfdib_geometry TIFF::TIFF OpenVDB::openvdb)
hfdib_add_test(NAME geometry_ct_import LABEL validation TIMEOUT 120 FILTER "GeometryCtValidation.*"
  SOURCES test_ct_import.cc LIBS hfdib_geometry TIFF::TIFF)
hfdib_add_test(NAME geometry_synthetic_wall LABEL validation TIMEOUT 300
  SOURCES test_synthetic_wall.cc LIBS hfdib_geometry)
