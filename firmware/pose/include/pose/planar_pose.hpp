#pragma once
/// @file planar_pose.hpp
/// Closed-form planar pose from four coplanar points (Hung, Yeh, Harwood 1985, "Passive ranging to known planar
/// point sets"), and the second ("flipped") hypothesis of a planar pose. Scalar-generic; see pose_math.hpp for the
/// conventions and ranges.
///
/// The method (derived here from the paper's idea, not from code):
/// 1. In the model plane, write the fourth point in the affine basis of the other three:
///      Q3 = a0 Q0 + a1 Q1 + a2 Q2,   a0 + a1 + a2 = 1,
///    from Q3 - Q0 = a1 (Q1 - Q0) + a2 (Q2 - Q0) (a 2x2 solve). For the rectangle P0..P3: (a0, a1, a2) = (1, -1, 1).
/// 2. A rigid motion keeps affine combinations, so in the camera frame P3 = a0 P0 + a1 P1 + a2 P2 too. Each point
///    lies on its viewing ray, P_i = d_i m_i with m_i = (x_i, y_i, 1) its normalised image point and d_i its depth.
///    Fixing d3 = 1 gives three linear equations for the relative depths:
///      [a0 m0 | a1 m1 | a2 m2] (d0, d1, d2)^T = m3,
///    solved by Cramer's rule (triple products). All depths must come out positive (in front of the camera).
/// 3. The overall scale s follows from the model's size: s = sqrt(sum_{i<j} |Q_i - Q_j|^2) /
///    sqrt(sum_{i<j} |d_i m_i - d_j m_j|^2) (least squares over the six pairwise distances, in ratio form).
/// 4. With the four camera-frame points P_i = s d_i m_i, the first two columns of R are the least-squares linear
///    map from the centred model points to the centred camera points, [r1 r2] ~ C M^-1 (C the 3x2 cross
///    covariance, M the 2x2 model scatter, model coordinates normalised by the model's size so M is O(1));
///    they are made orthonormal symmetrically, r3 = r1 x r2, and t = mean(P) - R mean(Q).
/// The four points must not include three colinear ones (degenerate model or image): reported as failure.
#include <array>

#include "pose/pose_math.hpp"

namespace arreg::pose {

/// Hung-Yeh-Harwood pose of the four model corners `modelMm` (plane z = 0) seen at normalised image points
/// `imageNorm`. False on a degenerate configuration or a point behind the camera; `out` is then untouched.
template <typename S>
bool hungYehHarwood(const std::array<Vec2<S>, 4>& modelMm, const std::array<Vec2<S>, 4>& imageNorm, Pose<S>& out) {
  // Model size first: every model quantity below is centred and divided by it, so squares stay O(1).
  Vec2<S> qMean = (modelMm[0] + modelMm[1] + modelMm[2] + modelMm[3]) / S(4);
  S modelPairs = S(0);
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) modelPairs += (modelMm[i] - modelMm[j]).squaredNorm();
  const S modelSize = sqrtOf(modelPairs);  // mm; six squared distances of < 1e7 mm^2 each
  if (!(modelSize > S(0))) return false;
  std::array<Vec2<S>, 4> q;
  const S invSize = S(1) / modelSize;  // one division; multiplying keeps ~1e-7 relative, ample for a start pose
  for (int i = 0; i < 4; ++i) q[i] = (modelMm[i] - qMean) * invSize;

  // Step 1: affine coordinates of Q3 in the basis (Q0, Q1, Q2).
  const Vec2<S> e1 = q[1] - q[0], e2 = q[2] - q[0], e3 = q[3] - q[0];
  const S det2 = e1.x() * e2.y() - e1.y() * e2.x();
  if (absOf<S>(det2) < ratio<S>(1, 1 << 16)) return false;  // three model corners (nearly) colinear
  const S a1 = (e3.x() * e2.y() - e3.y() * e2.x()) / det2;
  const S a2 = (e1.x() * e3.y() - e1.y() * e3.x()) / det2;
  const S a0 = S(1) - a1 - a2;

