// Real-time kinematics and dynamics of the fixed 13-body quadruped tree. No allocation, no exceptions.
//
// Notation. All spatial quantities are expressed in base coordinates, at the base origin O, in an inertial
// frame that coincides with the base frame at the current instant ("B*"). Motion vectors are [ω; v_O],
// force vectors [n_O; f]. With this choice the composite inertias are plain sums and the leg recursions
// never depend on the base orientation; R_WB is applied once at the end.
//   Joint j with axis a_j through the point p_j:   S_j = [a_j; p_j × a_j]
//   Base twist:                                    V_0 = [ω_WB_B; R_BW v_WB_W]
//   Base spatial acceleration at v̇ = (a_W, α_B):   A_0 = [α_B; R_BW a_W − ω × v_O]
//   (the Featherstone spatial acceleration of a body whose origin has classical acceleration a_W).
// The generalized velocities of the algorithms, ν' = [R_BW v_WB_W; ω; q̇], relate to ours by
// ν' = T ν with T = diag(R_BW, I, I); hence M = Tᵀ M' T and τ = Tᵀ τ' (only the first 3 rows/columns
// change, by R_WB).
#include <cmath>

#include "perceptive/model/robot_model.hpp"
#include "perceptive/model/sincos.hpp"

namespace perceptive {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d skew(const Vector3d& x) {
  Matrix3d S;
  S << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return S;
}

constexpr std::size_t parentBody(std::size_t body) {
  return ((body - 1) % kJointsPerLeg == 0) ? kBaseBody : body - 1;
}

// R ← R · Rot_axis(q) for axis x (k = 0) or y (k = 1, 2), acting on the columns of R.
void rotateColumns(Matrix3d& R, std::size_t k, double c, double s) {
  if (k == 0) {
    const Vector3d c1 = R.col(1);
    const Vector3d c2 = R.col(2);
    R.col(1) = c * c1 + s * c2;
    R.col(2) = c * c2 - s * c1;
  } else {
    const Vector3d c0 = R.col(0);
    const Vector3d c2 = R.col(2);
    R.col(0) = c * c0 - s * c2;
    R.col(2) = s * c0 + c * c2;
  }
}

// Spatial inertia times motion: [I_O ω + h × v; m v − h × ω]. Written out in scalars: the Eigen
// segment/cross expressions cost several times the 30 flops here (measured with callgrind).
Vector6d apply(const SpatialInertia& I, const Vector6d& m) {
  const double w0 = m[0], w1 = m[1], w2 = m[2], v0 = m[3], v1 = m[4], v2 = m[5];
  const double h0 = I.h[0], h1 = I.h[1], h2 = I.h[2];
  const Matrix3d& J = I.I;
  Vector6d f;
  f[0] = J(0, 0) * w0 + J(0, 1) * w1 + J(0, 2) * w2 + (h1 * v2 - h2 * v1);
  f[1] = J(1, 0) * w0 + J(1, 1) * w1 + J(1, 2) * w2 + (h2 * v0 - h0 * v2);
  f[2] = J(2, 0) * w0 + J(2, 1) * w1 + J(2, 2) * w2 + (h0 * v1 - h1 * v0);
  f[3] = I.m * v0 - (h1 * w2 - h2 * w1);
  f[4] = I.m * v1 - (h2 * w0 - h0 * w2);
  f[5] = I.m * v2 - (h0 * w1 - h1 * w0);
  return f;
}

// Motion cross product  a × b  (Featherstone crm): [ω_a × ω_b; ω_a × v_b + v_a × ω_b].
Vector6d crossMotion(const Vector6d& a, const Vector6d& b) {
  Vector6d r;
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
  r[3] = (a[1] * b[5] - a[2] * b[4]) + (a[4] * b[2] - a[5] * b[1]);
  r[4] = (a[2] * b[3] - a[0] * b[5]) + (a[5] * b[0] - a[3] * b[2]);
  r[5] = (a[0] * b[4] - a[1] * b[3]) + (a[3] * b[1] - a[4] * b[0]);
  return r;
}

// Force cross product  a ×* f  (Featherstone crf): [ω × n + v × f; ω × f].
Vector6d crossForce(const Vector6d& a, const Vector6d& f) {
  Vector6d r;
  r[0] = (a[1] * f[2] - a[2] * f[1]) + (a[4] * f[5] - a[5] * f[4]);
  r[1] = (a[2] * f[0] - a[0] * f[2]) + (a[5] * f[3] - a[3] * f[5]);
  r[2] = (a[0] * f[1] - a[1] * f[0]) + (a[3] * f[4] - a[4] * f[3]);
  r[3] = a[1] * f[5] - a[2] * f[4];
  r[4] = a[2] * f[3] - a[0] * f[5];
  r[5] = a[0] * f[4] - a[1] * f[3];
  return r;
}

void addTo(SpatialInertia& acc, const SpatialInertia& x) {
  acc.m += x.m;
  acc.h += x.h;
  acc.I += x.I;
}

// Classical acceleration of the point r (base coords) of a body with twist V and spatial acceleration A.
Vector3d pointAcceleration(const Vector6d& V, const Vector6d& A, const Vector3d& r) {
  const Vector3d w = V.head<3>();
  const Vector3d v_r = V.tail<3>() + w.cross(r);
  return A.tail<3>() + A.head<3>().cross(r) + w.cross(v_r);
}

// Body poses in the base frame, joint axes, foot points, base orientation.
void kinematicsBase(const RobotModel& model, RobotData& d, const Eigen::Ref<const Vector19d>& q) {
  d.p_WB = q.head<3>();
  d.R_BL[kBaseBody].setIdentity();
  d.p_BL[kBaseBody].setZero();
  const double n = q.segment<4>(3).norm();
  const Eigen::Quaterniond quat_WB(q[3] / n, q[4] / n, q[5] / n, q[6] / n);
  d.R_WB = quat_WB.toRotationMatrix();
  d.R_BW = d.R_WB.transpose();
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const std::size_t j = kJointsPerLeg * l + k;
      const std::size_t b = 1 + j;
      double s, c;
      sinCos(q[7 + j], s, c);
      d.sin_q[j] = s;
      d.cos_q[j] = c;
      if (k == 0) {
        d.p_BL[b] = model.jointOffset(b);
        d.R_BL[b] = Matrix3d::Identity();
        d.axis_B[j] = Vector3d::UnitX();
      } else {
        const std::size_t pb = b - 1;
        d.p_BL[b] = d.p_BL[pb] + d.R_BL[pb] * model.jointOffset(b);
        d.R_BL[b] = d.R_BL[pb];
        d.axis_B[j] = d.R_BL[pb].col(1);
      }
      rotateColumns(d.R_BL[b], k, c, s);
      d.S_B[j].head<3>() = d.axis_B[j];
      d.S_B[j].tail<3>() = d.p_BL[b].cross(d.axis_B[j]);
    }
    const std::size_t shank = 1 + kJointsPerLeg * l + 2;
    d.p_BF[l] = d.p_BL[shank] + d.R_BL[shank] * model.footOffset(static_cast<Leg>(l));
  }
}

