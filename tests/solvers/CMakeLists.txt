hfdib_add_test(NAME fluid_poisson LABEL unit SOURCES fluid/test_poisson.cc LIBS hfdib_run)
hfdib_add_test(NAME fluid_operators LABEL unit SOURCES fluid/test_operators.cc LIBS hfdib_run)
hfdib_add_test(NAME fluid_checkpoint LABEL unit SOURCES fluid/test_checkpoint.cc LIBS hfdib_run)
hfdib_add_test(NAME fluid_case LABEL unit SOURCES fluid/test_fluid_case.cc LIBS hfdib_run)
hfdib_add_test(NAME dem_impacts LABEL validation TIMEOUT 300 SOURCES dem/test_dem_impacts.cc
  LIBS hfdib_dem)
hfdib_add_test(NAME dem_dynamics LABEL validation TIMEOUT 300 SOURCES dem/test_dem_dynamics.cc
  LIBS hfdib_dem)
hfdib_add_test(NAME dem_friction LABEL validation TIMEOUT 300 SOURCES dem/test_dem_friction.cc
  LIBS hfdib_dem)
hfdib_add_test(NAME dem_shapes LABEL validation TIMEOUT 300 SOURCES dem/test_dem_shapes.cc
  LIBS hfdib_dem)
hfdib_add_test(NAME dem_pour LABEL validation TIMEOUT 300 FILTER "DemPour.Small"
  SOURCES dem/test_dem_pour.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_pour LABEL long TIMEOUT 36000 FILTER "DemPour.Spheres:DemPour.Ellipsoids"
  SOURCES dem/test_dem_pour.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_broad_phase LABEL unit SOURCES dem/test_dem_broad_phase.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_contact_lens LABEL validation TIMEOUT 120
  SOURCES dem/test_dem_contact_lens.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_lubrication LABEL validation TIMEOUT 120
  SOURCES dem/test_dem_lubrication.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_gap_resistance LABEL unit SOURCES dem/test_dem_gap_resistance.cc
  LIBS hfdib_dem)
hfdib_add_test(NAME dem_walls LABEL validation TIMEOUT 120 SOURCES dem/test_dem_walls.cc
  LIBS hfdib_dem)
# Colloidal forces (issue 7, docs/COLLOIDS.md).
hfdib_add_test(NAME dem_colloid_laws LABEL validation TIMEOUT 60 SOURCES dem/test_dem_colloid_laws.cc
  LIBS hfdib_dem)
hfdib_add_test(NAME dem_colloid_shapes LABEL validation TIMEOUT 120
  SOURCES dem/test_dem_colloid_shapes.cc LIBS hfdib_dem)
# At a filter wall: sphere-plate and sphere-surface colloidal forces, adhesion pull-off, bodies
# removed mid-run (docs/WASHCOAT.md).
hfdib_add_test(NAME dem_wall_forces LABEL validation TIMEOUT 300
  SOURCES dem/test_dem_wall_forces.cc LIBS hfdib_dem)
hfdib_add_test(NAME washcoat_slurry LABEL unit SOURCES washcoat/test_slurry.cc LIBS hfdib_washcoat)
hfdib_add_test(NAME coupling_renumber LABEL unit TIMEOUT 120 SOURCES coupling/test_renumber.cc
  LIBS hfdib_run)
hfdib_add_test(NAME washcoat_pack_permeability LABEL validation TIMEOUT 900
  FILTER "PackPermeability.CarmanKozeny" SOURCES washcoat/test_pack_permeability.cc
  LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME washcoat_pack_permeability LABEL long TIMEOUT 7200
  FILTER "PackPermeability.Fine" SOURCES washcoat/test_pack_permeability.cc
  LIBS hfdib_run hfdib_geometry)
# HFDIB coupling (issue 5, docs/METHOD.md "Immersed bodies").
hfdib_add_test(NAME coupling_indicator LABEL unit SOURCES coupling/test_indicator.cc
  LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME dem_colloid_system LABEL unit TIMEOUT 120
  SOURCES dem/test_dem_colloid_system.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_colloid_aggregation LABEL validation TIMEOUT 300
  FILTER "ColloidAggregation.Short" SOURCES dem/test_dem_colloid_aggregation.cc LIBS hfdib_dem)
hfdib_add_test(NAME dem_colloid_aggregation LABEL long TIMEOUT 36000
  FILTER "ColloidAggregation.Long" SOURCES dem/test_dem_colloid_aggregation.cc LIBS hfdib_dem)
hfdib_add_test(NAME coupling_periodic_array LABEL validation TIMEOUT 900
  FILTER "PeriodicArray.Coarse:PeriodicArray.GalileanInvariance:PeriodicArray.TwoNearlyTouchingSpheres:PeriodicArray.Dense*"
  SOURCES coupling/test_periodic_array.cc LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_periodic_array LABEL long TIMEOUT 7200
  FILTER "PeriodicArray.Medium:PeriodicArray.Fine:PeriodicArray.FineDenseResolution"
  SOURCES coupling/test_periodic_array.cc LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_squeeze_sphere LABEL validation TIMEOUT 600
  SOURCES coupling/test_squeeze_sphere.cc LIBS hfdib_run)
