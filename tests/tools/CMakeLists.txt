rall_add_test(test_tools
  test_report_check.cpp
  test_tracking_table.cpp
  test_table_document.cpp
  test_provenance.cpp
  LIBS rall_tools_lib)

# The report blocks of rall track (its source is the rall executable's own).
rall_add_test(test_track_diagnostics test_track_diagnostics.cpp
  ${CMAKE_SOURCE_DIR}/tools/commands/track_diagnostics.cpp LIBS rall_tools_lib rall_core_nn)
target_include_directories(test_track_diagnostics PRIVATE ${CMAKE_SOURCE_DIR}/tools)

# The RO table regenerated from the release data and checked against the committed baseline.
add_test(NAME ro_table_regression
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ro_regression.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ro_regression)
set_tests_properties(ro_table_regression PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The simulator's look against the real radar samples, with its thresholds (exit 3 when missed).
add_test(NAME sim_vs_real_regression
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_vs_real.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sim_vs_real)
set_tests_properties(sim_vs_real_regression PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The README's main job, shortened: world, simulated radar, localization, report and pictures;
# the localization's ATE against results/baselines/demo_track.json (+-0.3 m, +-0.3 deg).
add_test(NAME demo_smoke
         COMMAND bash -c "$<TARGET_FILE:rall> demo --frames 300 --out ${CMAKE_BINARY_DIR}/demo_smoke && test -s ${CMAKE_BINARY_DIR}/demo_smoke/report.json && test -s ${CMAKE_BINARY_DIR}/demo_smoke/demo.png && grep -q '\"radar_source\": \"simulated\"' ${CMAKE_BINARY_DIR}/demo_smoke/report.json && grep -q '\"tracking\"' ${CMAKE_BINARY_DIR}/demo_smoke/report.json && test -s ${CMAKE_BINARY_DIR}/demo_smoke/track/report.json && test -s ${CMAKE_BINARY_DIR}/demo_smoke/track/track.png && $<TARGET_FILE:rall> check --baseline ${CMAKE_SOURCE_DIR}/results/baselines/demo_track.json --report ${CMAKE_BINARY_DIR}/demo_smoke/track/report.json --rel-tol 0 --abs-tol 0.3")
# Alone: its torch threads beside another test's oversubscribe the 2 cores many times over.
set_tests_properties(demo_smoke PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# rall dataset init + rall odometry on the real RobotCar sample.
add_test(NAME odometry_cli_real_sample
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/odometry_cli.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_BINARY_DIR}/odometry_cli)
set_tests_properties(odometry_cli_real_sample PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# rall train / track / search / table tracking on a small generated world.
add_test(NAME localization_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/localization_cli.sh $<TARGET_FILE:rall>
                 ${CMAKE_BINARY_DIR}/localization_cli)
set_tests_properties(localization_cli PROPERTIES TIMEOUT 900)

# rall track --fault blank|noise|drop and --kidnap-frame with the committed quick model: the
# track comes back within 1 m within 30 frames; malformed fault specs exit 2.
add_test(NAME track_faults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_faults.sh $<TARGET_FILE:rall>
                 ${CMAKE_BINARY_DIR}/track_faults
                 ${PROJECT_SOURCE_DIR}/results/models/quick-l12-l3/model.safetensors)
set_tests_properties(track_faults PROPERTIES TIMEOUT 900)

# rall train on the real RobotCar sample (a sequence from rall dataset init): the real path of
# training keeps working.
add_test(NAME train_real_sample
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_real.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/train_real)
set_tests_properties(train_real_sample PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# rall table real with the committed model: the real-radar figures against their baseline.
add_test(NAME real_radar_regression
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/real_radar.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/real_radar)
set_tests_properties(real_radar_regression PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# kill -9 during rall simulate, rall train and rall track, rerun: the uninterrupted run's bytes.
add_test(NAME kill_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh $<TARGET_FILE:rall>
                 ${CMAKE_BINARY_DIR}/kill_resume)
set_tests_properties(kill_resume PROPERTIES TIMEOUT 300)

# rall evaluate / convert on RobotCar radar_odometry.csv and MulRan global_pose.csv.
add_test(NAME dataset_pose_files
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dataset_pose_files.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_BINARY_DIR}/dataset_pose_files)
set_tests_properties(dataset_pose_files PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# rall reproduce plan: profiles, stages, the finished-job rule, Slurm scripts.
rall_add_test(test_reproduce test_reproduce_plan.cpp test_paper_tables.cpp LIBS rall_tools_lib)

# The smoke profile end to end through GNU parallel, its figures against their baseline.
add_test(NAME reproduce_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_smoke.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/reproduce_smoke)
set_tests_properties(reproduce_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# The same profile through a real one-node Slurm (scripts/slurm_local.sh); needs root.
add_test(NAME slurm_smoke
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_smoke.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/slurm_smoke)
set_tests_properties(slurm_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# The committed paper tables regenerate from the committed run reports.
add_test(NAME paper_tables_regression
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_tables.sh $<TARGET_FILE:rall>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/paper_tables)
set_tests_properties(paper_tables_regression PROPERTIES TIMEOUT 300)

# --version, the exit-code classes and the progress convention of the command line.
add_test(NAME cli_conventions
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_conventions.sh $<TARGET_FILE:rall>
                 ${CMAKE_BINARY_DIR}/cli_conventions)
set_tests_properties(cli_conventions PROPERTIES TIMEOUT 120)

# cmake --install to a temporary prefix; the installed rall evaluates and runs the demo from
# another folder, with its installed model.
add_test(NAME install_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_BINARY_DIR}/install_test)
set_tests_properties(install_prefix PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The libFuzzer targets (tests/fuzz), built with clang + ASan + UBSan in their own folder and run
# for a few seconds each from the real fixtures' seeds: any crash or sanitizer report fails.
add_test(NAME fuzz_smoke
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/run_fuzz.sh ${CMAKE_BINARY_DIR}/fuzz_smoke 10s
                 ${RALL_SHARED_DATA_DIR})
set_tests_properties(fuzz_smoke PROPERTIES TIMEOUT 1500)
