// Matrix helpers and point/vector/normal transforms in the RenderMan row-vector convention
// (p' = p · M). Imath stores matrices the same way (x[row][col], translation in row 3), so its
// types are used directly; the transforms are written out so the batch loops vectorise.
#include "matrix_ops.h"

#include <cmath>
#include <string>

namespace slander::lib {
namespace {

bool finite_matrix(const Imath::M44f& m) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m[r][c])) return false;
  return true;
}

Imath::M44f axis_angle(const Imath::V3f& axis, float angle) {
  Imath::M44f r;  // identity
  const float len = axis.length();
  if (!(len > 0.0f) || !std::isfinite(len)) return r;
  const Imath::V3f a = axis / len;
  const float c = std::cos(angle), s = std::sin(angle), t = 1.0f - c;
  // Row-vector form of Rodrigues' rotation: p · R rotates p by angle about a (right hand).
  r[0][0] = t * a.x * a.x + c;
  r[0][1] = t * a.x * a.y + s * a.z;
  r[0][2] = t * a.x * a.z - s * a.y;
  r[1][0] = t * a.x * a.y - s * a.z;
  r[1][1] = t * a.y * a.y + c;
  r[1][2] = t * a.y * a.z + s * a.x;
  r[2][0] = t * a.x * a.z + s * a.y;
  r[2][1] = t * a.y * a.z - s * a.x;
  r[2][2] = t * a.z * a.z + c;
  return r;
}

// Matrix that maps normals for points mapped by m: inverse transpose of the upper 3×3, or its
// cofactor matrix (same directions) when m is singular.
Imath::M33f normal_matrix(const Imath::M44f& m) {
  Imath::M33f a(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1],
                m[2][2]);
  Imath::M33f cof;
  cof[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  cof[0][1] = -(a[1][0] * a[2][2] - a[1][2] * a[2][0]);
  cof[0][2] = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  cof[1][0] = -(a[0][1] * a[2][2] - a[0][2] * a[2][1]);
  cof[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
  cof[1][2] = -(a[0][0] * a[2][1] - a[0][1] * a[2][0]);
  cof[2][0] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
  cof[2][1] = -(a[0][0] * a[1][2] - a[0][2] * a[1][0]);
  cof[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  const float det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
  // (A⁻¹)ᵀ = cof(A) / det(A); in row-vector form n' = n · (A⁻¹)ᵀ.
  if (det != 0.0f && std::isfinite(det)) cof *= 1.0f / det;
  return cof;
}

bool index_of(float v, int* out) {
  if (!std::isfinite(v)) return false;
  const float f = std::floor(v);
  if (f < 0.0f || f > 3.0f) return false;
  *out = static_cast<int>(f);
  return true;
}

}  // namespace

Imath::M44f sl_translate(const Imath::M44f& m, const Imath::V3f& t) {
  Imath::M44f tm;
  tm[3][0] = t.x;
  tm[3][1] = t.y;
  tm[3][2] = t.z;
  return tm * m;
}

Imath::M44f sl_rotate(const Imath::M44f& m, float angle_radians, const Imath::V3f& axis) {
  return axis_angle(axis, angle_radians) * m;
}

Imath::M44f sl_scale(const Imath::M44f& m, const Imath::V3f& s) {
  Imath::M44f sm;
  sm[0][0] = s.x;
  sm[1][1] = s.y;
  sm[2][2] = s.z;
  return sm * m;
}

float determinant(const Imath::M44f& m) { return m.determinant(); }

Imath::M44f inverse(const Imath::M44f& m, bool* ok, const FaultSink& fault) {
  const float det = m.determinant();
  if (det != 0.0f && std::isfinite(det) && finite_matrix(m)) {
    const Imath::M44f inv = m.gjInverse(false);
    if (finite_matrix(inv)) {
      if (ok) *ok = true;
      return inv;
    }
  }
  if (ok) *ok = false;
  if (fault) fault("matrix inverse: the matrix is singular; the identity is used instead");
  return Imath::M44f();
}

bool matrix_equal(const Imath::M44f& a, const Imath::M44f& b) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (a[r][c] != b[r][c]) return false;
  return true;
}