void kinematicsWorld(RobotData& d) {
  d.R_WL[kBaseBody] = d.R_WB;
  d.p_WL[kBaseBody] = d.p_WB;
  for (std::size_t b = 1; b < kNumBodies; ++b) {
    d.R_WL[b].noalias() = d.R_WB * d.R_BL[b];
    d.p_WL[b].noalias() = d.p_WB + d.R_WB * d.p_BL[b];
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) d.p_WF[l].noalias() = d.p_WB + d.R_WB * d.p_BF[l];
}

void kinematicsVelocity(RobotData& d, const Eigen::Ref<const Vector18d>& v) {
  d.twist_B[kBaseBody].head<3>() = v.segment<3>(3);
  d.twist_B[kBaseBody].tail<3>().noalias() = d.R_BW * v.head<3>();
  for (std::size_t b = 1; b < kNumBodies; ++b) {
    const std::size_t j = b - 1;
    d.twist_B[b] = d.twist_B[parentBody(b)] + d.S_B[j] * v[6 + j];
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const Vector6d& V = d.twist_B[1 + kJointsPerLeg * l + 2];
    const Vector3d v_F = V.tail<3>() + V.head<3>().cross(d.p_BF[l]);
    d.v_WF[l].noalias() = d.R_WB * v_F;
  }
}