  // Step 2: relative depths by Cramer's rule.
  std::array<Vec3<S>, 4> m;
  for (int i = 0; i < 4; ++i) m[i] = Vec3<S>(imageNorm[i].x(), imageNorm[i].y(), S(1));
  const Vec3<S> c0 = m[0] * a0, c1 = m[1] * a1, c2 = m[2] * a2;
  const Vec3<S> c12 = c1.cross(c2);
  const S det3 = c0.dot(c12);
  if (absOf<S>(det3) < ratio<S>(1, 1 << 28)) return false;  // image points (nearly) colinear
  const S invDet3 = S(1) / det3;
  std::array<S, 4> depth = {m[3].dot(c12) * invDet3, c0.dot(m[3].cross(c2)) * invDet3, c0.dot(c1.cross(m[3])) * invDet3,
                            S(1)};
  for (const S& d : depth)
    if (!(d > S(0))) return false;

  // Step 3: scale from the pairwise distances.
  std::array<Vec3<S>, 4> p;
  for (int i = 0; i < 4; ++i) p[i] = m[i] * depth[i];
  S imagePairs = S(0);
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) imagePairs += (p[i] - p[j]).squaredNorm();
  const S scale = modelSize / sqrtOf(imagePairs);  // mm per unit of relative depth
  for (auto& pi : p) pi *= scale;

  // Step 4: rotation and translation from the 3-D points (centred; model normalised).
  const Vec3<S> pMean = (p[0] + p[1] + p[2] + p[3]) / S(4);
  Eigen::Matrix<S, 3, 2> cross = Eigen::Matrix<S, 3, 2>::Zero();
  Eigen::Matrix<S, 2, 2> scatter = Eigen::Matrix<S, 2, 2>::Zero();
  for (int i = 0; i < 4; ++i) {
    cross += (p[i] - pMean) * q[i].transpose();
    scatter += q[i] * q[i].transpose();
  }
  const S detM = scatter.determinant();
  if (!(detM > S(0))) return false;
  Eigen::Matrix<S, 2, 2> scatterInv;
  scatterInv << scatter(1, 1), -scatter(0, 1), -scatter(1, 0), scatter(0, 0);
  const Eigen::Matrix<S, 3, 2> cols = (cross * scatterInv) * (S(1) / detM);  // = modelSize * [r1 r2] for exact data
  out.R = rotationFromColumns<S>(cols.col(0), cols.col(1));
  out.t = pMean - out.R.template leftCols<2>() * qMean;
  return true;
}

/// The other planar-pose hypothesis: the plane normal reflected about the line of sight to the target centre
/// (a rotation by the angle between the two normals about an axis through the centre, perpendicular to the line
/// of sight), the centre kept where it is. Both poses project the target to nearly the same image when it is
/// small or seen face-on; refinement then settles which fits better. `modelCentreMm` is a point of the target
/// plane (z = 0), e.g. the corners' centroid. False when the normal is perpendicular to the line of sight
/// (seen edge-on: no distinct second hypothesis).
template <typename S>
bool flipHypothesis(const Pose<S>& pose, const Vec2<S>& modelCentreMm, Pose<S>& out) {
  const Vec3<S> centre = pose.R.template leftCols<2>() * modelCentreMm + pose.t;  // camera frame, mm
  const S dist = sqrtOf(centre.squaredNorm());
  if (!(dist > S(0))) return false;
  const Vec3<S> v = centre * (S(1) / dist);
  const Vec3<S> n = pose.R.col(2);
  const Vec3<S> nFlipped = v * (S(2) * n.dot(v)) - n;
  Mat3<S> turn;
  if (!minimalRotation<S>(n, nFlipped, turn)) return false;
  out.R = reorthonormalise<S>(turn * pose.R);
  out.t = centre - out.R.template leftCols<2>() * modelCentreMm;
  return true;
}

}  // namespace arreg::pose
