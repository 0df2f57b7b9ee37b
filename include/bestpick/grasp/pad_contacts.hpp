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
/// +x pad touches the surface where x >= x_max − ε and the −x pad where x <= x_min + ε (DESIGN §4's rule, over the
/// pads' area instead of the line Ψ_g). Each triangle is clipped to the footprint and to the band; the corners of
/// the clipped polygons are the contacts, each with its triangle's outward normal. Every point of such a polygon
/// shares the normal and its wrench is a convex combination of the corners' (the wrench is affine in the point),
/// so the corners span the same grasp wrench space as the whole contact patch: q is exact for the patch.
/// Equal points with equal normals are merged; +x side first, each side in ascending triangle order. Empty when the
/// footprint holds no surface. `scratch` is reused between calls.
std::vector<Contact> ComputePadContacts(const mesh::TriangleBvh& bvh, const Eigen::Isometry3d& X_PG,
                                        const PadFootprint& pad, double epsilon, std::vector<int>& scratch);

}  // namespace bestpick::grasp
