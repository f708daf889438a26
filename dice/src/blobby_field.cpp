// The Blobby field program (RISpec 3.2.1 §5.6, Tables 5.2 and 5.3): decoding, evaluation with
// gradient and per-leaf weights, interval bounds over boxes, and the repellers' depth maps.
//
// Primitive fields follow the Wyvill soft-object kernel Aqsis and PRMan use: an ellipsoid (a
// 4×4 matrix taking the unit sphere to the blob) has the value (1 - r²)³ at blob-space distance
// r < 1 from its centre, 0 beyond; a segment blob the same of its distance to the segment
// divided by its radius. A repelling plane is a barrier −B/z fading to 0 at height z = A plus a
// bump of height D peaking at z = C (zero outside 0 ≤ z ≤ 2C), z the height above its depth map.
#include "buffy_oiio/plugin.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "blobby.h"

namespace dice::detail {

namespace {

constexpr float kZClamp = 1e-6f;
constexpr float kInf = std::numeric_limits<float>::infinity();

float bump(float r) {
  if (r <= 0 || r >= 2) return 0;
  return (((6 - r) * r - 12) * r + 8) * r * r * r;
}
float ease(float r) {
  if (r <= 0) return 0;
  if (r >= 1) return 1;
  return r * r * (3 - 2 * r);
}
float repulsion(float z, float A, float B, float C, float D) {
  if (z >= A) return 0;
  z = std::max(z, kZClamp);
  float b = C != 0 ? D * bump(z / C) : 0;
  return (b - B / z) * (1 - (A != 0 ? ease(z / A) : 1));
}
// The kernel as a function of r² (decreasing on [0, 1]).
inline float kernel(float r2) {
  if (r2 >= 1) return 0;
  float a = 1 - r2;
  return a * a * a;
}

M44 matrix_at(const std::vector<float>& f, size_t at) {
  M44 m;
  for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = f[at + size_t(i)];
  return m;
}


// Largest singular value bound of the 3×3 part (Frobenius norm): lengths grow by at most this.
float stretch(const M44& m) {
  float s = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += m[i][j] * m[i][j];
  return std::sqrt(s);
}
// Smallest stretch (1 / largest of the inverse): a lower bound of the blob's radius.
float min_stretch(const M44& m) {
  float s = stretch(m.inverse());
  return s > 0 ? 1.0f / s : 0.0f;
}

Interval add(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
Interval mul(Interval a, Interval b) {
  float c[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  Interval r{kInf, -kInf};
  for (float x : c) {
    if (std::isnan(x)) return {-kInf, kInf};
    r.lo = std::min(r.lo, x), r.hi = std::max(r.hi, x);
  }
  return r;
}

}  // namespace

bool BlobbyDepthMap::height_above(const V3& world, float& h) const {
  if (width <= 0 || height <= 0) return false;
  V3 c, s;
  world_to_camera.multVecMatrix(world, c);
  if (!(c.z > 0)) return false;
  world_to_screen.multVecMatrix(world, s);
  float x = (s.x + 1) * 0.5f * float(width) - 0.5f, y = (1 - s.y) * 0.5f * float(height) - 0.5f;
  if (!(x >= -0.5f && x <= float(width) - 0.5f && y >= -0.5f && y <= float(height) - 0.5f))
    return false;
  x = std::clamp(x, 0.0f, float(width - 1)), y = std::clamp(y, 0.0f, float(height - 1));
  int x0 = std::min(int(x), width - 1), y0 = std::min(int(y), height - 1);
  int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  float fx = x - float(x0), fy = y - float(y0);
  auto at = [&](int i, int j) { return z[size_t(j) * size_t(width) + size_t(i)]; };
  float d = (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) +
            (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
  h = d - c.z;
  return std::isfinite(h);
}

std::shared_ptr<const BlobbyDepthMap> load_blobby_depth_map(const std::string& path,
                                                            std::string* why) {
  // Through the OpenImageIO plugin (loaded on first use), as the shadow() lookups read maps.
  std::string err;
  buffy_oiio::Plugin* plugin = buffy_oiio::plugin(&err);
  if (!plugin) {
    if (why) *why = err;
    return nullptr;
  }
  std::unique_ptr<buffy_oiio::Textures> maps = plugin->make_textures();
  buffy_oiio::DepthImage img;
  if (!maps || !maps->read_depth(path, img, err)) {
    if (why) *why = err;
    return nullptr;
  }
  if (!img.has_matrices) {
    if (why) *why = "it has no worldtocamera/worldtoscreen matrices (render it with Display \"zfile\")";
    return nullptr;
  }
  auto m = std::make_shared<BlobbyDepthMap>();
  std::copy_n(img.world_to_camera.data(), 16, &m->world_to_camera[0][0]);
  std::copy_n(img.world_to_screen.data(), 16, &m->world_to_screen[0][0]);
  m->width = img.width, m->height = img.height;
  m->z = std::move(img.z);
  return m;
}

std::shared_ptr<BlobbyField> BlobbyField::compile(const Input& in, const M44& object_to_world,
                                                  const MapLoader& maps, std::string* error,
                                                  std::string* warning) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return nullptr;
  };
  auto f = std::make_shared<BlobbyField>();
  const auto& code = in.code;
  const size_t nf = in.floats.size();
  auto floats_at = [&](int at, size_t n) { return at >= 0 && size_t(at) + n <= nf; };
  f->smallest_ = kInf;
  size_t pc = 0;
  while (pc < code.size()) {
    const int op = code[pc++];
    const int self = int(f->prog_.size());
    Instr ins;
    auto operand = [&](int& v) {
      if (pc >= code.size()) return false;
      v = code[pc++];
      return true;
    };
    auto result_ref = [&](int v) { return v >= 0 && v < self; };
    if (op >= 1000) {
      Leaf l;
      int a = 0;
      if (!operand(a)) return fail("the code ends inside an instruction");
      switch (op) {
        case 1000:
          if (!floats_at(a, 1)) return fail("constant " + std::to_string(self) + ": float index out of range");
          l.op = Op::Constant;
          l.c = in.floats[size_t(a)];
          break;
        case 1001: {
          if (!floats_at(a, 16)) return fail("ellipsoid " + std::to_string(self) + ": needs 16 floats");
          l.op = Op::Ellipsoid;
          M44 m = matrix_at(in.floats, size_t(a));
          if (std::abs(m.determinant()) < 1e-20f)
            return fail("ellipsoid " + std::to_string(self) + ": its matrix is singular");
          l.inv = m.inverse();
          l.fwd = m;
          l.support = transform_box(Box3(V3(-1), V3(1)), m);
          l.sigma = stretch(l.inv);
          f->smallest_ = std::min(f->smallest_, min_stretch(m));
          break;
        }
        case 1002: {
          if (!floats_at(a, 23)) return fail("segment " + std::to_string(self) + ": needs 23 floats");
          l.op = Op::Segment;
          const float* v = &in.floats[size_t(a)];
          l.p0 = V3(v[0], v[1], v[2]), l.p1 = V3(v[3], v[4], v[5]);
          l.radius = v[6];
          if (!(l.radius > 0)) return fail("segment " + std::to_string(self) + ": its radius must be positive");
          M44 m = matrix_at(in.floats, size_t(a) + 7);
          if (std::abs(m.determinant()) < 1e-20f)
            return fail("segment " + std::to_string(self) + ": its matrix is singular");
          l.inv = m.inverse();
          l.fwd = m;
          Box3 seg;
          seg.extendBy(l.p0 - V3(l.radius)), seg.extendBy(l.p0 + V3(l.radius));
          seg.extendBy(l.p1 - V3(l.radius)), seg.extendBy(l.p1 + V3(l.radius));
          l.support = transform_box(seg, m);
          l.sigma = stretch(l.inv);
          f->smallest_ = std::min(f->smallest_, l.radius * min_stretch(m));
          break;
        }
        case 1003: {
          int b = 0;
          if (!operand(b)) return fail("the code ends inside an instruction");
          if (a < 0 || size_t(a) >= in.strings.size())
            return fail("repelling plane " + std::to_string(self) + ": string index out of range");
          if (!floats_at(b, 4)) return fail("repelling plane " + std::to_string(self) + ": needs 4 floats");
          l.op = Op::Repeller;
          l.A = in.floats[size_t(b)], l.B = in.floats[size_t(b) + 1];
          l.C = in.floats[size_t(b) + 2], l.D = in.floats[size_t(b) + 3];
          l.to_world = object_to_world;
          std::string why;
          const std::string& name = in.strings[size_t(a)];
          if (maps) l.map = maps(name, &why);
          if (!l.map && warning) {
            if (!warning->empty()) *warning += "; ";
            *warning += "repelling plane " + std::to_string(self) + ": depth map \"" + name +
                        "\" " + (why.empty() ? "cannot be read" : why) + "; it repels nothing";
          }
          break;
        }
        default:
          return fail("unknown primitive field opcode " + std::to_string(op));
      }
      ins.op = l.op;
      ins.leaf = int(f->leaves_.size());
      f->leaves_.push_back(std::move(l));
    } else {
      int n = 0;
      switch (op) {
        case 0: ins.op = Op::Add; break;
        case 1: ins.op = Op::Mul; break;
        case 2: ins.op = Op::Max; break;
        case 3: ins.op = Op::Min; break;
        case 4: ins.op = Op::Sub; n = 2; break;
        case 5: ins.op = Op::Div; n = 2; break;
        case 6: ins.op = Op::Neg; n = 1; break;
        case 7: ins.op = Op::Identity; n = 1; break;
        default: return fail("unknown opcode " + std::to_string(op));
      }
      if (n == 0) {
        if (!operand(n)) return fail("the code ends inside an instruction");
        if (n < 1 || size_t(n) > code.size())
          return fail("instruction " + std::to_string(self) + ": bad operand count " + std::to_string(n));
      }
      for (int k = 0; k < n; ++k) {
        int v = 0;
        if (!operand(v)) return fail("the code ends inside an instruction");
        if (!result_ref(v))
          return fail("instruction " + std::to_string(self) + ": operand " + std::to_string(v) +
                      " is not an earlier instruction");
        ins.args.push_back(v);
      }
    }
    f->prog_.push_back(std::move(ins));
  }
  if (f->prog_.empty()) return fail("the code is empty");
  for (const Leaf& l : f->leaves_)
    if (!l.support.isEmpty()) f->bound_.extendBy(l.support);
  if (f->bound_.isEmpty()) return fail("no ellipsoid or segment bounds the field");
  if (!std::isfinite(f->smallest_)) f->smallest_ = 1;
  if (in.nleaf != f->leaves() && warning) {
    if (!warning->empty()) *warning += "; ";
    *warning += "nleaf is " + std::to_string(in.nleaf) + " but the code has " +
                std::to_string(f->leaves()) + " primitive fields";
  }
  return f;
}

float BlobbyField::leaf_value(const Leaf& l, const V3& p, V3* grad) const {
  switch (l.op) {
    case Op::Constant:
      if (grad) *grad = V3(0);
      return l.c;
    case Op::Ellipsoid:
    case Op::Segment: {
      V3 q;
      l.inv.multVecMatrix(p, q);
      V3 d = q;
      float s2 = 1;
      if (l.op == Op::Segment) {
        V3 e = l.p1 - l.p0;
        float ee = e ^ e, t = ee > 0 ? ((q - l.p0) ^ e) / ee : 0;
        t = std::clamp(t, 0.0f, 1.0f);
        d = q - (l.p0 + e * t);
        s2 = 1.0f / (l.radius * l.radius);
      }
      float r2 = (d ^ d) * s2;
      if (r2 >= 1) {
        if (grad) *grad = V3(0);
        return 0;
      }
      float a = 1 - r2;
      if (grad) {
        // df/dq = -3 a² · 2 d s2; df/dp_i = Σ_j inv[i][j] df/dq_j.
        V3 g = d * (-6 * a * a * s2);
        *grad = V3(l.inv[0][0] * g.x + l.inv[0][1] * g.y + l.inv[0][2] * g.z,
                   l.inv[1][0] * g.x + l.inv[1][1] * g.y + l.inv[1][2] * g.z,
                   l.inv[2][0] * g.x + l.inv[2][1] * g.y + l.inv[2][2] * g.z);
      }
      return a * a * a;
    }
    case Op::Repeller: {
      auto value = [&](const V3& x) {
        if (!l.map) return 0.0f;
        V3 w;
        l.to_world.multVecMatrix(x, w);
        float h;
        if (!l.map->height_above(w, h)) return 0.0f;
        return repulsion(h, l.A, l.B, l.C, l.D);
      };
      float v = value(p);
      if (grad) {
        float e = 1e-3f * std::max(1.0f, std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}));
        *grad = V3(value(p + V3(e, 0, 0)) - value(p - V3(e, 0, 0)),
                   value(p + V3(0, e, 0)) - value(p - V3(0, e, 0)),
                   value(p + V3(0, 0, e)) - value(p - V3(0, 0, e))) /
                (2 * e);
      }
      return v;
    }
    default:
      break;
  }
  if (grad) *grad = V3(0);
  return 0;
}

