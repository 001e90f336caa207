#include "core/chem/rigid_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/chem/elements.h"

namespace hvc {
namespace {

// Eigenvector of the largest eigenvalue of a symmetric 4x4 matrix (cyclic Jacobi rotations).
std::array<double, 4> top_eigenvector(double a[4][4]) {
  double v[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (int sweep = 0; sweep < 64; ++sweep) {
    double off = 0;
    for (int p = 0; p < 4; ++p)
      for (int q = p + 1; q < 4; ++q) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (int p = 0; p < 4; ++p) {
      for (int q = p + 1; q < 4; ++q) {
        if (std::fabs(a[p][q]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 4; ++k) {  // columns p, q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 4; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 4; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (a[i][i] > a[best][best]) best = i;
  return {v[0][best], v[1][best], v[2][best], v[3][best]};
}

Mat3d rotation_from_quaternion(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3d r;
  r.m[0][0] = w * w + x * x - y * y - z * z;
  r.m[0][1] = 2 * (x * y - w * z);
  r.m[0][2] = 2 * (x * z + w * y);
  r.m[1][0] = 2 * (x * y + w * z);
  r.m[1][1] = w * w - x * x + y * y - z * z;
  r.m[1][2] = 2 * (y * z - w * x);
  r.m[2][0] = 2 * (x * z - w * y);
  r.m[2][1] = 2 * (y * z + w * x);
  r.m[2][2] = w * w - x * x - y * y + z * z;
  return r;
}

}  // namespace

double RigidMotion::angle_deg() const {
  const double trace = rotation.m[0][0] + rotation.m[1][1] + rotation.m[2][2];
  return std::acos(std::fmin(1.0, std::fmax(-1.0, 0.5 * (trace - 1.0)))) * 180.0 / M_PI;
}

Mat3d rotate_columns(const Mat3d& rotation, const Mat3d& columns) {
  return mat3_from_columns(rotation * columns.col(0), rotation * columns.col(1),
                           rotation * columns.col(2));
}

StatusOr<RigidFit> fit_rigid_motion(const std::vector<Atom>& moving,
                                    const std::vector<Atom>& reference) {
  if (moving.size() != reference.size()) {
    return invalid_argument("alignment: " + std::to_string(moving.size()) + " atoms against " +
                            std::to_string(reference.size()));
  }
  // Atoms of unknown element (Z = 0, centres found in the density) all weigh alike.
  const bool unknown =
      std::all_of(moving.begin(), moving.end(), [](const Atom& a) { return a.z == 0; });
  const auto weight = [unknown](int z) { return unknown ? 1.0 : atomic_mass_dalton(z); };
  double total = 0;
  Vec3d cm{}, cr{};
  for (std::size_t i = 0; i < moving.size(); ++i) {
    if (moving[i].z != reference[i].z) {
      return invalid_argument("alignment: atom " + std::to_string(i) + " is " +
                              std::string(element_symbol(moving[i].z)) + " here and " +
                              std::string(element_symbol(reference[i].z)) +
                              " in the reference (the atom order must be the same)");
    }
    const double m = weight(moving[i].z);
    total += m;
    cm = cm + moving[i].pos_bohr * m;
    cr = cr + reference[i].pos_bohr * m;
  }
  if (!(total > 0)) return invalid_argument("alignment: no atom with a mass");
  cm = cm * (1.0 / total);
  cr = cr * (1.0 / total);
  // Horn (1987): the optimal unit quaternion is the top eigenvector of N built from the
  // weighted cross-covariance S of the centred geometries.
  double s[3][3] = {};
  for (std::size_t i = 0; i < moving.size(); ++i) {
    const double m = weight(moving[i].z);
    const Vec3d a = moving[i].pos_bohr - cm, b = reference[i].pos_bohr - cr;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s[r][c] += m * a[r] * b[c];
  }
  const double sxx = s[0][0], sxy = s[0][1], sxz = s[0][2], syx = s[1][0], syy = s[1][1],
               syz = s[1][2], szx = s[2][0], szy = s[2][1], szz = s[2][2];
  double n[4][4] = {{sxx + syy + szz, syz - szy, szx - sxz, sxy - syx},
                    {syz - szy, sxx - syy - szz, sxy + syx, szx + sxz},
                    {szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy},
                    {sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz}};
  const auto q = top_eigenvector(n);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  RigidFit fit;
  fit.motion.rotation =
      rotation_from_quaternion({q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm});
  fit.motion.translation = cr - fit.motion.rotation * cm;
  double sum = 0;
  for (std::size_t i = 0; i < moving.size(); ++i) {
    const Vec3d d = fit.motion.apply(moving[i].pos_bohr) - reference[i].pos_bohr;
    sum += weight(moving[i].z) * dot(d, d);
  }
  fit.rmsd_bohr = std::sqrt(sum / total);
  return fit;
}

}  // namespace hvc
