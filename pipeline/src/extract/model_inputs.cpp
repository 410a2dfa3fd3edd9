#include "model_inputs.hpp"

namespace microcomp::pipeline {

fem::Laminate laminate_of(const Device& device) {
  fem::Laminate lam;
  lam.outer_radius = device.diaphragm.plate_radius();
  lam.edge = device.diaphragm.edge;
  if (lam.edge == EdgeCondition::elastic)
    lam.edge_rotational_stiffness = device.diaphragm.edge_rotational_stiffness;
  for (const Layer& l : device.diaphragm.layers) {
    fem::AnnularLayer f;
    f.name = l.name;
    f.youngs_modulus = l.material.youngs_modulus;
    f.poisson_ratio = l.material.poisson_ratio;
    f.density = l.material.density;
    f.thickness = l.thickness;
    f.r_inner = 0.0;
    f.r_outer = l.radius;
    f.piezoelectric = l.piezo;
    if (l.piezo) {
      f.d31 = l.material.d31;
      f.permittivity = l.material.permittivity;
    }
    lam.layers.push_back(std::move(f));
  }
  return lam;
}

fem::Face opposing_face() { return fem::Face::top; }

}  // namespace microcomp::pipeline