float BlobbyField::eval(const V3& p, V3* grad, float* weights,
                        const std::vector<char>* active) const {
  thread_local std::vector<float> val;
  thread_local std::vector<V3> gr;
  const size_t n = prog_.size();
  val.resize(n);
  if (grad) gr.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Instr& ins = prog_[i];
    float& v = val[i];
    V3 g(0);
    if (ins.leaf >= 0) {
      if (active && !(*active)[size_t(ins.leaf)]) {
        v = 0;
      } else {
        v = leaf_value(leaves_[size_t(ins.leaf)], p, grad ? &g : nullptr);
      }
      if (weights) weights[ins.leaf] = v;
    } else {
      const auto& a = ins.args;
      switch (ins.op) {
        case Op::Add:
          v = 0;
          for (int k : a) v += val[size_t(k)], g += grad ? gr[size_t(k)] : V3(0);
          break;
        case Op::Mul:
          v = 1;
          for (int k : a) {
            if (grad) g = g * val[size_t(k)] + gr[size_t(k)] * v;
            v *= val[size_t(k)];
          }
          break;
        case Op::Max:
        case Op::Min: {
          size_t best = size_t(a[0]);
          for (int k : a) {
            float x = val[size_t(k)];
            if (ins.op == Op::Max ? x > val[best] : x < val[best]) best = size_t(k);
          }
          v = val[best];
          if (grad) g = gr[best];
          break;
        }
        case Op::Sub:
          v = val[size_t(a[0])] - val[size_t(a[1])];
          if (grad) g = gr[size_t(a[0])] - gr[size_t(a[1])];
          break;
        case Op::Div: {
          float x = val[size_t(a[0])], y = val[size_t(a[1])];
          v = y != 0 ? x / y : 0;
          if (grad && y != 0) g = (gr[size_t(a[0])] * y - gr[size_t(a[1])] * x) / (y * y);
          break;
        }
        case Op::Neg:
          v = -val[size_t(a[0])];
          if (grad) g = -gr[size_t(a[0])];
          break;
        case Op::Identity:
          v = val[size_t(a[0])];
          if (grad) g = gr[size_t(a[0])];
          break;
        default:
          v = 0;
      }
    }
    if (grad) gr[i] = g;
  }
  if (grad) *grad = gr[n - 1];
  return val[n - 1];
}

