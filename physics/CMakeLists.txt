# physics: the gas and the closed forms of the radial valve gap that fem, cfd,
# fit and lumped all use. Header-only, templates on the scalar, so the fits
# evaluate the same expressions with ceres::Jet that the solvers evaluate with
# double.
microcomp_add_module(NAME physics PUBLIC_DEPS microcomp::core)