// Symmetric 3×3 tensor (6 distinct entries) and its rotation about x or y: I ← R I Rᵀ.
struct Sym3 {
  double xx, yy, zz, xy, xz, yz;
};

Sym3 toSym3(const Matrix3d& I) { return {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}; }

Sym3 rotateX(const Sym3& I, double c, double s) {  // R = Rx: rows (1,0,0), (0,c,−s), (0,s,c)
  const double cc = c * c, ss = s * s, cs = c * s;
  return {I.xx,
          cc * I.yy - 2.0 * cs * I.yz + ss * I.zz,
          ss * I.yy + 2.0 * cs * I.yz + cc * I.zz,
          c * I.xy - s * I.xz,
          s * I.xy + c * I.xz,
          cs * (I.yy - I.zz) + (cc - ss) * I.yz};
}

Sym3 rotateY(const Sym3& I, double c, double s) {  // R = Ry: rows (c,0,s), (0,1,0), (−s,0,c)
  const double cc = c * c, ss = s * s, cs = c * s;
  return {cc * I.xx + 2.0 * cs * I.xz + ss * I.zz,
          I.yy,
          ss * I.xx - 2.0 * cs * I.xz + cc * I.zz,
          c * I.xy + s * I.yz,
          cs * (I.zz - I.xx) + (cc - ss) * I.xz,
          -s * I.xy + c * I.yz};
}

// Spatial inertia about O of a body with rotational inertia I_c (about its COM, base axes) and COM c.
void setSpatialInertia(double m, const Vector3d& c, const Sym3& I_c, SpatialInertia& I) {
  I.m = m;
  I.h = m * c;
  // Parallel axis: I_O = I_c + m (|c|² 1 − c cᵀ).
  const double hc = I.h.dot(c);
  const double xy = I_c.xy - I.h[0] * c[1];
  const double xz = I_c.xz - I.h[0] * c[2];
  const double yz = I_c.yz - I.h[1] * c[2];
  I.I << I_c.xx + hc - I.h[0] * c[0], xy, xz,
         xy, I_c.yy + hc - I.h[1] * c[1], yz,
         xz, yz, I_c.zz + hc - I.h[2] * c[2];
}

// Spatial inertia of every body about O in base coordinates, and the composite inertia of every subtree.
// Body rotations are R_BH = Rx(q0), R_BT = Rx(q0) Ry(q1), R_BS = Rx(q0) Ry(q1 + q2) (the axes x, y, y are
// validated at load), so R I Rᵀ is one or two single-axis rotations of the symmetric tensor: about a
// third of the instructions of the general 3×3 product (callgrind).
void updateInertias(const RobotModel& model, RobotData& d) {
  {
    const BodyInertia& base = model.bodyInertia(kBaseBody);
    setSpatialInertia(base.mass, base.com, toSym3(base.inertia), d.inertia_B[kBaseBody]);
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const std::size_t j0 = kJointsPerLeg * l;
    const double c0 = d.cos_q[j0], s0 = d.sin_q[j0];
    const double c1 = d.cos_q[j0 + 1], s1 = d.sin_q[j0 + 1];
    const double c2 = d.cos_q[j0 + 2], s2 = d.sin_q[j0 + 2];
    const double c12 = c1 * c2 - s1 * s2, s12 = s1 * c2 + c1 * s2;
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const std::size_t b = 1 + j0 + k;
      const BodyInertia& body = model.bodyInertia(b);
      Sym3 I = toSym3(body.inertia);
      if (k == 1) I = rotateY(I, c1, s1);
      if (k == 2) I = rotateY(I, c12, s12);
      I = rotateX(I, c0, s0);
      Vector3d c;
      c.noalias() = d.p_BL[b] + d.R_BL[b] * body.com;
      setSpatialInertia(body.mass, c, I, d.inertia_B[b]);
    }
  }
  d.composite_base = d.inertia_B[kBaseBody];
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const std::size_t j0 = kJointsPerLeg * l;
    d.composite_B[j0 + 2] = d.inertia_B[1 + j0 + 2];
    d.composite_B[j0 + 1] = d.inertia_B[1 + j0 + 1];
    addTo(d.composite_B[j0 + 1], d.composite_B[j0 + 2]);
    d.composite_B[j0] = d.inertia_B[1 + j0];
    addTo(d.composite_B[j0], d.composite_B[j0 + 1]);
    addTo(d.composite_base, d.composite_B[j0]);
  }
}