Interval BlobbyField::leaf_range(const Leaf& l, const Box3& b) const {
  switch (l.op) {
    case Op::Constant:
      return {l.c, l.c};
    case Op::Ellipsoid:
    case Op::Segment: {
      if (!l.support.intersects(b)) return {0, 0};
      // Blob-space distance of the box's points: its centre's, ± the box's radius stretched.
      V3 c = (b.min + b.max) * 0.5f, q;
      float rad = (b.max - b.min).length() * 0.5f * l.sigma;
      l.inv.multVecMatrix(c, q);
      float d = q.length();
      float s = 1;
      if (l.op == Op::Segment) {
        V3 e = l.p1 - l.p0;
        float ee = e ^ e, t = ee > 0 ? std::clamp(((q - l.p0) ^ e) / ee, 0.0f, 1.0f) : 0;
        d = (q - (l.p0 + e * t)).length();
        s = 1.0f / l.radius;
      }
      float rmin = std::max(0.0f, d - rad) * s, rmax = (d + rad) * s;
      return {kernel(rmax * rmax), kernel(rmin * rmin)};
    }
    case Op::Repeller:
      if (!l.map) return {0, 0};
      // The barrier is as low as −B/z at the clamp; the bump at most D (and ≥ 0 outside).
      return {std::min(0.0f, -std::abs(l.B) / kZClamp - std::abs(l.D)), std::max(0.0f, std::abs(l.D))};
    default:
      return {0, 0};
  }
}

