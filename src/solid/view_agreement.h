// Internal to src/solid/: whether posed views agree on the planes they
// share (no CGAL: decisions with a tolerance, made before the exact
// intersection). A view whose pose is off (or whose camera is) puts the
// faces it shares with the others off their planes by more than its noise.
#ifndef RANGEBREP_SOLID_VIEW_AGREEMENT_H_
#define RANGEBREP_SOLID_VIEW_AGREEMENT_H_

#include <Eigen/Core>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/io.h"

namespace rangebrep::solid {

// One view's face in the world frame.
struct WorldFace {
  int view = 0;
  int face = 0;                                        // of its B-rep
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, outward
  double d = 0.0;                                      // normal . X + d = 0
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of its outer loop
  double area = 0.0;
  double noise = 0.0;  // its points' RMS distance from its plane
};

// Every face of every view (B-rep and camera-to-world pose).
std::vector<WorldFace> WorldFaces(const std::vector<const BRep*>& breps,
                                  const std::vector<PosedView>& poses);

struct AgreementOptions {
  // Faces of two views are taken for one face where their normals are
  // within max_angle_deg, each one's centroid is within max_offset_share of
  // the smaller one's size (the square root of its area) of the other's
  // plane, and their centroids are closer along the plane than their sizes.
  double max_angle_deg = 10.0;
  double max_offset_share = 0.15;
  // A view disagrees where the median, over the faces it shares, of their
  // centroids' distances from the other views' planes is above this many
  // times their noise (sqrt(noise_a^2 + noise_b^2)).
  double disagreement_sigmas = 1.0;
};

struct ViewAgreement {
  int shared_faces = 0;      // pairs of its faces with other views' faces
  double offset_sigmas = 0;  // the median distance, in noise units
  bool disagrees = false;
};

// Views are judged worst first: the view furthest off is found to
// disagree, its pairs are set aside, and the others are judged again, so
// one bad view does not make the views it overlaps look bad. A view is
// only found to disagree while more views agree than not (two views that
// disagree cannot say which is wrong).
std::vector<ViewAgreement> JudgeAgreement(const std::vector<WorldFace>& faces,
                                          int views,
                                          const AgreementOptions& options);

// The views with a face among faces that lies on the polygon of corners
// (world frame, CCW seen from outside): its normal within max_angle_deg of
// the polygon's, its centroid within three times its noise plus 5% of its
// size of the polygon's plane and, along the plane, inside the polygon.
std::vector<int> ViewsOnPolygon(const std::vector<WorldFace>& faces,
                                const std::vector<Eigen::Vector3d>& corners,
                                double max_angle_deg);

// The views whose support face among supports (floors, normals up out of
// them) the polygon closes an object on: normals opposite within
// max_angle_deg, and the polygon's centroid within three times the
// support's noise plus 5% of the polygon's size of the support's plane.
std::vector<int> SupportsUnderPolygon(
    const std::vector<WorldFace>& supports,
    const std::vector<Eigen::Vector3d>& corners, double max_angle_deg);

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_VIEW_AGREEMENT_H_
