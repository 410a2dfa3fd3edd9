# pipeline: device files, the extract/validate commands, results folders.
# Depends on every module; the only module that reads or writes files.

# Reference data and device files compiled into the program.
file(GLOB MICROCOMP_EMBEDDED RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/validation/data/*.csv
     ${PROJECT_SOURCE_DIR}/validation/devices/*.yaml)
list(TRANSFORM MICROCOMP_EMBEDDED PREPEND "${PROJECT_SOURCE_DIR}/" OUTPUT_VARIABLE embedded_abs)
set(embedded_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
list(JOIN MICROCOMP_EMBEDDED "|" embedded_joined)
add_custom_command(OUTPUT ${embedded_cpp}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_ROOT=${PROJECT_SOURCE_DIR} -DOUTPUT=${embedded_cpp}
          "-DFILES=${embedded_joined}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${embedded_abs} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding validation data and device files" VERBATIM)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/microcomp/pipeline/version.hpp)

# The input half: device files, units, CSV tables and materials, read and
# checked before any solver runs. Its own library so the sanitizer and fuzzing
# builds (tests/fuzz) compile it without the solvers it feeds.
microcomp_add_module(NAME pipeline_input
  SOURCES
    src/units.cpp
    src/materials.cpp
    src/device.cpp
    src/csv.cpp
    src/suggest.cpp
    src/input_file.cpp
    ${embedded_cpp}
  PUBLIC_DEPS microcomp::core microcomp::physics microcomp::meshes microcomp::fem microcomp::lumped
  PRIVATE_DEPS yaml-cpp fmt::fmt)

microcomp_add_module(NAME pipeline
  SOURCES
    src/results.cpp
    src/output.cpp
    src/progress.cpp
    src/plot.cpp
    src/validation.cpp
    src/simulate.cpp
    src/fit_command.cpp
    src/study.cpp
    src/study_store.cpp
    src/sweep.cpp
    src/design.cpp
    src/uncertainty.cpp
    src/sweep_mpi.cpp
    src/sensitivity.cpp
    src/planform_meshes.cpp
    src/validation/theory_cases.cpp
    src/validation/gap_flow_cases.cpp
    src/validation/diaphragm_cases.cpp
    src/validation/lumped_cases.cpp
    src/validation/dynamic_cases.cpp
    src/validation/valve_cases.cpp
    src/extract/extract.cpp
    src/extract/theory_stage.cpp
    src/extract/valve_flow_stage.cpp
    src/extract/valve_plate_stage.cpp
    src/extract/valve_fsi_stage.cpp
    src/extract/valve_coupling.cpp
    src/extract/diaphragm_stage.cpp
    src/extract/performance_stage.cpp
    src/extract/loss_factor_stage.cpp
    src/loss_factors.cpp
    src/extract/model_inputs.cpp
    src/extract/lumped_inputs.cpp
    src/extract/valve_names.cpp
  PUBLIC_DEPS microcomp::pipeline_input microcomp::core microcomp::physics microcomp::meshes microcomp::fem microcomp::cfd microcomp::fit
              microcomp::lumped nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp fmt::fmt OpenSSL::Crypto SQLite::SQLite3 NLopt::nlopt OpenMP::OpenMP_CXX)
if(MICROCOMP_HAVE_MPI)
  target_link_libraries(microcomp_pipeline PRIVATE MPI::MPI_CXX)
  target_compile_definitions(microcomp_pipeline PRIVATE MICROCOMP_HAVE_MPI)
endif()
target_include_directories(microcomp_pipeline PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/microcomp/pipeline/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/microcomp/pipeline)

add_executable(microcomp app/main.cpp)
set_target_properties(microcomp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# glog: Ceres logs through it (the program silences it; fits report in their results).
target_link_libraries(microcomp PRIVATE microcomp::pipeline CLI11::CLI11 fmt::fmt glog::glog)
microcomp_set_warnings(microcomp)
install(TARGETS microcomp EXPORT microcompTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
