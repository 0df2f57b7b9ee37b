// Bindings of the grasp module: the sampling grid (its poses, for grasps chosen on it) and its limit.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bestpick/core/error.hpp"
#include "bestpick/grasp/sampling_grid.hpp"
#include "bindings.hpp"

namespace py = pybind11;

namespace bestpick::python {

namespace {

grasp::GridIndex CheckedIndex(const grasp::SamplingGrid& grid, int segment, int m, int k, int j) {
  if (segment < 0 || segment >= grid.num_segments())
    throw InputError("segment: expected 0.." + std::to_string(grid.num_segments() - 1) + ", got " +
                     std::to_string(segment));
  if (m < 0 || m >= grid.num_positions(segment))
    throw InputError("m: expected 0.." + std::to_string(grid.num_positions(segment) - 1) + " on segment " +
                     std::to_string(segment) + ", got " + std::to_string(m));
  if (k < 0 || k >= grid.n_theta())
    throw InputError("k: expected 0.." + std::to_string(grid.n_theta() - 1) + ", got " + std::to_string(k));
  if (j < 0 || j >= grid.n_phi())
    throw InputError("j: expected 0.." + std::to_string(grid.n_phi() - 1) + ", got " + std::to_string(j));
  return {segment, m, k, j};
}

}  // namespace

void DefineGrasp(py::module_& m) {
  m.attr("MAX_GRID_SAMPLES") = grasp::kMaxGridSamples;
  py::class_<grasp::SamplingGrid>(m, "SamplingGrid",
                                  "The (d, θ, φ) sampling grid along a wire-frame, closed under the mirror twin "
                                  "(docs/any-part.md, \"The sampling grid and its mirror twins\"); the grid of a "
                                  "grasp set is SamplingGrid(wireframe, "
                                  "parameters['step'], parameters['delta_theta']).")
      .def(py::init<const mesh::Wireframe&, double, double>(), py::arg("wireframe"), py::arg("step"),
           py::arg("angle_step"), "step Δd [m] > 0; angle_step the nominal Δ [rad] in (0, π].")
      .def_property_readonly("num_segments", &grasp::SamplingGrid::num_segments)
      .def("num_positions", &grasp::SamplingGrid::num_positions, py::arg("segment"),
           "Positions m = 0 .. num_positions − 1 along a segment.")
      .def_property_readonly("n_theta", &grasp::SamplingGrid::n_theta)
      .def_property_readonly("n_phi", &grasp::SamplingGrid::n_phi)
      .def_property_readonly("step", &grasp::SamplingGrid::step)
      .def_property_readonly("delta_theta", &grasp::SamplingGrid::delta_theta)
      .def_property_readonly("delta_phi", &grasp::SamplingGrid::delta_phi)
      .def_property_readonly("num_samples", &grasp::SamplingGrid::num_samples)
      .def(
          "pose",
          [](const grasp::SamplingGrid& grid, int segment, int m, int k, int j) -> Eigen::Matrix4d {
            return grid.Pose(CheckedIndex(grid, segment, m, k, j)).matrix();
          },
          py::arg("segment"), py::arg("m"), py::arg("k"), py::arg("j"), "pHg of sample (segment, m, k, j), 4 x 4.")
      .def(
          "poses",
          [](const grasp::SamplingGrid& grid) {
            const std::int64_t n = grid.num_samples();
            py::array_t<double> poses({static_cast<py::ssize_t>(n), py::ssize_t{4}, py::ssize_t{4}});
            py::array_t<int> indices({static_cast<py::ssize_t>(n), py::ssize_t{4}});
            auto p = poses.mutable_unchecked<3>();
            auto q = indices.mutable_unchecked<2>();
            for (std::int64_t i = 0; i < n; ++i) {
              const grasp::GridIndex index = grid.Index(i);
              const Eigen::Matrix4d pose = grid.Pose(index).matrix();
              for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) p(i, r, c) = pose(r, c);
              q(i, 0) = index.segment;
              q(i, 1) = index.m;
              q(i, 2) = index.k;
              q(i, 3) = index.j;
            }
            return py::make_tuple(poses, indices);
          },
          "(poses n x 4 x 4, indices n x 4 (segment, m, k, j)) of every sample, in the grid's order.");
}

}  // namespace bestpick::python