Interval BlobbyField::range(const Box3& b) const {
  thread_local std::vector<Interval> r;
  r.resize(prog_.size());
  for (size_t i = 0; i < prog_.size(); ++i) {
    const Instr& ins = prog_[i];
    Interval& v = r[i];
    if (ins.leaf >= 0) {
      v = leaf_range(leaves_[size_t(ins.leaf)], b);
      continue;
    }
    const auto& a = ins.args;
    switch (ins.op) {
      case Op::Add:
        v = {0, 0};
        for (int k : a) v = add(v, r[size_t(k)]);
        break;
      case Op::Mul:
        v = {1, 1};
        for (int k : a) v = mul(v, r[size_t(k)]);
        break;
      case Op::Max:
      case Op::Min:
        v = r[size_t(a[0])];
        for (int k : a) {
          const Interval& x = r[size_t(k)];
          if (ins.op == Op::Max) v = {std::max(v.lo, x.lo), std::max(v.hi, x.hi)};
          else v = {std::min(v.lo, x.lo), std::min(v.hi, x.hi)};
        }
        break;
      case Op::Sub: {
        const Interval &x = r[size_t(a[0])], &y = r[size_t(a[1])];
        v = {x.lo - y.hi, x.hi - y.lo};
        break;
      }
      case Op::Div: {
        const Interval &x = r[size_t(a[0])], &y = r[size_t(a[1])];
        if (y.lo > 0 || y.hi < 0) {
          v = mul(x, {1.0f / y.hi, 1.0f / y.lo});
        } else {
          v = {-kInf, kInf};  // a divisor that may be 0 (where the result is 0) or tiny
          v.lo = std::min(v.lo, 0.0f), v.hi = std::max(v.hi, 0.0f);
        }
        break;
      }
      case Op::Neg:
        v = {-r[size_t(a[0])].hi, -r[size_t(a[0])].lo};
        break;
      case Op::Identity:
        v = r[size_t(a[0])];
        break;
      default:
        v = {-kInf, kInf};
    }
    if (std::isnan(v.lo) || std::isnan(v.hi)) v = {-kInf, kInf};
  }
  return r.back();
}

