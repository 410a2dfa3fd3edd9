# Performance targets are measured here, never in timed tests.
# Run: build/tests/benchmarks/bench_<module>
foreach(mod fem lumped cfd fit meshes pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_${mod}.cpp)
    microcomp_add_benchmark(NAME ${mod} SOURCES bench_${mod}.cpp LIBS microcomp::${mod})
  endif()
endforeach()
if(TARGET bench_pipeline)
  target_compile_definitions(bench_pipeline PRIVATE MICROCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             MICROCOMP_EXE="$<TARGET_FILE:microcomp>")
  add_dependencies(bench_pipeline microcomp)
endif()
# Design studies across MPI ranks (needs mpirun): 64 diaphragm + lumped points on 1 and 2 ranks.
if(MICROCOMP_HAVE_MPI AND MICROCOMP_BUILD_BENCHMARKS)
  microcomp_add_benchmark(NAME sweep SOURCES bench_sweep.cpp LIBS microcomp::pipeline_input)
  target_compile_definitions(bench_sweep PRIVATE MICROCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             MICROCOMP_EXE="$<TARGET_FILE:microcomp>"
                             MICROCOMP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(bench_sweep microcomp)
endif()
# The Python module's overhead on a loop of lumped solves (an embedded interpreter
# imports the module from the build tree).
if(MICROCOMP_HAVE_PYTHON AND Python_Development.Embed_FOUND AND MICROCOMP_BUILD_BENCHMARKS)
  microcomp_add_benchmark(NAME python SOURCES bench_python.cpp
                          LIBS microcomp::pipeline pybind11::embed)
  target_compile_definitions(bench_python PRIVATE
                             MICROCOMP_PYTHON_DIR="$<TARGET_FILE_DIR:microcomp_python>")
  add_dependencies(bench_python microcomp_python)
endif()
