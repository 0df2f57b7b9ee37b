#pragma once
/// \file
/// Stable resting poses of a rigid part dropped on a horizontal plane, with their quasi-static probabilities
/// (Goldberg et al., "Part pose statistics: estimators and experiments", IEEE T-RA 15(5), 1999).

#include <vector>

#include <Eigen/Geometry>

#include "bestpick/mesh/triangle_mesh.hpp"

namespace bestpick::mesh {

/// Options of ComputeRestingPoses().
struct RestingPoseOptions {
  /// [rad], in [1e-6, 0.01]: hull triangles whose normals differ by at most this angle from a face's seed (its
  /// largest plane piece), and whose corners lie within 1e-6 × the part size (the diagonal of its bounding box) of
  /// the seed's plane, join that face when connected to it. Not below 1e-6: faces nearer to coplanar differ in com
  /// height only at rounding level, where toppling between them cannot be decided.
  double coplanar_angle = 1e-4;
};

/// One stable way for the part to lie on a plane.
struct RestingPose {
  /// Unit outward normal of the supporting convex-hull face, part frame: it points down into the plane.
  Eigen::Vector3d down_P;
  double height = 0;       ///< distance from the centre of mass to the plane [m]
  double probability = 0;  ///< quasi-static probability of coming to rest in this pose (all poses sum to 1)
  /// Distance from the com's projection onto the plane to the support polygon's boundary [m], > 0 (0 for a face
  /// the part balances on, the com over an edge to rounding: see ComputeRestingPoses()).
  double margin = 0;
  /// Corners of the support polygon (the hull face), part frame [m], counter-clockwise seen from outside (about
  /// down_P; clockwise seen from above the table), starting at the lexicographically smallest (x, y, z) corner.
  /// Collinear corners are dropped. All lie on the plane within about 1e-6 × the part size.
  std::vector<Eigen::Vector3d> support_P;
  /// The part lying on a table, frame T: z up, the plane is z = 0, the com lies on T's z axis at z = height.
  /// Rotation about z: T's x axis is the part's x axis projected onto the table, or its y axis when
  /// |down_P.x| >= 0.9 (the part's x axis is then nearly vertical).
  Eigen::Isometry3d X_TP = Eigen::Isometry3d::Identity();
};

/// Stable resting poses of a rigid part on a horizontal plane, from its convex hull and centre of mass, most
/// probable first.
///
/// Quasi-static model: the part lies on a face of its convex hull (coplanar hull triangles merged, see
/// RestingPoseOptions). A face is stable when the com's projection onto its plane lies strictly inside it (margin
/// > 1e-9 × the part size). A face's probability is the solid angle it subtends at the com over 4π (Van
/// Oosterom–Strackee per triangle; normalised by the sum over the hull so that the poses sum to 1 to rounding). An
/// unstable face passes its probability on by toppling: the part rolls over the face edge that the com projection
/// lies farthest beyond onto the hull face across that edge, and so on until a stable face is reached (the com
/// height strictly decreases at each roll). A roll goes only to a lower face, so that every chain ends even
/// where rounding and merged near-coplanar faces would let two faces roll onto each other (the com over their
/// edge): the face such a chain stops on counts as a pose of margin 0. Only the faces chains end on are returned.
///
/// Order: probability descending; probabilities equal within 1e-9 are ordered by down_P, comparing z, then y,
/// then x (each rounded to 1e-9), smallest first, so that lying on the part's −z face comes first among equals.
/// The result depends only on the geometry: not on the vertex or triangle order (up to rounding), nor on the
/// mesh's orientation (only its vertices are used), nor on the thread count.
///
/// \param mesh the part, part frame [m]; only the vertices its triangles use matter
/// \param center_of_mass part frame [m], strictly inside the convex hull (see CenterOfMass() in mass_properties.hpp)
/// \throws InputError for a mesh without triangles, a flat part (a convex hull without volume), a non-finite or
///         outside centre of mass, or a coplanar angle outside [1e-6, 0.01]
std::vector<RestingPose> ComputeRestingPoses(const TriangleMesh& mesh, const Eigen::Vector3d& center_of_mass,
                                             const RestingPoseOptions& options = {});

}  // namespace bestpick::mesh
