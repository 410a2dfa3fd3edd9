microcomp_add_test(NAME pipeline_units SOURCES test_units.cpp LIBS microcomp::pipeline_input LABELS unit)
microcomp_add_test(NAME pipeline_device SOURCES test_device.cpp LIBS microcomp::pipeline_input LABELS unit)
microcomp_add_test(NAME pipeline_results SOURCES test_results.cpp LIBS microcomp::pipeline LABELS unit)
microcomp_add_test(NAME pipeline_output SOURCES test_output.cpp LIBS microcomp::pipeline LABELS unit)
microcomp_add_test(NAME pipeline_validation SOURCES test_validation.cpp
                   LIBS microcomp::pipeline LABELS validation)
microcomp_add_test(NAME pipeline_cli SOURCES test_cli.cpp LIBS microcomp::pipeline LABELS unit)
microcomp_add_test(NAME pipeline_cli_validate SOURCES test_cli_validate.cpp LIBS microcomp::pipeline
                   LABELS validation slow)
microcomp_add_test(NAME pipeline_cli_output SOURCES test_cli_output.cpp LIBS microcomp::pipeline
                   LABELS unit)
# Every command on a disk too small for its result, at several sizes (~1 min).
microcomp_add_test(NAME pipeline_cli_full_disk SOURCES test_cli_full_disk.cpp
                   LIBS microcomp::pipeline LABELS slow)
# One chain: extract, simulate and fit performance on one model (~30 s); the
# chain from the command line (~30 s).
microcomp_add_test(NAME pipeline_chain SOURCES test_chain.cpp LIBS microcomp::pipeline
                   LABELS slow)
microcomp_add_test(NAME pipeline_cli_chain SOURCES test_cli_chain.cpp LIBS microcomp::pipeline
                   LABELS slow)
# Progress read back from a pseudo terminal: a four-point Navier-Stokes table (~5 s).
microcomp_add_test(NAME pipeline_cli_progress SOURCES test_cli_progress.cpp
                   LIBS microcomp::pipeline LABELS unit)
# A device with no periodic state: the diagnosis and the early stop (~16 s).
microcomp_add_test(NAME pipeline_cli_aperiodic SOURCES test_cli_aperiodic.cpp
                   LIBS microcomp::pipeline LABELS slow)
# Design studies: paths, study files, sampling, and `microcomp sweep` end to end
# (a modulus Monte Carlo, 100 points with 5 bad, 1 vs 2 threads, kill and resume; ~2 min).
microcomp_add_test(NAME pipeline_sweep SOURCES test_sweep.cpp
                   LIBS microcomp::pipeline SQLite::SQLite3 fmt::fmt LABELS slow)
if(MICROCOMP_HAVE_MPI)  # the 2-rank mpirun test
  target_compile_definitions(test_pipeline_sweep PRIVATE MICROCOMP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# microcomp design: stage counts, design files, and the search on a fast device (~30 s).
microcomp_add_test(NAME pipeline_design SOURCES test_design.cpp
                   LIBS microcomp::pipeline yaml-cpp LABELS slow)
foreach(t test_pipeline_cli test_pipeline_cli_aperiodic test_pipeline_sweep test_pipeline_design test_pipeline_cli_validate test_pipeline_cli_output test_pipeline_cli_progress
          test_pipeline_cli_full_disk test_pipeline_cli_chain)
  target_compile_definitions(${t} PRIVATE MICROCOMP_EXE="$<TARGET_FILE:microcomp>")
  add_dependencies(${t} microcomp)
endforeach()
microcomp_add_test(NAME pipeline_fit_command SOURCES test_fit_command.cpp
                   LIBS microcomp::pipeline fmt::fmt LABELS unit)
# The lumped calibration behind `microcomp fit performance`: tens of seconds.
microcomp_add_test(NAME pipeline_fit_performance SOURCES ../fit/test_fit_performance.cpp
                   LIBS microcomp::pipeline fmt::fmt LABELS slow)
# The default valve's plate FE + film as extract couples them; the ring-down study (~20 s).
microcomp_add_test(NAME pipeline_valve_dynamics SOURCES test_valve_dynamics.cpp
                   LIBS microcomp::pipeline LABELS validation slow)
microcomp_add_test(NAME pipeline_loss_factor_table SOURCES test_loss_factor_table.cpp
                   LIBS microcomp::pipeline LABELS validation slow)
# One hostile input of each class that once crashed, hung or misreported (~5 s).
add_test(NAME pipeline.hostile_inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_inputs.sh $<TARGET_FILE:microcomp>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile-inputs)
set_tests_properties(pipeline.hostile_inputs PROPERTIES LABELS unit TIMEOUT 300)
# Seeded random mutations of the built-in device (values, numbers, units, keys, lines,
# junk, truncation, bytes), each through extract's input side and the structural
# stages: exit 0 with finite results, or a located exit 2, or exit 3 (~15 s).
add_test(NAME pipeline.mutated_devices
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutate_devices.py
                 --exe $<TARGET_FILE:microcomp>
                 --base ${PROJECT_SOURCE_DIR}/validation/devices/le-single-stage.yaml
                 --work ${CMAKE_CURRENT_BINARY_DIR}/mutated-devices --count 60 --seed 1 --fast
                 --skip navier-stokes --skip valve-fluid-structure --skip lumped)
set_tests_properties(pipeline.mutated_devices PROPERTIES LABELS unit TIMEOUT 300)
