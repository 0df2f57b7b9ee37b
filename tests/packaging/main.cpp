// Uses the installed headers and library: builds the default gripper, a unit cube mesh and its mass properties.
#include <cmath>
#include <iostream>

#include <bestpick/core/error.hpp>
#include <bestpick/gripper/gripper.hpp>
#include <bestpick/mesh/mass_properties.hpp>
#include <bestpick/mesh/triangle_mesh.hpp>

int main() {
  bestpick::mesh::Vertices v(8, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  bestpick::mesh::Faces f(12, 3);
  f << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7;
  const auto props = bestpick::mesh::ComputeMassProperties(bestpick::mesh::TriangleMesh(v, f));
  const auto gripper = bestpick::gripper::Gripper::Default();
  std::cout << "volume " << props.volume << " opening " << gripper.opening() << "\n";
  try {
    bestpick::gripper::Clearance::Level(7);
    return 1;
  } catch (const bestpick::InputError&) {
  }
  return std::abs(props.volume - 1.0) < 1e-12 && gripper.opening() == 0.08 ? 0 : 1;
}