// CRBA on the composite inertias (Featherstone 2008, §6.2): M'_ij = S_iᵀ I^c_j S_j for i ancestor of j,
// then M = Tᵀ M' T. Also the COM and its Jacobian, which are the linear-momentum rows of M' over the mass.
void crbaFromInertias(const RobotModel& model, RobotData& d) {
  Matrix18d& M = d.M;
  const SpatialInertia& C = d.composite_base;
  const Matrix3d& R = d.R_WB;
  M.setZero();
  for (int i = 0; i < 3; ++i) {
    M(i, i) = C.m;
    // row i of R M'_vω = −R [h]× is h × (row i of R)
    const Vector3d hr = C.h.cross(R.row(i).transpose());
    for (int k = 0; k < 3; ++k) {
      M(i, 3 + k) = hr[k];
      M(3 + k, i) = hr[k];
      M(3 + i, 3 + k) = C.I(i, k);
    }
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const Vector6d F = apply(d.composite_B[j], d.S_B[j]);
    d.F_B[j] = F;
    const int col = 6 + static_cast<int>(j);
    for (int i = 0; i < 3; ++i) {
      const double lin = R(i, 0) * F[3] + R(i, 1) * F[4] + R(i, 2) * F[5];  // R · linear part
      M(i, col) = lin;
      M(col, i) = lin;
      M(3 + i, col) = F[i];
      M(col, 3 + i) = F[i];
    }
    const std::size_t j0 = j - j % kJointsPerLeg;
    for (std::size_t i = j0; i <= j; ++i) {
      const double Mij = d.S_B[i].dot(F);
      M(6 + i, col) = Mij;
      M(col, 6 + i) = Mij;
    }
    M(col, col) += model.options().armature[j];
  }
  const double inv_m = 1.0 / C.m;
  d.com_W.noalias() = d.p_WB + R * (C.h * inv_m);
  d.J_com.block<3, 3>(0, 0).setIdentity();
  d.J_com.block<3, 15>(0, 3) = M.block<3, 15>(0, 3) * inv_m;
}

// Backward pass of the RNEA (Featherstone 2008, §5.3): body forces f = I (A + A_offset) + V ×* I V from
// the body accelerations A, accumulated towards the base and projected on the joint axes. A_offset is
// added to every body acceleration (gravity as a fictitious upward acceleration). Writes τ (ours, not τ')
// and data.momentum_B = Σ I_b V_b.
void rneaBackward(RobotData& d, const std::array<Vector6d, kNumBodies>& A, const Vector6d& A_offset,
                  Vector18d& tau) {
  const Vector6d IV0 = apply(d.inertia_B[kBaseBody], d.twist_B[kBaseBody]);
  Vector6d H = IV0;  // total spatial momentum, a by-product for computeAllTerms
  Vector6d F_base = apply(d.inertia_B[kBaseBody], A[kBaseBody] + A_offset) + crossForce(d.twist_B[kBaseBody], IV0);
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    Vector6d F = Vector6d::Zero();
    for (std::size_t k = kJointsPerLeg; k-- > 0;) {
      const std::size_t j = kJointsPerLeg * l + k;
      const std::size_t b = 1 + j;
      const SpatialInertia& I = d.inertia_B[b];
      const Vector6d IV = apply(I, d.twist_B[b]);
      H += IV;
      F += apply(I, A[b] + A_offset) + crossForce(d.twist_B[b], IV);
      tau[6 + j] = d.S_B[j].dot(F);
    }
    F_base += F;
  }
  d.momentum_B = H;
  tau.head<3>().noalias() = d.R_WB * F_base.tail<3>();
  tau.segment<3>(3) = F_base.head<3>();
}

