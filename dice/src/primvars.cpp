// Primitive variables: from a typed RIB ParamList to the PrimitiveInfo shared by a primitive's
// pieces (P/Pw/Pz become positions; N, Cs, Os, s, t, st are recognised as standard).
#include <cmath>

#include "surface.h"

namespace dice::detail {

namespace {
VarType var_type(ribparse::ParamType t) {
  using PT = ribparse::ParamType;
  switch (t) {
    case PT::Color: return VarType::Color;
    case PT::Point:
    case PT::HPoint: return VarType::Point;
    case PT::Vector: return VarType::Vector;
    case PT::Normal: return VarType::Normal;
    case PT::Matrix: return VarType::Matrix;
    case PT::String: return VarType::String;
    default: return VarType::Float;
  }
}
}  // namespace

std::shared_ptr<PrimitiveInfo> make_info(const ribparse::ParamList& params, const M44& to_camera,
                                         std::shared_ptr<const Attributes> attrs) {
  auto info = std::make_shared<PrimitiveInfo>();
  info->to_camera = to_camera;
  info->normal_to_camera = to_camera.inverse().transposed();
  // Normals are dPdu×dPdv in camera space, flipped where the current orientation differs from
  // the handedness of the current coordinate system (camera space is left-handed).
  bool cs_rh = to_camera.determinant() < 0;
  bool orient_rh = attrs && attrs->orientation_rh;
  info->flip_normals = cs_rh != orient_rh;
  info->attrs = std::move(attrs);
  for (const ribparse::Param& p : params) {
    if (p.name == "P" || p.name == "Pw" || p.name == "Pz" || p.name == "Np") {
      p.looked_up = true;
      continue;
    }
    p.looked_up = true;
    PrimvarSource s;
    s.name = p.name;
    s.type = var_type(p.type);
    s.cls = p.storage;
    s.array_size = p.array_size;
    if (p.type == ribparse::ParamType::String) {
      s.strings = p.strings;
      s.components = 1;
    } else if (p.type == ribparse::ParamType::HPoint) {
      // hpoint: divide by w, 3 floats per element remain.
      s.components = 3 * p.array_size;
      size_t items = p.floats.size() / 4;
      s.values.reserve(items * 3);
      for (size_t i = 0; i < items; ++i) {
        float w = p.floats[i * 4 + 3];
        float iw = w != 0 ? 1.0f / w : 1.0f;
        for (int c = 0; c < 3; ++c) s.values.push_back(p.floats[i * 4 + size_t(c)] * iw);
      }
    } else if (p.type == ribparse::ParamType::Integer || p.type == ribparse::ParamType::Bool) {
      s.components = p.components * p.array_size;
      s.values.assign(p.ints.begin(), p.ints.end());
    } else {
      s.components = p.components * p.array_size;
      s.values = p.floats;
    }
    int index = int(info->vars.size());
    if (s.name == "N" && s.components == 3) info->iN = index;
    else if (s.name == "Cs" && s.components >= 3) info->iCs = index;
    else if (s.name == "Os" && s.components >= 3) info->iOs = index;
    else if (s.name == "s" && s.components == 1) info->is = index;
    else if (s.name == "t" && s.components == 1) info->it = index;
    else if (s.name == "st" && s.components == 2) info->ist = index;
    info->vars.push_back(std::move(s));
  }
  return info;
}

std::vector<V3> read_positions(const ribparse::ParamList& params, int nu, int nv) {
  std::vector<V3> out;
  if (auto p = params.find("P"); p && p->floats.size() >= 3) {
    out.resize(p->floats.size() / 3);
    for (size_t i = 0; i < out.size(); ++i)
      out[i] = V3(p->floats[i * 3], p->floats[i * 3 + 1], p->floats[i * 3 + 2]);
  } else if (auto pw = params.find("Pw"); pw && pw->floats.size() >= 4) {
    out.resize(pw->floats.size() / 4);
    for (size_t i = 0; i < out.size(); ++i) {
      float w = pw->floats[i * 4 + 3];
      float iw = w != 0 ? 1.0f / w : 1.0f;
      out[i] = V3(pw->floats[i * 4], pw->floats[i * 4 + 1], pw->floats[i * 4 + 2]) * iw;
    }
  } else if (auto pz = params.find("Pz"); pz && nu > 1 && nv > 1 &&
                                          pz->floats.size() == size_t(nu) * size_t(nv)) {
    // Height field: x and y are the surface parameters.
    out.resize(pz->floats.size());
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i)
        out[size_t(j * nu + i)] =
            V3(float(i) / float(nu - 1), float(j) / float(nv - 1), pz->floats[size_t(j * nu + i)]);
  }
  return out;
}

}  // namespace dice::detail
