microcomp_add_test(NAME pipeline_units SOURCES test_units.cpp LIBS microcomp::pipeline LABELS unit)
microcomp_add_test(NAME pipeline_device SOURCES test_device.cpp LIBS microcomp::pipeline LABELS unit)
microcomp_add_test(NAME pipeline_results SOURCES test_results.cpp LIBS microcomp::pipeline LABELS unit)
microcomp_add_test(NAME pipeline_validation SOURCES test_validation.cpp
                   LIBS microcomp::pipeline LABELS validation)
microcomp_add_test(NAME pipeline_cli SOURCES test_cli.cpp LIBS microcomp::pipeline LABELS unit)
target_compile_definitions(test_pipeline_cli PRIVATE MICROCOMP_EXE="$<TARGET_FILE:microcomp>")
add_dependencies(test_pipeline_cli microcomp)
microcomp_add_test(NAME pipeline_fit_command SOURCES test_fit_command.cpp
                   LIBS microcomp::pipeline fmt::fmt LABELS unit)
# The lumped calibration behind `microcomp fit performance`: tens of seconds.
microcomp_add_test(NAME pipeline_fit_performance SOURCES ../fit/test_fit_performance.cpp
                   LIBS microcomp::pipeline fmt::fmt LABELS slow)