// Body spatial accelerations for v̇ = a (a = nullptr: v̇ = 0), without gravity.
void accelerations(const RobotData& d, const Eigen::Ref<const Vector18d>& v, const Vector18d* a,
                   std::array<Vector6d, kNumBodies>& A) {
  const Vector6d& V0 = d.twist_B[kBaseBody];
  A[kBaseBody].head<3>().setZero();
  A[kBaseBody].tail<3>() = -V0.head<3>().cross(V0.tail<3>());
  if (a != nullptr) {
    A[kBaseBody].head<3>() += a->segment<3>(3);
    A[kBaseBody].tail<3>().noalias() += d.R_BW * a->head<3>();
  }
  for (std::size_t b = 1; b < kNumBodies; ++b) {
    const std::size_t j = b - 1;
    A[b] = A[parentBody(b)] + crossMotion(d.twist_B[b], d.S_B[j] * v[6 + j]);
    if (a != nullptr) A[b] += d.S_B[j] * (*a)[6 + j];
  }
}

Vector6d gravityOffset(const RobotModel& model, const RobotData& d) {
  Vector6d off;
  off.head<3>().setZero();
  off.tail<3>().noalias() = -(d.R_BW * model.options().gravity);
  return off;
}

// Generalized gravity from the composite inertias: every body feels the same acceleration −g.
void gravityFromInertias(const RobotModel& model, RobotData& d) {
  const Vector6d A = gravityOffset(model, d);
  const Vector6d F_base = apply(d.composite_base, A);
  for (std::size_t j = 0; j < kNumJoints; ++j) d.g[6 + j] = d.S_B[j].dot(apply(d.composite_B[j], A));
  d.g.head<3>().noalias() = d.R_WB * F_base.tail<3>();
  d.g.segment<3>(3) = F_base.head<3>();
}

void footJacobians(RobotData& d) {
  const Matrix3d& R = d.R_WB;
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    Matrix6x18d& J = d.J_WF[l];
    const Vector3d& r = d.p_BF[l];
    J.setZero();
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(0, 3).noalias() = -R * skew(r);
    J.block<3, 3>(3, 3) = R;
    Matrix3d lin;
    Matrix3d ang;
    for (std::size_t k = 0; k < kJointsPerLeg; ++k) {
      const std::size_t j = kJointsPerLeg * l + k;
      ang.col(k) = d.axis_B[j];
      lin.col(k) = d.axis_B[j].cross(r - d.p_BL[1 + j]);
    }
    J.block<3, 3>(0, 6 + kJointsPerLeg * l).noalias() = R * lin;
    J.block<3, 3>(3, 6 + kJointsPerLeg * l).noalias() = R * ang;
  }
}

void footJdotV(RobotData& d) {
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    const std::size_t shank = 1 + kJointsPerLeg * l + 2;
    const Vector3d a_F = pointAcceleration(d.twist_B[shank], d.acc_B[shank], d.p_BF[l]);
    d.dJv_WF[l].head<3>().noalias() = d.R_WB * a_F;
    d.dJv_WF[l].tail<3>().noalias() = d.R_WB * d.acc_B[shank].head<3>();
  }
}

