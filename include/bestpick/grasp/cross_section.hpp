#pragma once
/// \file
/// The planar cross-section of the part by Ψ_g and the contacts at its pinch extremes (see docs/concepts.md,
/// "The offline stage: the grasp set").

#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_bvh.hpp"

namespace bestpick::grasp {

/// One piece of the cross-section, clipped to Ψ_g: end points in the gripper plane (x, y) [m] and the outward unit
/// normal of the triangle it came from (part frame).
struct SectionSegment {
  Eigen::Vector2d a, b;
  Eigen::Vector3d normal_P;
  int triangle = -1;
};

/// A contact: a point on the part and its outward unit surface normal, both in the part frame, and the finger that
/// touches it (+1: the finger on the +x side of g, −1: the −x side).
struct Contact {
  Eigen::Vector3d point_P;
  Eigen::Vector3d normal_P;
  int side = 0;
};

/// Options of ComputeContacts().
struct ContactOptions {
  double epsilon = 0.003;  ///< ε, soft-finger tolerance [m], >= 0
  /// 0: contacts at the end points of the section pieces within ε of an extreme (the paper's rule). > 0: contacts
  /// sampled uniformly, `spacing` apart [m], along the in-tolerance part of each piece (beyond the paper: q then no
  /// longer depends on the mesh resolution).
  double spacing = 0.0;
  /// Only the contacts that span the grasp wrench space: with spacing > 0, the first and last sample of each piece.
  /// The samples between them share their normal and lie on the line through them, so their wrenches are convex
  /// combinations of the end samples' (the wrench is affine in the point): q is the same, for far less work.
  bool hull_only = false;
};

/// The cut of the part's triangles by the plane z = 0 of X_PG, clipped to |x| <= half_extents.x(),
/// |y| <= half_extents.y() (Ψ_g). Triangles lying in the plane contribute nothing (their neighbours outline them).
/// `scratch` is reused between calls to avoid allocation. The order is deterministic (ascending triangle index).
void ComputeCrossSection(const mesh::TriangleBvh& bvh, const Eigen::Isometry3d& X_PG,
                         const Eigen::Vector2d& half_extents, std::vector<SectionSegment>& out,
                         std::vector<int>& scratch);

/// The same cut restricted to the given triangles (no BVH): the reference the BVH query is checked and measured
/// against. `triangles` must be ascending for the same order as ComputeCrossSection().
void CutTriangles(const mesh::TriangleBvh& bvh, const std::vector<int>& triangles, const Eigen::Isometry3d& X_PG,
                  const Eigen::Vector2d& half_extents, std::vector<SectionSegment>& out);

/// The contacts of a section (docs/concepts.md, "The offline stage: the grasp set"): with x_min, x_max the
/// extremes of the section along x, the points with x >= x_max − ε touch the +x finger and those with
/// x <= x_min + ε the −x finger; equal points with equal normals are merged. Returns them +x side first, each side
/// in a deterministic order. Empty for an empty section.
std::vector<Contact> ComputeContacts(const std::vector<SectionSegment>& section, const Eigen::Isometry3d& X_PG,
                                     const ContactOptions& options = {});

/// The contacts whose wrenches span the grasp wrench space of `contacts`, for either contact model: of the contacts
/// with one normal (equal within 1e-12) that lie in one plane (within 1e-12 m; the plane model's all lie in Ψ_g), only
/// the corners of their convex hull in that plane. The wrench of a contact is affine in its point for a fixed normal,
/// so the others' wrenches are convex combinations of the corners': the hull, and q, are unchanged. Groups that are not
/// coplanar are kept whole. Deterministic; `out` is cleared first and returned.
const std::vector<Contact>& WrenchSpanningContacts(const std::vector<Contact>& contacts, std::vector<Contact>& out);

}  // namespace bestpick::grasp
