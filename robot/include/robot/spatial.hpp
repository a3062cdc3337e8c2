#pragma once
// Spatial algebra (Featherstone, in Pinocchio's ordering: linear part first, angular second).
// Fixed-size Eigen types only; every operation here is inline and allocation-free.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace robot {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// [v]×: the 3×3 matrix with [v]× w = v × w.
inline Matrix3 skew(const Vector3& v) {
  Matrix3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

struct Force;

/// A spatial motion vector (twist or spatial acceleration) expressed in some frame B:
/// v = linear velocity of the point at B's origin, w = angular velocity, both in B's axes
/// (m/s and rad/s, or m/s² and rad/s² for a spatial acceleration).
struct Motion {
  Vector3 v = Vector3::Zero();
  Vector3 w = Vector3::Zero();

  Motion() = default;
  Motion(const Vector3& linear, const Vector3& angular) : v(linear), w(angular) {}
  explicit Motion(const Vector6& m) : v(m.head<3>()), w(m.tail<3>()) {}
  static Motion Zero() { return {}; }

  Vector6 toVector() const {
    Vector6 out;
    out << v, w;
    return out;
  }
  Motion operator+(const Motion& o) const { return {v + o.v, w + o.w}; }
  Motion operator-(const Motion& o) const { return {v - o.v, w - o.w}; }
  Motion& operator+=(const Motion& o) {
    v += o.v;
    w += o.w;
    return *this;
  }
  Motion operator*(double s) const { return {v * s, w * s}; }
  /// Motion cross product (this ×): [w×, 0; v×, w×] applied to m.
  Motion cross(const Motion& m) const { return {w.cross(m.v) + v.cross(m.w), w.cross(m.w)}; }
  /// Dual cross product (this ×*) acting on a force.
  inline Force crossDual(const Force& f) const;
};

/// A spatial force (wrench) expressed in some frame B: f = force (N), n = moment about B's origin
/// (N·m), both in B's axes.
struct Force {
  Vector3 f = Vector3::Zero();
  Vector3 n = Vector3::Zero();

  Force() = default;
  Force(const Vector3& force, const Vector3& moment) : f(force), n(moment) {}
  explicit Force(const Vector6& m) : f(m.head<3>()), n(m.tail<3>()) {}
  static Force Zero() { return {}; }

  Vector6 toVector() const {
    Vector6 out;
    out << f, n;
    return out;
  }
  Force operator+(const Force& o) const { return {f + o.f, n + o.n}; }
  Force operator*(double s) const { return {f * s, n * s}; }
  Force operator-(const Force& o) const { return {f - o.f, n - o.n}; }
  Force& operator+=(const Force& o) {
    f += o.f;
    n += o.n;
    return *this;
  }
  /// Power m·f (W when m is a twist).
  double dot(const Motion& m) const { return f.dot(m.v) + n.dot(m.w); }
};

inline Force Motion::crossDual(const Force& f) const { return {w.cross(f.f), w.cross(f.n) + v.cross(f.f)}; }

/// A rigid transform aMb (written p_AB, R_AB in monogram notation): R has B's axes as columns in A,
/// p is B's origin in A (m). Maps coordinates in B to coordinates in A.
struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  SE3() = default;
  SE3(const Matrix3& rotation, const Vector3& translation) : R(rotation), p(translation) {}
  static SE3 Identity() { return {}; }

  SE3 operator*(const SE3& bMc) const { return {R * bMc.R, R * bMc.p + p}; }
  SE3 inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  /// A point given in B, in A.
  Vector3 act(const Vector3& point) const { return R * point + p; }
  /// A point given in A, in B.
  Vector3 actInv(const Vector3& point) const { return R.transpose() * (point - p); }

  /// Twist in B → the same twist in A.
  Motion act(const Motion& m) const {
    const Vector3 w = R * m.w;
    return {R * m.v + p.cross(w), w};
  }
  /// Twist in A → the same twist in B.
  Motion actInv(const Motion& m) const { return {R.transpose() * (m.v - p.cross(m.w)), R.transpose() * m.w}; }
  /// Wrench in B → the same wrench in A.
  Force act(const Force& f) const {
    const Vector3 fa = R * f.f;
    return {fa, R * f.n + p.cross(fa)};
  }
  /// Wrench in A → the same wrench in B.
  Force actInv(const Force& f) const { return {R.transpose() * f.f, R.transpose() * (f.n - p.cross(f.f))}; }

  /// The 6×6 action matrix Ad(aMb) with [v_A; w_A] = Ad [v_B; w_B].
  Matrix6 toActionMatrix() const {
    Matrix6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>() = skew(p) * R;
    X.bottomLeftCorner<3, 3>().setZero();
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
};

/// A rigid-body (or composite) spatial inertia in some frame B, stored as mass m (kg),
/// first moment h = m c (kg·m, c the centre of mass in B) and rotational inertia I about B's origin
/// (kg·m², B's axes). Acting on a twist it gives the spatial momentum in B.
struct Inertia {
  double m = 0.0;
  Vector3 h = Vector3::Zero();
  Matrix3 I = Matrix3::Zero();

  /// From mass, CoM in B and rotational inertia about the CoM (B's axes).
  static Inertia FromCom(double mass, const Vector3& com, const Matrix3& inertiaAboutCom) {
    Inertia out;
    out.m = mass;
    out.h = mass * com;
    out.I = inertiaAboutCom - mass * skew(com) * skew(com);
    return out;
  }
  static Inertia Zero() { return {}; }

  Vector3 com() const { return h / m; }
  /// Rotational inertia about the CoM, B's axes.
  Matrix3 inertiaAboutCom() const {
    const Vector3 c = com();
    return I + m * skew(c) * skew(c);
  }
  Force operator*(const Motion& v) const { return {m * v.v - h.cross(v.w), I * v.w + h.cross(v.v)}; }
  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  /// The 6×6 matrix [m I3, -[h]×; [h]×, I].
  Matrix6 matrix() const {
    Matrix6 out;
    out.topLeftCorner<3, 3>() = m * Matrix3::Identity();
    out.topRightCorner<3, 3>() = -skew(h);
    out.bottomLeftCorner<3, 3>() = skew(h);
    out.bottomRightCorner<3, 3>() = I;
    return out;
  }
  /// This inertia (given in B) expressed in A, for aMb.
  Inertia transformedBy(const SE3& aMb) const {
    Inertia out;
    const Vector3 Rh = aMb.R * h;
    const Matrix3 P = skew(aMb.p);
    const Matrix3 H = skew(Rh);
    out.m = m;
    out.h = m * aMb.p + Rh;
    out.I = aMb.R * I * aMb.R.transpose() - m * P * P - P * H - H * P;
    return out;
  }
};

// Exponential and logarithm maps, with their Jacobians (spatial.cpp).

/// Rotation exp([φ]×) of a rotation vector φ (rad).
Matrix3 exp3(const Vector3& phi);
/// Rotation vector φ with |φ| ≤ π such that exp3(φ) = R.
Vector3 log3(const Matrix3& R);
/// Right Jacobian of SO(3): exp3(φ + δ) ≈ exp3(φ) exp3(Jexp3(φ) δ).
Matrix3 Jexp3(const Vector3& phi);
/// Inverse of Jexp3: log3(exp3(φ) exp3(δ)) ≈ φ + Jlog3(φ) δ.
Matrix3 Jlog3(const Vector3& phi);
/// Rigid transform exp(ξ) of a twist ξ = [ρ; φ] (linear first), integrated over unit time.
SE3 exp6(const Vector6& xi);
/// Twist ξ with exp6(ξ) = M.
Vector6 log6(const SE3& M);
/// Right Jacobian of SE(3): exp6(ξ + δ) ≈ exp6(ξ) exp6(Jexp6(ξ) δ).
Matrix6 Jexp6(const Vector6& xi);
/// Inverse of Jexp6 at ξ = log6(M): log6(M exp6(δ)) ≈ log6(M) + Jlog6(M) δ.
Matrix6 Jlog6(const SE3& M);

}  // namespace robot