std::vector<char> BlobbyField::active_in(const Box3& b) const {
  std::vector<char> a(leaves_.size(), 1);
  for (size_t i = 0; i < leaves_.size(); ++i) {
    const Leaf& l = leaves_[i];
    if ((l.op == Op::Ellipsoid || l.op == Op::Segment) && !l.support.intersects(b)) a[i] = 0;
  }
  return a;
}

}  // namespace dice::detail

namespace dice::detail {

bool BlobbyField::same_program(const BlobbyField& o) const {
  if (prog_.size() != o.prog_.size() || leaves_.size() != o.leaves_.size()) return false;
  for (size_t i = 0; i < prog_.size(); ++i)
    if (prog_[i].op != o.prog_[i].op || prog_[i].leaf != o.prog_[i].leaf ||
        prog_[i].args != o.prog_[i].args)
      return false;
  for (size_t i = 0; i < leaves_.size(); ++i)
    if (leaves_[i].op != o.leaves_[i].op) return false;
  return true;
}

V3 BlobbyField::carry(int i, const BlobbyField& later, const V3& p) const {
  const Leaf& a = leaves_[size_t(i)];
  const Leaf& b = later.leaves_[size_t(i)];
  if (a.op != Op::Ellipsoid && a.op != Op::Segment) return p;
  V3 q, r;
  a.inv.multVecMatrix(p, q);
  if (a.op == Op::Segment) {
    const V3 e = a.p1 - a.p0;
    const float ee = e ^ e, t = ee > 0 ? std::clamp(((q - a.p0) ^ e) / ee, 0.0f, 1.0f) : 0.0f;
    const V3 d = q - (a.p0 + e * t);
    q = b.p0 + (b.p1 - b.p0) * t + d * (b.radius / a.radius);
  }
  b.fwd.multVecMatrix(q, r);
  return r;
}

Box3 BlobbyField::carry_box(int i, const BlobbyField& later, const Box3& box) const {
  const Leaf& a = leaves_[size_t(i)];
  const Leaf& b = later.leaves_[size_t(i)];
  if (box.isEmpty() || (a.op != Op::Ellipsoid && a.op != Op::Segment)) return box;
  if (a.op == Op::Ellipsoid) return transform_box(box, a.inv * b.fwd);  // affine: the corners
  // A segment: every carried point is within (r_b / r_a) * D of the later axis, D the box's
  // largest blob-space distance from the earlier axis.
  const Box3 q = transform_box(box, a.inv);
  const V3 c = (q.min + q.max) * 0.5f;
  const V3 e = a.p1 - a.p0;
  const float ee = e ^ e, t = ee > 0 ? std::clamp(((c - a.p0) ^ e) / ee, 0.0f, 1.0f) : 0.0f;
  const float dist = (c - (a.p0 + e * t)).length() + (q.max - q.min).length() * 0.5f;
  const float reach = dist * (b.radius / a.radius);
  Box3 seg;
  seg.extendBy(b.p0 - V3(reach)), seg.extendBy(b.p0 + V3(reach));
  seg.extendBy(b.p1 - V3(reach)), seg.extendBy(b.p1 + V3(reach));
  return transform_box(seg, b.fwd);
}

}  // namespace dice::detail
