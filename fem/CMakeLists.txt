# fem: laminate plates. CLPT closed form, axisymmetric plate FE (CHOLMOD solve,
# Spectra modes), harmonic response, stroke coefficients; planform (DKT + LST
# triangle) plates and the tethered valve plate. Spectra and CHOLMOD
# stay private: the public headers need only Eigen and the standard library.
microcomp_add_module(NAME fem
  SOURCES
    src/laminate.cpp
    src/stroke.cpp
    src/clpt.cpp
    src/axisymmetric_plate.cpp
    src/shift_invert_modes.cpp
    src/planform_plate.cpp
    src/extruded_solid.cpp
    src/bar_section.cpp
    src/valve_plate.cpp
  PUBLIC_DEPS microcomp::meshes microcomp::core Eigen3::Eigen
  PRIVATE_DEPS SuiteSparse::cholmod Spectra::Spectra)