// Centroidal quantities from the total spatial momentum H = [L_O; p] (base coordinates, about O).
void centroidalFromMomentum(RobotData& d, const Vector6d& H) {
  const Vector3d com_B = d.composite_base.h / d.composite_base.m;
  d.com_W.noalias() = d.p_WB + d.R_WB * com_B;
  d.vcom_W.noalias() = d.R_WB * H.tail<3>() / d.composite_base.m;
  d.h_G.head<3>() = d.composite_base.m * d.vcom_W;
  const Vector3d L_G = H.head<3>() - com_B.cross(H.tail<3>());
  d.h_G.tail<3>().noalias() = d.R_WB * L_G;
}

// Σ I_b V_b = I^c_total V_0 + Σ_j (I^c_j S_j) q̇_j, then the centroidal quantities.
void centroidal(RobotData& d, const Eigen::Ref<const Vector18d>& v) {
  Vector6d H = apply(d.composite_base, d.twist_B[kBaseBody]);
  for (std::size_t j = 0; j < kNumJoints; ++j) H += apply(d.composite_B[j], d.S_B[j]) * v[6 + j];
  d.momentum_B = H;
  centroidalFromMomentum(d, H);
}

}  // namespace

RobotData::RobotData(const RobotModel& model) {
  for (std::size_t b = 0; b < kNumBodies; ++b) {
    R_BL[b].setIdentity();
    p_BL[b].setZero();
    R_WL[b].setIdentity();
    p_WL[b].setZero();
    twist_B[b].setZero();
    acc_B[b].setZero();
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    axis_B[j].setZero();
    S_B[j].setZero();
    F_B[j].setZero();
  }
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    p_BF[l].setZero();
    p_WF[l].setZero();
    v_WF[l].setZero();
    J_WF[l].setZero();
    dJv_WF[l].setZero();
  }
  forwardKinematics(model, *this, model.neutralConfiguration());
}

void forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q) {
  kinematicsBase(model, data, q);
  kinematicsWorld(data);
}

void forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q,
                       const Eigen::Ref<const Vector18d>& v) {
  kinematicsBase(model, data, q);
  kinematicsWorld(data);
  kinematicsVelocity(data, v);
}

void computeFootJacobians(const RobotModel& /*model*/, RobotData& data) { footJacobians(data); }

void computeFrameJacobian(const RobotModel& /*model*/, const RobotData& d, std::size_t body,
                          const Eigen::Vector3d& p_L, Matrix6x18d& J) {
  const Matrix3d& R = d.R_WB;
  const Vector3d r = d.p_BL[body] + d.R_BL[body] * p_L;
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3).noalias() = -R * skew(r);
  J.block<3, 3>(3, 3) = R;
  if (body == kBaseBody) return;
  const std::size_t j_last = body - 1;
  for (std::size_t j = j_last - j_last % kJointsPerLeg; j <= j_last; ++j) {
    J.block<3, 1>(0, 6 + j).noalias() = R * d.axis_B[j].cross(r - d.p_BL[1 + j]);
    J.block<3, 1>(3, 6 + j).noalias() = R * d.axis_B[j];
  }
}

void computeFootJacobiansTimeVariation(const RobotModel& /*model*/, RobotData& data) {
  // The joint rates are folded into data.twist_B by forwardKinematics(q, v): S_j q̇_j = V_b − V_parent(b).
  const Vector6d& V0 = data.twist_B[kBaseBody];
  data.acc_B[kBaseBody].head<3>().setZero();
  data.acc_B[kBaseBody].tail<3>() = -V0.head<3>().cross(V0.tail<3>());
  for (std::size_t b = 1; b < kNumBodies; ++b) {
    const Vector6d Sqd = data.twist_B[b] - data.twist_B[parentBody(b)];
    data.acc_B[b] = data.acc_B[parentBody(b)] + crossMotion(data.twist_B[b], Sqd);
  }
  footJdotV(data);
}

Vector6d frameJacobianTimeVariation(const RobotModel& /*model*/, const RobotData& d, std::size_t body,
                                    const Eigen::Vector3d& p_L) {
  const Vector3d r = d.p_BL[body] + d.R_BL[body] * p_L;
  Vector6d out;
  out.head<3>().noalias() = d.R_WB * pointAcceleration(d.twist_B[body], d.acc_B[body], r);
  out.tail<3>().noalias() = d.R_WB * d.acc_B[body].head<3>();
  return out;
}

