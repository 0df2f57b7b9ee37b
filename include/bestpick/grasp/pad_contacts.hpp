#pragma once
/// \file
/// Contacts across the whole finger pad (beyond the paper): where a real parallel gripper touches the part.

#include <vector>

#include <Eigen/Geometry>

#include "bestpick/grasp/cross_section.hpp"
#include "bestpick/mesh/triangle_bvh.hpp"

namespace bestpick::grasp {

/// The space the closing fingers sweep, in the gripper frame g: |x| <= half_width (the open fingers' inner faces),
/// |y| <= half_pad_width (b/2) and z_min <= z <= z_max (the pads' extent along the approach: from the fingertip
/// z = +tip back to tip − L).
struct PadFootprint {
  double half_width = 0.04;
  double half_pad_width = 0.01;
  double z_min = -0.04;
  double z_max = 0.005;
};

/// The pad contact model: with x_min, x_max the extremes along x of the part's surface inside the footprint, the
/// +x pad touches the surface where x >= x_max − ε and the −x pad where x <= x_min + ε (the contact rule of
/// docs/concepts.md, "The offline stage: the grasp set", over the pads' area instead of the line Ψ_g). Each
/// triangle is clipped to the footprint and to the band: the union of the clipped polygons is the pad's contact
/// patch. The patch is split by its faces' normals into cones of 25° (in
/// triangle order, each face joining the first cone whose first normal is within 25° of its own), and each cone is
/// represented by its support points: its deepest point (the extreme along ±x) and its extremes in the four
/// diagonal directions y ± z of the pad's plane, each with the outward normal of the face it lies on. For a flat
/// patch that fills a rectangle of the pad's axes (a face pressed flat, a sheet's edge) these are its four corners,
/// which span its whole grasp wrench space (the wrench is affine in the point for a fixed normal); on a curved
/// patch the normals between are left out. The bound (5 contacts a cone) keeps q's cost that of a few contacts however
/// fine the mesh: a curved patch can hold hundreds of facets. Equal points with equal normals are merged; +x side
/// first. Empty when the footprint holds no surface. `scratch` is reused between calls.
std::vector<Contact> ComputePadContacts(const mesh::TriangleBvh& bvh, const Eigen::Isometry3d& X_PG,
                                        const PadFootprint& pad, double epsilon, std::vector<int>& scratch);

}  // namespace bestpick::grasp
