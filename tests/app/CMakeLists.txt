# Application tests: the real hfdib binary on tiny cases, bad inputs included.
set(HFDIB_BIN $<TARGET_FILE:hfdib>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(OUT ${PROJECT_BINARY_DIR}/app_out)

# hfdib_app_test(name expected-exit-code regex args...)
function(hfdib_app_test name code regex)
  add_test(NAME app_${name} COMMAND ${EXPECT} ${code} "${regex}" ${OUT}/${name} ${HFDIB_BIN} ${ARGN})
  set_tests_properties(app_${name} PROPERTIES LABELS app TIMEOUT 120)
endfunction()

hfdib_app_test(version 0 "hfdib [0-9]+\\.[0-9]+" --version)
hfdib_app_test(print_defaults 0 "\\[boundary.y_max\\]" --print-defaults)
hfdib_app_test(tiny_cavity 0 "done: 20 steps" run ${CASES}/tiny_cavity.toml -o @OUT@ --threads 1)
hfdib_app_test(dry_run 0 "dry run: case is valid" run ${CASES}/tiny_cavity.toml -o @OUT@ --dry-run)
hfdib_app_test(set_override 0 "done: 5 steps" run ${CASES}/tiny_cavity.toml -o @OUT@ --set time.max_steps=5)
# The ETA counts to time.max_steps when it stops the run before time.end.
hfdib_app_test(eta_max_steps 0 "step +20 .*ETA 0\\.0s" run ${CASES}/tiny_cavity.toml -o @OUT@ --set time.end=1000 --set time.max_steps=20 --set output.progress_every=10)
hfdib_app_test(missing_file 2 "cannot open case file '.*nonexistent.toml'" run ${CASES}/nonexistent.toml -o @OUT@)
hfdib_app_test(malformed 2 "malformed.toml:3: malformed TOML" run ${CASES}/malformed.toml -o @OUT@)
hfdib_app_test(unknown_key 2 "unknown key 'fluid.viscosty' \\(did you mean 'fluid.viscosity'\\?\\)" run ${CASES}/unknown_key.toml -o @OUT@)
hfdib_app_test(negative_viscosity 2 "key 'fluid.viscosity' = -0.01 is out of range; allowed: \\[0, 1000000\\]" run ${CASES}/tiny_cavity.toml -o @OUT@ --set fluid.viscosity=-0.01)
hfdib_app_test(zero_cells 2 "key 'domain.cells' = \\[0, 8, 8\\] is out of range" run ${CASES}/tiny_cavity.toml -o @OUT@ --set domain.cells=[0,8,8])
hfdib_app_test(cfl_above_one 2 "key 'time.cfl' = 1.5 is out of range; allowed: \\[1e-06, 1\\]" run ${CASES}/tiny_cavity.toml -o @OUT@ --set time.cfl=1.5)
hfdib_app_test(non_cubic_cells 2 "must give cubic cells" run ${CASES}/tiny_cavity.toml -o @OUT@ --set domain.size=[1,2,1])
hfdib_app_test(half_periodic 2 "periodic must be set on both faces" run ${CASES}/tiny_cavity.toml -o @OUT@ --set boundary.x_min.type=periodic)
hfdib_app_test(bad_option 2 "threads" run ${CASES}/tiny_cavity.toml --threads 0)
hfdib_app_test(nan_stops 3 "field '.*' became NaN/Inf|pressure solve|viscous solve|the flow blew up" run ${CASES}/unstable.toml -o @OUT@)

# docs/CASEFILE.md must match the declarations in the code.
add_test(NAME app_casefile_docs_current
  COMMAND bash -c "${PROJECT_SOURCE_DIR}/scripts/gen_casefile_docs.sh $<TARGET_FILE:hfdib> ${PROJECT_BINARY_DIR}/CASEFILE.generated.md && diff ${PROJECT_BINARY_DIR}/CASEFILE.generated.md ${PROJECT_SOURCE_DIR}/docs/CASEFILE.md && echo 'docs/CASEFILE.md is current'")
set_tests_properties(app_casefile_docs_current PROPERTIES LABELS app)

# Checkpoint and restart through the binary: 20 steps, then continue to 30 from the checkpoint.
add_test(NAME app_restart COMMAND bash -c "set -e; rm -rf ${OUT}/restart; \
  ${HFDIB_BIN} run ${CASES}/tiny_cavity.toml -o ${OUT}/restart; \
  test -f ${OUT}/restart/checkpoint_00000020.h5; \
  ${HFDIB_BIN} run ${CASES}/tiny_cavity.toml -o ${OUT}/restart --set time.max_steps=30 \
    --restart 2>&1 | tee ${OUT}/restart.log; \
  grep -q 'restarted from .* at step 20' ${OUT}/restart.log; grep -q 'done: 30 steps' ${OUT}/restart.log; \
  test $(grep -c . ${OUT}/restart/series.csv) -eq 31")
set_tests_properties(app_restart PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(restart_wrong_grid 2 "checkpoint .* was written for a grid of 16 x 16 x 8" run ${CASES}/tiny_cavity.toml -o @OUT@ --set domain.cells=[32,32,8] --set domain.size=[1,1,0.25] --restart ${OUT}/restart/checkpoint_00000020.h5)
set_tests_properties(app_restart_wrong_grid PROPERTIES DEPENDS app_restart)

# hfdib ct2vdb on a synthetic scan (channel of radius 6 voxels in a 24^3 block: porosity
# pi 6^2 / 24^2 = 0.196 up to the voxel staircase), and its bad inputs.
add_test(NAME app_ct2vdb COMMAND bash -c "set -e; rm -rf ${OUT}/ct; python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_ct.py ${OUT}/ct; \
  ${HFDIB_BIN} ct2vdb ${OUT}/ct/wall.mhd -o ${OUT}/ct/wall.vdb --report ${OUT}/ct/report.json 2>&1 | tee ${OUT}/ct/log.txt; \
  test -s ${OUT}/ct/wall.vdb; grep -q 'pore sizes (local thickness' ${OUT}/ct/log.txt; \
  python3 -c \"import json,sys; r=json.load(open(sys.argv[1])); p=r['pore_size_distribution']; assert p['computed'] and 80e-6 < p['d50_m'] < 130e-6 and p['percolation_diameter_m'][2] > 0 and p['percolation_diameter_m'][0] == 0, p\" ${OUT}/ct/report.json; grep -Eq 'porosity 0\\.(19|20)[0-9]* \\(voxels\\)' ${OUT}/ct/log.txt;   ${HFDIB_BIN} ct2vdb ${OUT}/ct/wall.nhdr -o ${OUT}/ct/wall_nrrd.vdb 2>&1 | tee ${OUT}/ct/log_nrrd.txt;   p=$(grep -oE 'porosity [0-9.]+ \\(voxels\\)' ${OUT}/ct/log.txt); grep -q \"$p\" ${OUT}/ct/log_nrrd.txt;   grep -q '24 x 24 x 24 voxels of 1e-05 m' ${OUT}/ct/log_nrrd.txt")
set_tests_properties(app_ct2vdb PROPERTIES LABELS app TIMEOUT 120)
# Every header layout gives the raw scan's porosity; headers that cannot be read are refused by key.
add_test(NAME app_ct2vdb_header_layouts COMMAND bash -c "set -e; p=$(grep -oE 'porosity [0-9.]+ \\(voxels\\)' ${OUT}/ct/log.txt); \
  for f in wall_headersize.mhd wall_tail.mhd wall_zlib.mhd wall_local.mha wall_gzip.nhdr; do \
    ${HFDIB_BIN} ct2vdb ${OUT}/ct/$f -o ${OUT}/ct/$f.vdb --no-psd 2>&1 | tee ${OUT}/ct/log_$f.txt; \
    grep -q \"$p\" ${OUT}/ct/log_$f.txt; grep -q '24 x 24 x 24 voxels of 1e-05 m' ${OUT}/ct/log_$f.txt; done")
set_tests_properties(app_ct2vdb_header_layouts PROPERTIES LABELS app TIMEOUT 120 DEPENDS app_ct2vdb)
foreach(bad IN ITEMS "truncated_zlib|compressed data end after [0-9]+ of the 13824 bytes"
    "channels|ElementNumberOfChannels = 3 is not supported"
    "rotated|TransformMatrix = 0 1 0 1 0 0 0 0 1 is not the identity"
    "fractional|DimSize '24 24 23.5' must be three whole numbers"
    "no_headersize|13888 bytes \\(too long: if the data follow a header, set HeaderSize"
    "text|BinaryData = False \\(text data\\) is not supported")
  string(FIND "${bad}" "|" bar)
  string(SUBSTRING "${bad}" 0 ${bar} name)
  math(EXPR bar "${bar} + 1")
  string(SUBSTRING "${bad}" ${bar} -1 message)
  hfdib_app_test(ct2vdb_bad_${name} 2 "${message}" ct2vdb ${OUT}/ct/bad_${name}.mhd -o @OUT@.vdb)
  set_tests_properties(app_ct2vdb_bad_${name} PROPERTIES DEPENDS app_ct2vdb)
endforeach()
hfdib_app_test(ct2vdb_missing 4 "cannot open|does not exist|not found" ct2vdb ${OUT}/nonexistent.mhd -o ${OUT}/x.vdb)
hfdib_app_test(ct2vdb_no_output 2 "output" ct2vdb ${OUT}/nonexistent.mhd)

# Coupled fluid + particle runs (case.solver = "coupled"; docs/METHOD.md "Immersed bodies"): a
# sphere released at rest in a closed box of oil (16^3 cells, 5 steps) sinks, never faster than
# the drag-free fall with buoyancy-reduced gravity; bodies.csv, series.csv and the solid fraction.
add_test(NAME app_coupled_tiny COMMAND bash -c "set -e; rm -rf ${OUT}/coupled_tiny; \
  ${HFDIB_BIN} run ${CASES}/coupled_tiny.toml -o ${OUT}/coupled_tiny --threads 1 2>&1 | tee ${OUT}/coupled_tiny.log; \
  grep -q 'done: 5 steps' ${OUT}/coupled_tiny.log; \
  python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_coupled.py ${OUT}/coupled_tiny 5 1120 960 9.81; \
  grep -q '^0,body.ball,ball,nylon,free$' ${OUT}/coupled_tiny/body_names.csv")
set_tests_properties(app_coupled_tiny PROPERTIES LABELS app TIMEOUT 60)
hfdib_app_test(coupled_dry_run 0 "dry run: case is valid; 1 bodies, first time step 0.00804[0-9]* s" run ${CASES}/coupled_tiny.toml -o @OUT@ --dry-run)
hfdib_app_test(coupled_light_body 2 "coupled_tiny.toml:[0-9]+: body.ball: density ratio rho_p / rho_f = 0.005208 is below 0.01" run ${CASES}/coupled_tiny.toml -o @OUT@ --set material.nylon.density=5)
hfdib_app_test(coupled_missing_shape 2 "key 'body.ball.shape' = \"rod\": no table \\[shape.rod\\] in the case \\(its \\[shape.NAME\\] tables: ball\\)" run ${CASES}/coupled_tiny.toml -o @OUT@ --set body.ball.shape=rod)
hfdib_app_test(coupled_step_too_long 2 "time.dt_fixed = 0.1 s: fluid step dt = 0.1 s exceeds 1 x the rotational relaxation time .* of body.ball" run ${CASES}/coupled_tiny.toml -o @OUT@ --set time.dt_fixed=0.1)
hfdib_app_test(coupled_fluid_gravity 2 "fluid.body_force = \\[0, 0, -9.81\\] has a component .* along dem.gravity" run ${CASES}/coupled_tiny.toml -o @OUT@ --set fluid.body_force=[0,0,-9.81])
hfdib_app_test(coupled_body_too_small 2 "\\[shape.ball\\] \\(kind = \"sphere\"\\): its smallest dimension 0.003 m is 1.5 fluid cells .* at least 2 cells across" run ${CASES}/coupled_tiny.toml -o @OUT@ --set shape.ball.radius=0.0015)
hfdib_app_test(coupled_bad_gap_fade 2 "coupling.gap_free_cells = 1 must be below coupling.gap_full_cells = 0.75 \\(or both 0: no fade\\)" run ${CASES}/coupled_tiny.toml -o @OUT@ --dry-run --set coupling.gap_free_cells=1)
hfdib_app_test(coupled_through_wall 2 "coupled_through_wall.toml:[0-9]+: body.egg: it reaches 0.00[34][0-9]* m \\([0-9.]+ fluid cells\\) through the box face boundary.z_min \\(a no-slip wall face\\)" run ${CASES}/coupled_through_wall.toml -o @OUT@ --dry-run)
hfdib_app_test(coupled_step_too_viscous 2 "time.dt_fixed = 2 s gives nu dt / h\\^2 = 30.2, above 16" run ${CASES}/coupled_tiny.toml -o @OUT@ --dry-run --set time.dt_fixed=2)
hfdib_app_test(coupled_wall_shear 0 "done: 20 steps" run ${CASES}/coupled_wall_shear.toml -o @OUT@)

# Every example case must stay valid (checked with --dry-run: nothing is written).
file(GLOB EXAMPLE_CASES ${PROJECT_SOURCE_DIR}/assets/cases/*/*.toml)
foreach(c ${EXAMPLE_CASES})
  get_filename_component(stem ${c} NAME_WE)
  if(c MATCHES "/washcoat/")
    # Washcoat cases read a wall made by synthwall and ct2vdb (app_washcoat_wall, below).
    hfdib_app_test(example_${stem} 0 "dry run: case is valid" run ${c} -o @OUT@ --dry-run
      --set "washcoat.wall_file=\"${OUT}/washcoat_wall/open.vdb\"")
    set_tests_properties(app_example_${stem} PROPERTIES FIXTURES_REQUIRED washcoat_wall)
  else()
    hfdib_app_test(example_${stem} 0 "dry run: case is valid" run ${c} -o @OUT@ --dry-run)
  endif()
endforeach()

# hfdib synthwall -> hfdib ct2vdb round trip (the synthetic wall's porosity comes back).
add_test(NAME app_synthwall_ct2vdb COMMAND bash -c "set -e; rm -rf ${OUT}/sw; mkdir -p ${OUT}/sw; \
  ${HFDIB_BIN} synthwall -o ${OUT}/sw/wall.tif --voxels 48 48 48 --voxel-size 1e-6 --porosity 0.5 --pore-size 10e-6 2>&1 | tee ${OUT}/sw/gen.txt; \
  ${HFDIB_BIN} ct2vdb ${OUT}/sw/wall.tif --voxel-size 1e-6 -o ${OUT}/sw/wall.vdb 2>&1 | tee ${OUT}/sw/imp.txt; \
  gen=$(grep -oE 'porosity [0-9.]+' ${OUT}/sw/gen.txt | head -1); grep -q \"$gen (voxels)\" ${OUT}/sw/imp.txt")
set_tests_properties(app_synthwall_ct2vdb PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(synthwall_bad_porosity 2 "porosity" synthwall -o ${OUT}/x.tif --porosity 1.5)
hfdib_app_test(ct2vdb_crop_resample 0 "32 x 32 x 32 voxels of 2e-06 m" ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-6 --crop 8 8 8 72 72 72 --resample 2 -o @OUT@.vdb)
# A .vdb holds metres from 25 um voxels up (micrometres below, as the log and metadata say).
hfdib_app_test(ct2vdb_metres 0 "voxels of 3e-05 m.*\\(lengths in m\\)" ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 3e-5 --no-psd -o @OUT@.vdb)
hfdib_app_test(ct2vdb_micrometres 0 "\\(lengths in um: OpenVDB holds voxels under 25 um only in a smaller unit" ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-6 --no-psd -o @OUT@.vdb)
# Resampling that leaves the pores under 3 voxels across is refused.
hfdib_app_test(ct2vdb_resample_unresolved 2 "--resample 16 leaves [0-9.]+ voxels across the mean pore chord \\([0-9.e-]+ m, [0-9.]+ voxels of 1e-06 m as read\\); at least 3 are needed: use --resample [0-9]+ or less" ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-6 --resample 16 --no-psd -o @OUT@.vdb)
hfdib_app_test(ct2vdb_tiny_voxel 2 "voxel size 1e-12 m is outside \\[1e-09, 1\\] m; set --voxel-size" ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-12 -o @OUT@.vdb)
hfdib_app_test(ct2vdb_tiny_spacing_unit 2 "voxel size .* m is outside \\[1e-09, 1\\] m" ct2vdb ${OUT}/ct/wall.mhd --spacing-unit 1e-15 -o @OUT@.vdb)
set_tests_properties(app_ct2vdb_tiny_spacing_unit PROPERTIES DEPENDS app_ct2vdb)
hfdib_app_test(ct2vdb_not_a_tiff 2 "not_a_tiff.tif' is not a TIFF file" ct2vdb ${CASES}/not_a_tiff.tif --voxel-size 1e-6 -o @OUT@.vdb)
hfdib_app_test(ct2vdb_bad_crop 2 "crop .* outside the volume" ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-6 --crop 0 0 0 200 10 10 -o @OUT@.vdb)

# Pore-size distribution switched off; --psd-max-voxels coarsens (24^3 -> 12^3 at 2e-05 m).
add_test(NAME app_ct2vdb_psd_options COMMAND bash -c "set -e; rm -rf ${OUT}/psd; mkdir -p ${OUT}/psd; \
  ${HFDIB_BIN} ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-6 --no-psd -o ${OUT}/psd/a.vdb 2>&1 | tee ${OUT}/psd/a.txt; \
  ! grep -q 'pore sizes' ${OUT}/psd/a.txt; \
  ${HFDIB_BIN} ct2vdb ${PROJECT_SOURCE_DIR}/assets/ct/cordierite_200_12.tif --voxel-size 1e-6 --psd-max-voxels 110592 -o ${OUT}/psd/b.vdb 2>&1 | tee ${OUT}/psd/b.txt; \
  grep -q 'on 48 x 48 x 48 voxels of 2e-06 m (coarsened x2)' ${OUT}/psd/b.txt")
set_tests_properties(app_ct2vdb_psd_options PROPERTIES LABELS app TIMEOUT 120)

# Washcoating wall sections (hfdib synthwall --section): the open one connects inlet and outlet
# (through-wall percolation diameter along z > 0), the skin of the closed one stops every path.
add_test(NAME app_synthwall_sections COMMAND bash -c "set -e; rm -rf ${OUT}/sec; mkdir -p ${OUT}/sec; \
  for m in open closed; do \
    ${HFDIB_BIN} synthwall --section $m -o ${OUT}/sec/$m.tif --voxels 40 40 8 --voxel-size 2e-6 --thickness 60e-6 --channel 8e-6 --large-pore 30e-6 --skin 6e-6 2>&1 | tee ${OUT}/sec/gen_$m.txt; \
    grep -q \"$m wall section, 40 x 40 x 38 voxels\" ${OUT}/sec/gen_$m.txt; \
    ${HFDIB_BIN} ct2vdb ${OUT}/sec/$m.tif --voxel-size 2e-6 -o ${OUT}/sec/$m.vdb 2>&1 | tee ${OUT}/sec/imp_$m.txt; done; \
  grep -Eq 'percolation diameter x [^ ]+ y [^ ]+ z [1-9][0-9.e-]* m' ${OUT}/sec/imp_open.txt; \
  grep -Eq 'percolation diameter x [^ ]+ y [^ ]+ z 0 m' ${OUT}/sec/imp_closed.txt")
set_tests_properties(app_synthwall_sections PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(synthwall_bad_section 2 "wall section: thickness" synthwall --section open -o @OUT@.tif --voxels 40 40 8 --voxel-size 2e-6 --thickness 4e-6)

# Dry granular runs (case.solver = "dem", no fluid; docs/DEM_CASES.md).
# A sphere dropped on a plane: contact in series.csv, rebound height between 0 and the drop height
# (about e^2 of it); with group-key overrides, the scene .vdb and the resolved case.
add_test(NAME app_dem_drop COMMAND bash -c "set -e; rm -rf ${OUT}/dem_drop; \
  ${HFDIB_BIN} run ${CASES}/dem_drop.toml -o ${OUT}/dem_drop --threads 1 2>&1 | tee ${OUT}/dem_drop.log; \
  grep -q 'done: [0-9]* steps, t = 0.12 s' ${OUT}/dem_drop.log; \
  python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dem_drop.py ${OUT}/dem_drop 0.5; \
  test -f ${OUT}/dem_drop/bodies_00000.csv; test -f ${OUT}/dem_drop/bodies_00006.csv; \
  head -1 ${OUT}/dem_drop/bodies_00006.csv | grep -q '^id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz$'")
set_tests_properties(app_dem_drop PROPERTIES LABELS app TIMEOUT 120)
add_test(NAME app_dem_drop_override COMMAND bash -c "set -e; rm -rf ${OUT}/dem_drop_e09; \
  ${HFDIB_BIN} run ${CASES}/dem_drop.toml -o ${OUT}/dem_drop_e09 --set material.rubber.restitution=0.9 \
    --set output.scene_vdb=true --set output.fields_interval=0.06 --set time.end=0.15; \
  python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dem_drop.py ${OUT}/dem_drop_e09 0.9; \
  grep -A6 '^\\[material.rubber\\]' ${OUT}/dem_drop_e09/case.resolved.toml | grep -q '^restitution = 0.9$'; \
  test -s ${OUT}/dem_drop_e09/scene_00000.vdb; test -s ${OUT}/dem_drop_e09/scene_00002.vdb")
set_tests_properties(app_dem_drop_override PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(dem_dry_run 0 "dry run: case is valid; 1 bodies, DEM step" run ${CASES}/dem_drop.toml -o @OUT@ --dry-run)
hfdib_app_test(dem_lens_lines 0 "done: [0-9]+ steps, t = 0.12 s" run ${CASES}/dem_drop.toml -o @OUT@ --set dem.lens_lines=12)
hfdib_app_test(dem_lens_lines_too_few 2 "dem.lens_lines = 2: allowed 0 \\(off\\) or 4 to 64" run ${CASES}/dem_drop.toml -o @OUT@ --set dem.lens_lines=2)
hfdib_app_test(coupled_fixed_core 0 "coupling: 4088 fluid cells; the cores of the fixed bodies are left out" run ${CASES}/coupled_tiny.toml -o @OUT@ --set body.ball.kind=fixed)
hfdib_app_test(dem_mesh_and_box 0 "done: [0-9]+ steps, t = 0.03 s" run ${CASES}/dem_mesh.toml -o @OUT@)
# A mesh with a fin thinner than a voxel: the lost volume is reported with the key to raise, the
# drifted level set is moved into its own body frame, and the drop does not gain energy.
hfdib_app_test(dem_mesh_thin_volume 0 "shape.fin: the level set at 6 voxels across holds .* m\\^3, \\+1\\.[0-9]+ % off the mesh's .*raise shape.fin.voxels_across" run ${CASES}/dem_mesh_drop.toml -o @OUT@ --dry-run)
hfdib_app_test(dem_mesh_reframed 0 "shape.fin: the level set's centroid or axes drifted from the mesh's at 6 voxels across; moved into its own body frame \\(shift [0-9.e-]+ m" run ${CASES}/dem_mesh_drop.toml -o @OUT@ --dry-run)
add_test(NAME app_dem_mesh_drop_energy COMMAND bash -c "set -e; rm -rf ${OUT}/dem_mesh_drop; \
  ${HFDIB_BIN} run ${CASES}/dem_mesh_drop.toml -o ${OUT}/dem_mesh_drop --threads 1; \
  python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_energy.py ${OUT}/dem_mesh_drop 0.005")
set_tests_properties(app_dem_mesh_drop_energy PROPERTIES LABELS app TIMEOUT 120)
# An open mesh whose alpha wrap is a hollow shell is refused (capping the holes works).
hfdib_app_test(dem_alpha_wrap_shell 2 "open_cup.obj': its alpha wrap is a hollow shell .* use repair = \"orient\"" run ${CASES}/dem_mesh_drop.toml -o @OUT@ --dry-run --set shape.fin.file=open_cup.obj --set shape.fin.repair=alpha_wrap)
hfdib_app_test(dem_open_mesh_capped 0 "shape.fin: filled 1 hole" run ${CASES}/dem_mesh_drop.toml -o @OUT@ --dry-run --set shape.fin.file=open_cup.obj)
hfdib_app_test(dem_missing_shape 2 "key 'body.ball.shape' = \"rod\": no table \\[shape.rod\\] in the case \\(its \\[shape.NAME\\] tables: ball\\)" run ${CASES}/dem_drop.toml -o @OUT@ --set body.ball.shape=rod)
hfdib_app_test(dem_missing_material 2 "key 'body.ball.material' = \"steel\": no table \\[material.steel\\]" run ${CASES}/dem_drop.toml -o @OUT@ --set body.ball.material=steel)
hfdib_app_test(dem_zero_density 2 "key 'material.rubber.density' = 0 is out of range; allowed: \\[1e-06, 1000000\\]" run ${CASES}/dem_drop.toml -o @OUT@ --set material.rubber.density=0)
hfdib_app_test(dem_zero_radius 2 "dem_drop.toml:[0-9]+: \\[shape.ball\\] \\(kind = \"sphere\"\\): sphere: radius must be" run ${CASES}/dem_drop.toml -o @OUT@ --set shape.ball.radius=0)
hfdib_app_test(dem_missing_mesh 2 "key 'shape.ball.file' = \"nonexistent.stl\": no such file" run ${CASES}/dem_drop.toml -o @OUT@ --set shape.ball.kind=mesh --set shape.ball.file=nonexistent.stl)
hfdib_app_test(dem_overlap_pair 2 "dem_overlap.toml:[0-9]+: initial overlap: body.left and body.right overlap by 0.001 m \\(0.19[0-9]* of the smaller bounding radius\\); dem.overlap_tolerance = 0.01" run ${CASES}/dem_overlap.toml -o @OUT@)
# A deep overlap (beyond the level sets' band) reads the distance to clear, not the band.
hfdib_app_test(dem_overlap_deep 2 "body.left and body.right overlap by 0.00(79|8)[0-9]* m" run ${CASES}/dem_overlap.toml -o @OUT@ --set body.right.position=[0.002,0,0])
hfdib_app_test(dem_overlap_wall 2 "initial overlap: body.ball and wall.floor overlap by 0.001 m" run ${CASES}/dem_drop.toml -o @OUT@ --set body.ball.position=[0,0,0.004])
hfdib_app_test(dem_step_above_stable 2 "key 'dem.time_step' = 0.001 s is above the stable DEM step 3.4[0-9]*e-05 s" run ${CASES}/dem_drop.toml -o @OUT@ --set dem.time_step=1e-3)
hfdib_app_test(dem_pour_does_not_fit 2 "dem_pour_too_many.toml:[0-9]+: pour.heap: only [0-9]+ of 500 bodies fitted" run ${CASES}/dem_pour_too_many.toml -o @OUT@)
hfdib_app_test(dem_unknown_group_key 2 "dem_unknown_key.toml:7: unknown key 'material.glass.restitusion' \\(did you mean 'material.glass.restitution'\\?\\)" run ${CASES}/dem_unknown_key.toml -o @OUT@)
hfdib_app_test(dem_set_missing_table 2 "--set material.glas.restitution: the case has no table \\[material.glas\\]" run ${CASES}/dem_drop.toml -o @OUT@ --set material.glas.restitution=0.9)
# A level-set wall and a vdb shape, both read from the scene file of app_dem_drop_override (its
# `particles` grid: a sphere of radius 5 mm at z = 25 mm): a ball dropped off-centre onto the
# fixed sphere touches it, and a vdb-shaped body checks in.
add_test(NAME app_dem_levelset_wall COMMAND bash -c "set -e; rm -rf ${OUT}/dem_lsw; \
  ${HFDIB_BIN} run ${CASES}/dem_drop.toml -o ${OUT}/dem_lsw --set wall.floor.kind=levelset \
    --set wall.floor.file=${OUT}/dem_drop_e09/scene_00000.vdb --set wall.floor.grid=particles \
    --set body.ball.position=[0.001,0,0.04] --set time.end=0.05; \
  python3 -c \"import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); assert max(float(x['contacts']) for x in r) >= 1, 'no contact'\" ${OUT}/dem_lsw/series.csv; \
  ${HFDIB_BIN} run ${CASES}/dem_drop.toml --dry-run --set shape.ball.kind=vdb \
    --set shape.ball.file=${OUT}/dem_drop_e09/scene_00000.vdb --set shape.ball.grid=particles 2>&1 | grep 'dry run: case is valid'")
set_tests_properties(app_dem_levelset_wall PROPERTIES LABELS app TIMEOUT 120 DEPENDS app_dem_drop_override)

# Colloidal forces (docs/COLLOIDS.md): two alumina spheres 3 nm apart stick in 0.5 M (no barrier,
# coordination 1 at the end) and are pushed apart in 1 mM (coordination 0); bad colloid inputs.
add_test(NAME app_dem_colloid COMMAND bash -c "set -e; rm -rf ${OUT}/dem_colloid ${OUT}/dem_colloid_1mM; \
  ${HFDIB_BIN} run ${CASES}/dem_colloid.toml -o ${OUT}/dem_colloid --threads 2 2>&1 | tee ${OUT}/dem_colloid.log; \
  grep -q 'colloidal forces: Debye length 4.3[0-9]*e-10 m' ${OUT}/dem_colloid.log; \
  ${HFDIB_BIN} run ${CASES}/dem_colloid.toml -o ${OUT}/dem_colloid_1mM --set dem.colloid.ionic_strength=0.001; \
  python3 -c \"import csv,sys; c=[float(list(csv.DictReader(open(f)))[-1]['coordination']) for f in sys.argv[1:]]; assert c == [1.0, 0.0], c\" ${OUT}/dem_colloid/series.csv ${OUT}/dem_colloid_1mM/series.csv")
set_tests_properties(app_dem_colloid PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(dem_colloid_bad_ionic_strength 2 "key 'dem.colloid.ionic_strength' = -1 is out of range; allowed: \\[1e-07, 10\\] \\(unit mol/L\\)" run ${CASES}/dem_colloid.toml -o @OUT@ --set dem.colloid.ionic_strength=-1)
hfdib_app_test(dem_colloid_no_parameters 2 "dem_colloid.toml:[0-9]+: dem.colloid.enabled = true but no \\[material.NAME\\] table sets hamaker_constant" run ${CASES}/dem_colloid.toml -o @OUT@ --set material.alumina.hamaker_constant=0 --set material.alumina.zeta_potential=0)
hfdib_app_test(dem_colloid_bad_hamaker 2 "key 'material.alumina.hamaker_constant' = -[0-9.e-]+ is out of range; allowed: \\[0, 1e-17\\] \\(unit J\\)" run ${CASES}/dem_colloid.toml -o @OUT@ --set material.alumina.hamaker_constant=-1e-20)

# The rheometer (case.solver = "rheology"): a tiny run writes rheology.json; keys the rheometer owns
# and a missing shape are refused.
add_test(NAME app_rheology_tiny COMMAND bash -c "set -e; mkdir -p ${OUT}; rm -rf ${OUT}/rheology_tiny; \
  ${HFDIB_BIN} run ${CASES}/rheology_tiny.toml -o ${OUT}/rheology_tiny --threads 1 2>&1 | tee ${OUT}/rheology_tiny.log; \
  grep -Eq 'rheometer: phi = 0\\.0[45][0-9]* \\(3 bodies\\)' ${OUT}/rheology_tiny.log; \
  python3 -c \"import json,sys; j=json.load(open(sys.argv[1])); r=j['relative_viscosity']; assert j['bodies'] == 3 and j['steps'] == 10 and 1.0 < r['mean'] < 1.5, j\" ${OUT}/rheology_tiny/rheology.json; \
  test $(wc -l < ${OUT}/rheology_tiny/rheology.csv) -eq 11")
set_tests_properties(app_rheology_tiny PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(rheology_owned_key 2 "key 'boundary.z_max.velocity' is set by the rheometer" run ${CASES}/rheology_tiny.toml -o @OUT@ --set boundary.z_max.velocity=[1,0,0])
hfdib_app_test(rheology_no_shape 2 "key 'rheometer.shape' = \"rod\" names no \\[shape.NAME\\] table \\(the case has: ball\\)" run ${CASES}/rheology_tiny.toml -o @OUT@ --set rheometer.shape=rod)
hfdib_app_test(rheology_too_dense 2 "pour.rheometer.*only [0-9]+ of [0-9]+ bodies fitted.*rheometer.seeding = \"compress\"" run ${CASES}/rheology_tiny.toml -o @OUT@ --set rheometer.volume_fraction=0.5 --set rheometer.max_tries=200 --set rheometer.seeding=rsa)
# rheometer.seeding = "compress": random sequential addition into a taller box, then DEM
# compression to the gap (solvers/rheology/Seeding.h); 16 spheres at phi = 0.3, named rheometer[i].
add_test(NAME app_rheology_compress COMMAND bash -c "set -e; mkdir -p ${OUT}; rm -rf ${OUT}/rheology_compress; \
  ${HFDIB_BIN} run ${CASES}/rheology_tiny.toml --set rheometer.seeding=compress --set rheometer.volume_fraction=0.3 -o ${OUT}/rheology_compress --threads 1 2>&1 | tee ${OUT}/rheology_compress.log; \
  grep -Eq 'seeding: 16 bodies at phi = 0\\.29[0-9]* by compression' ${OUT}/rheology_compress.log; \
  python3 -c \"import json,sys; j=json.load(open(sys.argv[1])); s=j['seeding']; assert j['bodies'] == 16 and j['steps'] == 10 and s['method'] == 'compress' and s['max_overlap_ratio'] < 1e-3, j\" ${OUT}/rheology_compress/rheology.json; \
  grep -q '^15,rheometer\\[15\\],ball,ball,free' ${OUT}/rheology_compress/body_names.csv")
set_tests_properties(app_rheology_compress PROPERTIES LABELS app TIMEOUT 120)

# Adaptive grid (issue 8): the tiny cavity on 3 levels refined at the walls, its per-level VDB
# grids, and the inputs it refuses.
add_test(NAME app_adaptive_cavity COMMAND bash -c "set -e; rm -rf ${OUT}/adaptive; mkdir -p ${OUT}; \
  ${HFDIB_BIN} run ${CASES}/tiny_cavity.toml -o ${OUT}/adaptive --set refinement.levels=3 \
    --set refinement.walls=true --set domain.cells=[16,16,8] 2>&1 | tee ${OUT}/adaptive.log; \
  grep -q 'composite grid: .* leaves (per level' ${OUT}/adaptive.log; grep -q 'done: ' ${OUT}/adaptive.log; \
  test -s ${OUT}/adaptive/series.csv; \
  vdb_print ${OUT}/adaptive/fields_00000.vdb | grep -q velocity_level0; \
  vdb_print ${OUT}/adaptive/fields_00000.vdb | grep -q pressure_level1; echo PASS")
set_tests_properties(app_adaptive_cavity PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(adaptive_not_divisible 2 "domain.cells = \\[18, 16, 8\\]: with refinement.levels = 3 each count must be a multiple of 2\\^\\(levels - 1\\) = 4" run ${CASES}/tiny_cavity.toml -o @OUT@ --set refinement.levels=3 --set refinement.walls=true --set domain.cells=[18,16,8] --set domain.size=[1.125,1,0.5])
hfdib_app_test(adaptive_nothing_refined 2 "refinement.levels = 2 but nothing is refined" run ${CASES}/tiny_cavity.toml -o @OUT@ --set refinement.levels=2)
hfdib_app_test(adaptive_dem_refused 2 "refinement.levels = 2 with case.solver = \"dem\": the adaptive grid runs fluid and coupled cases" run ${CASES}/dem_drop.toml -o @OUT@ --set refinement.levels=2)
# Coupled runs on the adaptive grid (solvers/amr/AdaptiveCoupledRun.h): the tiny settling sphere
# on 2 levels, with the checks of the uniform run, and what the adaptive coupling refuses.
add_test(NAME app_coupled_adaptive COMMAND bash -c "set -e; rm -rf ${OUT}/coupled_adaptive; mkdir -p ${OUT}; \
  ${HFDIB_BIN} run ${CASES}/coupled_tiny.toml -o ${OUT}/coupled_adaptive --set refinement.levels=2 --threads 1 2>&1 | tee ${OUT}/coupled_adaptive.log; \
  grep -q 'coupled, adaptive grid, 2 levels' ${OUT}/coupled_adaptive.log; grep -q 'done: 5 steps' ${OUT}/coupled_adaptive.log; \
  python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_coupled.py ${OUT}/coupled_adaptive 5 1120 960 9.81 adaptive; \
  vdb_print ${OUT}/coupled_adaptive/fields_00000.vdb | grep -q solid_level0; echo PASS")
set_tests_properties(app_coupled_adaptive PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(coupled_adaptive_periodic 0 "done: 5 steps" run ${CASES}/coupled_tiny.toml -o @OUT@ --set refinement.levels=2 --set boundary.x_min.type=periodic --set boundary.x_max.type=periodic)
hfdib_app_test(coupled_adaptive_periodic_too_small 2 "body.ball: its bounding sphere and the cells it forces \\(0.034[0-9]* m across\\) do not fit in the periodic box \\(0.032 m along x\\)" run ${CASES}/coupled_tiny.toml -o @OUT@ --set refinement.levels=2 --set boundary.x_min.type=periodic --set boundary.x_max.type=periodic --set shape.ball.radius=0.0125 --set body.ball.position=[0.016,0.016,0.016])
hfdib_app_test(coupled_adaptive_implicit 2 "coupling.body_update = \"implicit\": the adaptive grid \\(refinement.levels > 1\\) has the explicit update only" run ${CASES}/coupled_tiny.toml -o @OUT@ --set refinement.levels=2 --set coupling.body_update=implicit)
hfdib_app_test(coupled_adaptive_light_body 2 "coupled_tiny.toml:[0-9]+: body.ball: density ratio rho_p / rho_f = 0.005208: on the adaptive grid .* >= 0.01" run ${CASES}/coupled_tiny.toml -o @OUT@ --set refinement.levels=2 --set material.nylon.density=5)
hfdib_app_test(coupled_adaptive_light_body_no_virtual_mass 2 "body.ball: density ratio rho_p / rho_f = 0.9375: on the adaptive grid .* > 1 \\(coupling.virtual_mass = 0" run ${CASES}/coupled_tiny.toml -o @OUT@ --set refinement.levels=2 --set material.nylon.density=900 --set coupling.virtual_mass=0)
hfdib_app_test(coupled_adaptive_dry_run 0 "dry run: case is valid; 1 bodies, [0-9]+ leaves, first time step" run ${CASES}/coupled_tiny.toml -o @OUT@ --set refinement.levels=2 --dry-run)
# Checkpoint and restart of an adaptive run (3 levels, the wall band and regridding on the
# vorticity every 5 steps):
# 20 steps, then on to 30 from the checkpoint; the restarted run's last series row equals the
# straight run's to every printed digit.
add_test(NAME app_adaptive_restart COMMAND bash -c "set -e; rm -rf ${OUT}/adaptive_restart ${OUT}/adaptive_straight; \
  A='--set refinement.levels=3 --set refinement.walls=true --set refinement.vorticity=1 --set refinement.regrid_every=5 --set domain.cells=[16,16,8]'; \
  ${HFDIB_BIN} run ${CASES}/tiny_cavity.toml -o ${OUT}/adaptive_restart $A; \
  test -f ${OUT}/adaptive_restart/checkpoint_00000020.h5; \
  ${HFDIB_BIN} run ${CASES}/tiny_cavity.toml -o ${OUT}/adaptive_restart $A --set time.max_steps=30 \
    --restart ${OUT}/adaptive_restart 2>&1 | tee ${OUT}/adaptive_restart.log; \
  grep -q 'restarted from .* at step 20' ${OUT}/adaptive_restart.log; grep -q 'done: 30 steps' ${OUT}/adaptive_restart.log; \
  test $(grep -c . ${OUT}/adaptive_restart/series.csv) -eq 31; \
  ${HFDIB_BIN} run ${CASES}/tiny_cavity.toml -o ${OUT}/adaptive_straight $A --set time.max_steps=30; \
  test \"$(tail -1 ${OUT}/adaptive_restart/series.csv)\" = \"$(tail -1 ${OUT}/adaptive_straight/series.csv)\"; echo PASS")
set_tests_properties(app_adaptive_restart PROPERTIES LABELS app TIMEOUT 120)
hfdib_app_test(adaptive_restart_wrong_grid 2 "checkpoint .* was written for 16 x 16 x 8 finest cells of 0.0625 m on 3 levels; this case has 16 x 16 x 8 of 0.0625 m on 2" run ${CASES}/tiny_cavity.toml -o @OUT@ --set refinement.levels=2 --set refinement.walls=true --set domain.cells=[16,16,8] --restart ${OUT}/adaptive_restart)
hfdib_app_test(adaptive_restart_uniform_checkpoint 2 "was written by a 'fluid' run .*this case is a 'adaptive_fluid' run" run ${CASES}/tiny_cavity.toml -o @OUT@ --set refinement.levels=3 --set refinement.walls=true --set domain.cells=[16,16,8] --restart ${OUT}/restart/checkpoint_00000020.h5)
hfdib_app_test(adaptive_levels_range 2 "key 'refinement.levels' = 7 is out of range; allowed: \\[1, 6\\]" run ${CASES}/tiny_cavity.toml -o @OUT@ --set refinement.levels=7)
hfdib_app_test(adaptive_vorticity_regrid 0 "[0-9]+ regrids \\(every 5 steps on \\|curl u\\| > 2 1/s\\)" run ${CASES}/tiny_cavity.toml -o @OUT@ --set refinement.levels=3 --set refinement.vorticity=2 --set refinement.regrid_every=5 --set domain.cells=[16,16,8])
set_tests_properties(app_adaptive_restart_wrong_grid PROPERTIES DEPENDS app_adaptive_restart)
set_tests_properties(app_adaptive_restart_uniform_checkpoint PROPERTIES DEPENDS app_restart)

# Checkpoint and restart of every run kind, bit for bit (check_restart.sh: N steps straight
# against N/2, a restart from the latest checkpoint, N/2 more; every output compared bytewise).
set(RESTART ${CMAKE_CURRENT_SOURCE_DIR}/check_restart.sh ${HFDIB_BIN} ${OUT})
set(ADAPTIVE_FLUID --set refinement.levels=3 --set refinement.walls=true --set refinement.vorticity=1
  --set refinement.regrid_every=5 --set domain.cells=[16,16,8] --set output.fields_interval=0.05)
add_test(NAME app_restart_bitwise_fluid COMMAND ${RESTART} fluid ${CASES}/tiny_cavity.toml 20
  --set output.fields_interval=0.05 --set output.series_every=3)
add_test(NAME app_restart_bitwise_adaptive_fluid COMMAND ${RESTART} adaptive_fluid
  ${CASES}/tiny_cavity.toml 20 ${ADAPTIVE_FLUID})
add_test(NAME app_restart_bitwise_dem COMMAND ${RESTART} dem ${CASES}/dem_drop.toml 3000
  --set output.fields_interval=0.01)
add_test(NAME app_restart_bitwise_coupled COMMAND ${RESTART} coupled ${CASES}/coupled_tiny.toml 6
  --set time.end=1 --set output.fields_interval=0.02)
add_test(NAME app_restart_bitwise_rheology COMMAND ${RESTART} rheology ${CASES}/rheology_tiny.toml 6)
add_test(NAME app_restart_bitwise_adaptive_coupled COMMAND ${RESTART} adaptive_coupled
  ${CASES}/coupled_tiny.toml 6 --set time.end=1 --set refinement.levels=2)
set_tests_properties(app_restart_bitwise_fluid app_restart_bitwise_adaptive_fluid
  app_restart_bitwise_dem app_restart_bitwise_coupled app_restart_bitwise_rheology
  app_restart_bitwise_adaptive_coupled PROPERTIES LABELS app TIMEOUT 300
  PASS_REGULAR_EXPRESSION "PASS: ")
# Restarting from another kind's checkpoint, or from what is not a checkpoint, is refused.
hfdib_app_test(restart_other_kind 2 "was written by a 'fluid' run .*this case is a 'dem' run" run ${CASES}/dem_drop.toml -o @OUT@ --restart ${OUT}/fluid_split)
set_tests_properties(app_restart_other_kind PROPERTIES DEPENDS app_restart_bitwise_fluid)
hfdib_app_test(restart_not_a_checkpoint 2 "is not an HFDIB-VDB checkpoint" run ${CASES}/tiny_cavity.toml -o @OUT@ --restart ${CASES}/tiny_cavity.toml)
hfdib_app_test(restart_no_checkpoint 2 "--restart: no checkpoint \\(checkpoint_NNNNNNNN.h5\\) in" run ${CASES}/tiny_cavity.toml -o @OUT@ --restart ${CASES})
# Faults: SIGTERM (exit 5, checkpoint, a restart ends bit for bit as a run that never stopped),
# SIGKILL while checkpointing every step (the latest checkpoint is whole), a full disk (exit 4
# naming the file, no temporary file left; skipped where a tmpfs cannot be mounted).
foreach(mode term kill full)
  add_test(NAME app_fault_${mode} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_faults.sh ${HFDIB_BIN}
    ${OUT} ${CASES}/tiny_cavity.toml ${mode})
  set_tests_properties(app_fault_${mode} PROPERTIES LABELS app TIMEOUT 300
    PASS_REGULAR_EXPRESSION "PASS: " SKIP_RETURN_CODE 77)
endforeach()

# Washcoating (docs/WASHCOAT.md): a 20 um slice of an open wall section made by synthwall and
# ct2vdb, slurry fed through it for 250 steps; the mass balance is checked row by row.
set(WASHCOAT_CASE ${PROJECT_SOURCE_DIR}/assets/cases/washcoat/open_section_ci.toml)
set(WASHCOAT_WALL ${OUT}/washcoat_wall/open.vdb)
add_test(NAME app_washcoat_wall COMMAND bash -c "set -e; rm -rf ${OUT}/washcoat_wall; mkdir -p ${OUT}/washcoat_wall; \
  ${HFDIB_BIN} synthwall -o ${OUT}/washcoat_wall/open.tif --section open --voxels 48 48 48 --voxel-size 0.5e-6 \
    --porosity 0.5 --pore-size 8e-6 --thickness 20e-6 --channel 0 --large-pore 10e-6; \
  ${HFDIB_BIN} ct2vdb ${OUT}/washcoat_wall/open.tif -o ${WASHCOAT_WALL} --voxel-size 0.5e-6 --half-width 8 --no-psd; \
  ${HFDIB_BIN} ct2vdb ${OUT}/washcoat_wall/open.tif -o ${OUT}/washcoat_wall/narrow.vdb --voxel-size 0.5e-6 --half-width 3 --no-psd; \
  ${HFDIB_BIN} synthwall -o ${OUT}/washcoat_wall/dense.tif --section closed --voxels 48 48 48 --voxel-size 0.5e-6 \
    --porosity 0.5 --pore-size 8e-6 --thickness 20e-6 --channel 0 --large-pore 10e-6 --skin 4e-6; \
  ${HFDIB_BIN} ct2vdb ${OUT}/washcoat_wall/dense.tif -o ${OUT}/washcoat_wall/dense.vdb --voxel-size 0.5e-6 --half-width 8 --no-psd; \
  test -s ${WASHCOAT_WALL}")
set_tests_properties(app_washcoat_wall PROPERTIES LABELS app TIMEOUT 120 FIXTURES_SETUP washcoat_wall)
add_test(NAME app_washcoat_run COMMAND bash -c "set -e; rm -rf ${OUT}/washcoat_run; \
  ${HFDIB_BIN} run ${WASHCOAT_CASE} -o ${OUT}/washcoat_run --set washcoat.wall_file=\\\"${WASHCOAT_WALL}\\\" \
    --set time.max_steps=250 2>&1 | tee ${OUT}/washcoat_run.log; \
  grep -q 'mass balance exact' ${OUT}/washcoat_run.log; \
  /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_washcoat.py ${OUT}/washcoat_run 10")
set_tests_properties(app_washcoat_run PROPERTIES LABELS app TIMEOUT 300 FIXTURES_REQUIRED washcoat_wall)
# Bad inputs, each refused before anything is written (exit 2, the key named).
function(hfdib_washcoat_refusal name regex)
  hfdib_app_test(${name} 2 "${regex}" run ${WASHCOAT_CASE} -o @OUT@ --dry-run
    --set "washcoat.wall_file=\"${WASHCOAT_WALL}\"" ${ARGN})
  set_tests_properties(app_${name} PROPERTIES FIXTURES_REQUIRED washcoat_wall)
endfunction()
hfdib_washcoat_refusal(washcoat_missing_wall "washcoat.wall_file '.*nowhere.vdb'" --set "washcoat.wall_file=\"nowhere.vdb\"")
hfdib_washcoat_refusal(washcoat_narrow_band "narrow band is .* write it with 'hfdib ct2vdb --half-width [0-9]+'" --set "washcoat.wall_file=\"${OUT}/washcoat_wall/narrow.vdb\"")
hfdib_washcoat_refusal(washcoat_no_through_path "does not connect its inlet and outlet faces .* no through-path for the carrier \\(percolation diameter 0\\)" --set "washcoat.wall_file=\"${OUT}/washcoat_wall/dense.vdb\"")
hfdib_washcoat_refusal(washcoat_not_inlet "boundary.z_min.type must be \"inlet\"" --set "boundary.z_min.type=\"wall\"" --set "boundary.z_min.velocity=[0, 0, 0]")
hfdib_washcoat_refusal(washcoat_small_particles "washcoat.d10 = .* is below 4 fluid cells .*smallest particle" --set washcoat.d10=1.5e-6)
hfdib_washcoat_refusal(washcoat_large_particles "particles larger than half the channel across" --set washcoat.d90=13e-6 --set washcoat.d10=2.5e-6)
hfdib_washcoat_refusal(washcoat_no_inlet_channel "leaves no inlet channel" --set "washcoat.wall_offset=[0, 0, 2e-6]")
hfdib_washcoat_refusal(washcoat_solids_fraction "key 'washcoat.solids_fraction' = 0.5 is out of range; allowed: \\[0, 0.3\\]" --set washcoat.solids_fraction=0.5)
hfdib_washcoat_refusal(washcoat_no_material "washcoat.particle_material is not set" --set "washcoat.particle_material=\"\"")
hfdib_app_test(washcoat_restart 2 "washcoat runs cannot be restarted yet" run ${WASHCOAT_CASE} -o @OUT@ --restart latest)
# A closed section's permeable skin: the carrier percolates through it (percolation diameter
# along z above 0) but only through pores finer than the slurry's d10 (2.1 um); a dense skin
# lets nothing through.
add_test(NAME app_synthwall_permeable_skin COMMAND bash -c "set -e; rm -rf ${OUT}/skin; mkdir -p ${OUT}/skin; \
  for s in dense porous; do \
    extra=''; if [ $s = porous ]; then extra='--skin-pore-size 2e-6'; fi; \
    ${HFDIB_BIN} synthwall -o ${OUT}/skin/$s.tif --section closed --voxels 48 48 48 --voxel-size 0.5e-6 \
      --porosity 0.5 --pore-size 8e-6 --thickness 20e-6 --channel 0 --large-pore 10e-6 --skin 4e-6 $extra; \
    ${HFDIB_BIN} ct2vdb ${OUT}/skin/$s.tif -o ${OUT}/skin/$s.vdb --voxel-size 0.5e-6 --report ${OUT}/skin/$s.json; done; \
  python3 -c \"import json,sys; d=json.load(open(sys.argv[1]))['pore_size_distribution']['percolation_diameter_m'][2]; p=json.load(open(sys.argv[2]))['pore_size_distribution']['percolation_diameter_m'][2]; print('percolation along z: dense', d, 'porous', p); assert d == 0 and 0 < p < 2.1e-6, (d, p)\" ${OUT}/skin/dense.json ${OUT}/skin/porous.json")
set_tests_properties(app_synthwall_permeable_skin PROPERTIES LABELS app TIMEOUT 120)