const Matrix18d& crba(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q) {
  kinematicsBase(model, data, q);
  updateInertias(model, data);
  crbaFromInertias(model, data);
  return data.M;
}

const Vector18d& rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q,
                      const Eigen::Ref<const Vector18d>& v, const Eigen::Ref<const Vector18d>& a) {
  kinematicsBase(model, data, q);
  kinematicsVelocity(data, v);
  updateInertias(model, data);
  std::array<Vector6d, kNumBodies> A;
  const Vector18d a_fixed = a;
  accelerations(data, v, &a_fixed, A);
  rneaBackward(data, A, gravityOffset(model, data), data.tau);
  for (std::size_t j = 0; j < kNumJoints; ++j) data.tau[6 + j] += model.options().armature[j] * a[6 + j];
  return data.tau;
}

const Vector18d& nonLinearEffects(const RobotModel& model, RobotData& data,
                                  const Eigen::Ref<const Vector19d>& q, const Eigen::Ref<const Vector18d>& v) {
  kinematicsBase(model, data, q);
  kinematicsVelocity(data, v);
  updateInertias(model, data);
  std::array<Vector6d, kNumBodies> A;
  accelerations(data, v, nullptr, A);
  rneaBackward(data, A, gravityOffset(model, data), data.h);
  return data.h;
}

const Vector18d& computeGeneralizedGravity(const RobotModel& model, RobotData& data,
                                           const Eigen::Ref<const Vector19d>& q) {
  kinematicsBase(model, data, q);
  updateInertias(model, data);
  gravityFromInertias(model, data);
  return data.g;
}

const Eigen::Vector3d& centerOfMass(const RobotModel& model, RobotData& data,
                                    const Eigen::Ref<const Vector19d>& q) {
  kinematicsBase(model, data, q);
  Vector3d h = model.bodyInertia(kBaseBody).mass * model.bodyInertia(kBaseBody).com;
  for (std::size_t b = 1; b < kNumBodies; ++b) {
    const BodyInertia& body = model.bodyInertia(b);
    h += body.mass * (data.p_BL[b] + data.R_BL[b] * body.com);
  }
  data.com_W.noalias() = data.p_WB + data.R_WB * (h / model.totalMass());
  return data.com_W;
}

const Eigen::Vector3d& centerOfMass(const RobotModel& model, RobotData& data,
                                    const Eigen::Ref<const Vector19d>& q, const Eigen::Ref<const Vector18d>& v) {
  kinematicsBase(model, data, q);
  kinematicsVelocity(data, v);
  updateInertias(model, data);
  centroidal(data, v);
  return data.com_W;
}

const Matrix3x18d& jacobianCenterOfMass(const RobotModel& model, RobotData& data,
                                        const Eigen::Ref<const Vector19d>& q) {
  crba(model, data, q);
  return data.J_com;
}

const Vector6d& computeCentroidalMomentum(const RobotModel& model, RobotData& data,
                                          const Eigen::Ref<const Vector19d>& q,
                                          const Eigen::Ref<const Vector18d>& v) {
  centerOfMass(model, data, q, v);
  return data.h_G;
}

void computeAllTerms(const RobotModel& model, RobotData& data, const Eigen::Ref<const Vector19d>& q,
                     const Eigen::Ref<const Vector18d>& v) {
  kinematicsBase(model, data, q);
  kinematicsWorld(data);
  kinematicsVelocity(data, v);
  footJacobians(data);
  updateInertias(model, data);
  crbaFromInertias(model, data);
  accelerations(data, v, nullptr, data.acc_B);
  footJdotV(data);
  rneaBackward(data, data.acc_B, gravityOffset(model, data), data.h);
  centroidalFromMomentum(data, data.momentum_B);
}

}  // namespace perceptive
