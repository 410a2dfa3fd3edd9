// Closed forms of a straight bar of rectangular section (width w in the
// planform, thickness t through it), used by the valve arm models and as the
// references of the solid element.
//
// Saint-Venant torsion of a rectangle with sides a >= b (Timoshenko & Goodier,
// Theory of Elasticity, Sec. 109, from the series solution of the Prandtl
// stress function):
//   J = a b^3 [1/3 - (64 / pi^5) (b / a) sum_(n = 1, 3, 5, ...) tanh(n pi a / (2 b)) / n^5]
// -> a b^3 / 3 for a >> b (the thin strip), 0.1406 a^4 for a square. A
// Kirchhoff plate strip of width w has G w t^3 / 3 whatever w / t, which is the
// thin-strip limit with a = w; for w < t the long side is t and J ~ t w^3 / 3.
//
// Timoshenko shear coefficient of a rectangle (Cowper, J. Appl. Mech. 33, 1966):
//   kappa = 10 (1 + nu) / (12 + 11 nu)
#pragma once

namespace microcomp::fem {

/// Saint-Venant torsion constant J of a w x t rectangle, m^4 (series to round-off).
/// @throws InputError "width", "thickness" (<= 0)
double saint_venant_torsion_constant(double width, double thickness);

/// J / (w t^3 / 3): the torsion constant over the Kirchhoff plate strip's, in (0, 1].
double strip_torsion_ratio(double width, double thickness);

/// Cowper's shear coefficient of a rectangular section.
double rectangle_shear_coefficient(double poisson_ratio);

}  // namespace microcomp::fem