bool matrix_comp(const Imath::M44f& m, float row, float col, float* value,
                 const FaultSink& fault) {
  int r = 0, c = 0;
  if (!index_of(row, &r) || !index_of(col, &c)) {
    if (fault)
      fault("comp: matrix index (" + std::to_string(row) + ", " + std::to_string(col) +
            ") is outside 0..3");
    *value = 0.0f;
    return false;
  }
  *value = m[r][c];
  return true;
}

bool matrix_setcomp(Imath::M44f& m, float row, float col, float value, const FaultSink& fault) {
  int r = 0, c = 0;
  if (!index_of(row, &r) || !index_of(col, &c)) {
    if (fault)
      fault("setcomp: matrix index (" + std::to_string(row) + ", " + std::to_string(col) +
            ") is outside 0..3");
    return false;
  }
  m[r][c] = value;
  return true;
}

Imath::V3f transform_point(const Imath::M44f& m, const Imath::V3f& p) {
  const float x = p.x * m[0][0] + p.y * m[1][0] + p.z * m[2][0] + m[3][0];
  const float y = p.x * m[0][1] + p.y * m[1][1] + p.z * m[2][1] + m[3][1];
  const float z = p.x * m[0][2] + p.y * m[1][2] + p.z * m[2][2] + m[3][2];
  const float w = p.x * m[0][3] + p.y * m[1][3] + p.z * m[2][3] + m[3][3];
  if (w != 0.0f && w != 1.0f) {
    const float r = 1.0f / w;
    return {x * r, y * r, z * r};
  }
  return {x, y, z};
}

Imath::V3f transform_vector(const Imath::M44f& m, const Imath::V3f& v) {
  return {v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
          v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
          v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2]};
}

Imath::V3f transform_normal(const Imath::M44f& m, const Imath::V3f& n) {
  const Imath::M33f a = normal_matrix(m);
  return {n.x * a[0][0] + n.y * a[1][0] + n.z * a[2][0],
          n.x * a[0][1] + n.y * a[1][1] + n.z * a[2][1],
          n.x * a[0][2] + n.y * a[1][2] + n.z * a[2][2]};
}

void transform_points(const Imath::M44f& m, const TripleArg& in, float* ox, float* oy, float* oz,
                      int n, Mask mask) {
  const bool affine = m[0][3] == 0.0f && m[1][3] == 0.0f && m[2][3] == 0.0f && m[3][3] == 1.0f;
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const float px = in.x[i], py = in.y[i], pz = in.z[i];
    float x = px * m[0][0] + py * m[1][0] + pz * m[2][0] + m[3][0];
    float y = px * m[0][1] + py * m[1][1] + pz * m[2][1] + m[3][1];
    float z = px * m[0][2] + py * m[1][2] + pz * m[2][2] + m[3][2];
    if (!affine) {
      const float w = px * m[0][3] + py * m[1][3] + pz * m[2][3] + m[3][3];
      if (w != 0.0f) {
        const float r = 1.0f / w;
        x *= r;
        y *= r;
        z *= r;
      }
    }
    ox[i] = x;
    oy[i] = y;
    oz[i] = z;
  }
}

namespace {
template <typename M>
void apply3(const M& a, const TripleArg& in, float* ox, float* oy, float* oz, int n, Mask mask) {
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const float vx = in.x[i], vy = in.y[i], vz = in.z[i];
    ox[i] = vx * a[0][0] + vy * a[1][0] + vz * a[2][0];
    oy[i] = vx * a[0][1] + vy * a[1][1] + vz * a[2][1];
    oz[i] = vx * a[0][2] + vy * a[1][2] + vz * a[2][2];
  }
}
}  // namespace

void transform_vectors(const Imath::M44f& m, const TripleArg& in, float* ox, float* oy,
                       float* oz, int n, Mask mask) {
  apply3(m, in, ox, oy, oz, n, mask);
}

void transform_normals(const Imath::M44f& m, const TripleArg& in, float* ox, float* oy,
                       float* oz, int n, Mask mask) {
  apply3(normal_matrix(m), in, ox, oy, oz, n, mask);
}

Imath::V3f rotate_point(const Imath::V3f& q, float angle, const Imath::V3f& p1,
                        const Imath::V3f& p2) {
  const Imath::V3f axis = p2 - p1;
  if (!(axis.length2() > 0.0f)) return q;
  return transform_vector(axis_angle(axis, angle), q - p1) + p1;
}

}  // namespace slander::lib
