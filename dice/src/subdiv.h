// Internal: SubdivisionMesh through OpenSubdiv (subdiv.cpp). No OpenSubdiv type appears here.
//
//   RIB mesh + tags --Far::TopologyRefiner--> SubdivMesh (shared by every piece)
//   SubdivGroup [faces f0, f1) --split--> halves ... one face --> a SurfacePiece per sub-face
//   (quads: one; n-gons: n quadrilateral sub-faces), evaluated on the limit surface (Bfr)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "surface.h"

namespace dice::detail {

struct SubdivInput {
  std::string scheme;  // "catmull-clark", "loop" or "bilinear"
  std::vector<int> nverts, verts;
  std::vector<std::string> tags;
  std::vector<int> nargs, intargs;  // two counts per tag
  std::vector<float> floatargs;
  std::vector<V3> P;
};

// Appends one root primitive for the whole mesh. Returns false (with `error`) when the mesh
// cannot be built; `warning` reports what was dropped from a mesh that could (e.g. faces
// without a limit surface, unknown tags).
bool build_subdivision_mesh(const SubdivInput& in, const std::shared_ptr<const PrimitiveInfo>& info,
                            uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                            std::string* error, std::string* warning);

}  // namespace dice::detail