target_compile_definitions(coupling_squeeze_sphere PRIVATE HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hfdib_add_test(NAME coupling_squeeze_pair LABEL validation TIMEOUT 600
  SOURCES coupling/test_squeeze_pair.cc LIBS hfdib_run)
target_compile_definitions(coupling_squeeze_pair PRIVATE HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hfdib_add_test(NAME coupling_slide_sphere LABEL validation TIMEOUT 600
  SOURCES coupling/test_slide_sphere.cc LIBS hfdib_run)
target_compile_definitions(coupling_slide_sphere PRIVATE HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hfdib_add_test(NAME coupling_couette_sphere LABEL validation TIMEOUT 900
  FILTER "CouetteSphere.*:-CouetteSphere.MigratesToTheCentrePlane"
  TESTNAME coupling_couette_sphere SOURCES coupling/test_couette_sphere.cc
  LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_couette_sphere LABEL long TIMEOUT 7200
  FILTER "CouetteSphere.MigratesToTheCentrePlane" SOURCES coupling/test_couette_sphere.cc
  LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_settling_sphere LABEL long TIMEOUT 7200
  SOURCES coupling/test_settling_sphere.cc LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_fixed_sphere LABEL validation TIMEOUT 900
  FILTER "FixedSphere.Re20:FixedSphere.InactiveInterior" SOURCES coupling/test_fixed_sphere.cc LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_fixed_sphere LABEL long TIMEOUT 7200
  FILTER "FixedSphere.Re1Wide:FixedSphere.Re10Wide:FixedSphere.Re100Fine" SOURCES coupling/test_fixed_sphere.cc LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_jeffery LABEL validation TIMEOUT 900 FILTER "Jeffery.Aspect2"
  SOURCES coupling/test_jeffery.cc LIBS hfdib_run hfdib_geometry)
hfdib_add_test(NAME coupling_jeffery LABEL long TIMEOUT 36000
  FILTER "Jeffery.Aspect2Convergence:Jeffery.Aspect5" SOURCES coupling/test_jeffery.cc
  LIBS hfdib_run hfdib_geometry)
# Suspension rheology (issue 6, docs/RHEOLOGY.md).
hfdib_add_test(NAME rheology_rheometer LABEL validation TIMEOUT 900
  SOURCES rheology/test_rheometer.cc LIBS hfdib_run nlohmann_json::nlohmann_json)
target_compile_definitions(rheology_rheometer PRIVATE HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hfdib_add_test(NAME rheology_seeding LABEL validation TIMEOUT 300
  SOURCES rheology/test_seeding.cc LIBS hfdib_run)
# Adaptive refinement (issue 8, docs/ADAPTIVE.md).
hfdib_add_test(NAME amr_composite_poisson LABEL validation TIMEOUT 300
  SOURCES amr/test_composite_poisson.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_composite_fluid LABEL validation TIMEOUT 300
  SOURCES amr/test_composite_fluid.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_adaptive_sphere LABEL validation TIMEOUT 600 FILTER "AdaptiveSphere.Re20"
  SOURCES amr/test_adaptive_sphere.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_adaptive_sphere LABEL long TIMEOUT 7200 FILTER "AdaptiveSphere.Re100*"
  SOURCES amr/test_adaptive_sphere.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_moving_sphere LABEL unit FILTER "MovingSphere.Indicator*:MovingSphere.Refuses*"
  SOURCES amr/test_moving_sphere.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_moving_sphere LABEL validation TIMEOUT 600 FILTER "AdaptiveSettling.E*At6*:MovingSphere.Spinning*:MovingSphere.StokesArray*"
  SOURCES amr/test_moving_sphere.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_moving_sphere LABEL long TIMEOUT 7200 FILTER "AdaptiveSettling.E4At12*"
  SOURCES amr/test_moving_sphere.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_composite_cavity LABEL validation TIMEOUT 600
  SOURCES amr/test_composite_cavity.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_composite_bodies LABEL unit FILTER "CompositeBodies.*"
  SOURCES amr/test_composite_bodies.cc LIBS hfdib_run)
hfdib_add_test(NAME amr_composite_bodies LABEL validation TIMEOUT 600 FILTER "AdaptiveCoupled.*"
  SOURCES amr/test_composite_bodies.cc LIBS hfdib_run)
target_compile_definitions(amr_composite_bodies PRIVATE HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hfdib_add_test(NAME coupling_slide_pair LABEL validation TIMEOUT 900
  SOURCES coupling/test_slide_pair.cc LIBS hfdib_run)
target_compile_definitions(coupling_slide_pair PRIVATE HFDIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
