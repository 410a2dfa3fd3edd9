# microcomp_add_module(NAME <mod> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
#
# One library per module: target microcomp_<mod>, alias microcomp::<mod>,
# public headers under <mod>/include/microcomp/<mod>/. The link lines are the
# dependency rules of docs/architecture.md: a module links only what it may use, so a
# forbidden #include fails to compile.
function(microcomp_add_module)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target microcomp_${ARG_NAME})
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(microcomp::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME}
                                             OUTPUT_NAME microcomp_${ARG_NAME})
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} ${scope} cxx_std_20)
  if(ARG_PUBLIC_DEPS)
    target_link_libraries(${target} ${scope} ${ARG_PUBLIC_DEPS})
  endif()
  if(ARG_PRIVATE_DEPS)
    target_link_libraries(${target} PRIVATE ${ARG_PRIVATE_DEPS})
  endif()
  if(ARG_SOURCES)
    microcomp_set_warnings(${target})
  endif()
  install(TARGETS ${target} EXPORT microcompTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

function(microcomp_set_warnings target)
  # -Wno-restrict: g++ 12 reports false -Wrestrict positives inside
  # std::string concatenation at -O2/-O3 (GCC bug 105651).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                         $<$<BOOL:${MICROCOMP_WERROR}>:-Werror>)
endfunction()
