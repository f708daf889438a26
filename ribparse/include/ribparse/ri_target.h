// RiTarget: the contract between the RIB parser and whatever consumes a scene.
//
//   RIB bytes --ribparse::Parser--> RiTarget calls (one virtual method per RIB request)
//                                     |-- dice::SceneBuilder  (builds the renderer's Scene)
//                                     `-- ribparse::RibWriter (catrib: writes RIB back out)
//
// By the time a method is called the parser has already checked the request: argument count
// and types, that it is legal in the current block (WorldBegin/AttributeBegin/... nesting),
// the parameter list typed (standard tokens, Declare, inline declarations) and its value
// counts per storage class against the primitive's topology, and indices in range. A request
// that fails any check is reported to the DiagnosticSink and never reaches the target. Lenient
// forms (a parameter given twice, extra values, PatchMesh "nowrap", degenerate
// PointsGeneralPolygons loops) are reported as warnings and reach the target corrected.
// Every method receives the SourceLoc of its request keyword. Every default does nothing, so a
// target overrides only what it needs.
//
// Conventions:
//  * Light and object handles may be integers or strings in RIB; they arrive as strings
//    (an integer handle 3 becomes "3").
//  * Matrices are 16 floats, row-major, RenderMan's row-vector convention (as written in RIB).
//  * Named filters, bases and tokens keep their RIB spelling ("catmull-rom", "b-spline").
//  * ReadArchive is expanded inside the parser (the target sees the archive's requests between
//    archive_enter / archive_leave); with ParseOptions::expand_archives off it is passed on as
//    read_archive instead. Inline archives (ArchiveBegin/End) likewise: recorded and replayed
//    when expanding, passed through (archive_begin ... archive_end) when not.
//  * IfBegin/ElseIf/Else/IfEnd are evaluated by the parser; the target only sees the
//    requests of the branch taken.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>

#include "ribparse/diagnostics.h"
#include "ribparse/param_list.h"

namespace ribparse {

using Matrix = std::array<float, 16>;
using Bound = std::array<float, 6>;  // xmin xmax ymin ymax zmin zmax

// A cubic basis: its 16 values, and the RIB name when it was given by name ("bezier",
// "b-spline", "catmull-rom", "hermite", "power"), empty when given as a matrix.
struct Basis {
  Matrix m{};
  std::string name;
};
// The five standard bases of RiBasis; returns false for an unknown name.
bool standard_basis(std::string_view name, Basis* out);
// The default step of a standard basis (bezier 3, b-spline 1, catmull-rom 1, hermite 2, power 4).
int standard_basis_step(std::string_view name);

class RiTarget {
 public:
  virtual ~RiTarget();

  // ---- structure, declarations, protocol ----
  virtual void version(const SourceLoc& loc, float version) {}
  // `##` structure comment, text after the two hashes (e.g. "RenderMan RIB-Structure 1.1").
  virtual void structure_comment(const SourceLoc& loc, std::string_view text) {}
  // The declaration as written, and parsed.
  virtual void declare(const SourceLoc& loc, std::string_view name, std::string_view declaration,
                       const Declaration& parsed) {}
  virtual void error_handler(const SourceLoc& loc, std::string_view name) {}

  // ---- frame and world blocks ----
  virtual void frame_begin(const SourceLoc& loc, int frame) {}
  virtual void frame_end(const SourceLoc& loc) {}
  virtual void world_begin(const SourceLoc& loc) {}
  virtual void world_end(const SourceLoc& loc) {}

  // ---- camera options ----
  virtual void format(const SourceLoc& loc, int xres, int yres, float pixel_aspect) {}
  virtual void frame_aspect_ratio(const SourceLoc& loc, float aspect) {}
  virtual void screen_window(const SourceLoc& loc, float left, float right, float bottom,
                             float top) {}
  virtual void crop_window(const SourceLoc& loc, float xmin, float xmax, float ymin, float ymax) {}
  virtual void projection(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void clipping(const SourceLoc& loc, float hither, float yon) {}
  virtual void clipping_plane(const SourceLoc& loc, float x, float y, float z, float nx, float ny,
                              float nz) {}
  // `DepthOfField` with no arguments (pinhole) arrives as fstop = 1e38, focal values 0.
  virtual void depth_of_field(const SourceLoc& loc, float fstop, float focal_length,
                              float focal_distance) {}
  virtual void shutter(const SourceLoc& loc, float open, float close) {}

  // ---- display options ----
  virtual void pixel_variance(const SourceLoc& loc, float variance) {}
  virtual void pixel_samples(const SourceLoc& loc, float xsamples, float ysamples) {}
  virtual void pixel_filter(const SourceLoc& loc, std::string_view filter, float xwidth,
                            float ywidth) {}
  virtual void exposure(const SourceLoc& loc, float gain, float gamma) {}
  virtual void imager(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void quantize(const SourceLoc& loc, std::string_view type, int one, int min, int max,
                        float dither_amplitude) {}
  virtual void display(const SourceLoc& loc, std::string_view name, std::string_view type,
                       std::string_view mode, const ParamList& params) {}
  // Extension: `DisplayChannel "varying color Ci" ...params`.
  virtual void display_channel(const SourceLoc& loc, std::string_view channel,
                               const ParamList& params) {}

  // ---- additional and implementation options ----
  virtual void hider(const SourceLoc& loc, std::string_view type, const ParamList& params) {}
  // nRGB has n*3 values, RGBn 3*n; n = nRGB.size() / 3.
  virtual void color_samples(const SourceLoc& loc, std::span<const float> nRGB,
                             std::span<const float> RGBn) {}
  virtual void relative_detail(const SourceLoc& loc, float detail) {}
  virtual void option(const SourceLoc& loc, std::string_view name, const ParamList& params) {}

  // ---- attribute blocks and shading attributes ----
  virtual void attribute_begin(const SourceLoc& loc) {}
  virtual void attribute_end(const SourceLoc& loc) {}
  virtual void color(const SourceLoc& loc, std::span<const float> c) {}    // ncomps values
  virtual void opacity(const SourceLoc& loc, std::span<const float> c) {}  // ncomps values
  // s1 t1 s2 t2 s3 t3 s4 t4
  virtual void texture_coordinates(const SourceLoc& loc, const std::array<float, 8>& st) {}
  virtual void light_source(const SourceLoc& loc, std::string_view name, std::string_view handle,
                            const ParamList& params) {}
  virtual void area_light_source(const SourceLoc& loc, std::string_view name,
                                 std::string_view handle, const ParamList& params) {}
  virtual void illuminate(const SourceLoc& loc, std::string_view handle, bool on) {}
  virtual void surface(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void displacement(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void atmosphere(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void interior(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void exterior(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  // Extensions: shader layers (type is "surface", "displacement", ...).
  virtual void shader_layer(const SourceLoc& loc, std::string_view type, std::string_view name,
                            std::string_view layer_name, const ParamList& params) {}
  virtual void connect_shader_layers(const SourceLoc& loc, std::string_view type,
                                     std::string_view layer1, std::string_view variable1,
                                     std::string_view layer2, std::string_view variable2) {}
  virtual void shading_rate(const SourceLoc& loc, float size) {}
  virtual void shading_interpolation(const SourceLoc& loc, std::string_view type) {}
  virtual void matte(const SourceLoc& loc, bool on) {}

  // ---- geometry attributes ----
  virtual void bound(const SourceLoc& loc, const Bound& b) {}
  virtual void detail(const SourceLoc& loc, const Bound& b) {}
  virtual void detail_range(const SourceLoc& loc, float min_visible, float lower_transition,
                            float upper_transition, float max_visible) {}
  virtual void geometric_approximation(const SourceLoc& loc, std::string_view type, float value) {}
  virtual void orientation(const SourceLoc& loc, std::string_view orientation) {}
  virtual void reverse_orientation(const SourceLoc& loc) {}
  virtual void sides(const SourceLoc& loc, int sides) {}
  virtual void attribute(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void basis(const SourceLoc& loc, const Basis& u, int ustep, const Basis& v, int vstep) {}
  // Trim loops for NuPatch: ncurves.size() loops.
  virtual void trim_curve(const SourceLoc& loc, std::span<const int> ncurves,
                          std::span<const int> order, std::span<const float> knot,
                          std::span<const float> min, std::span<const float> max,
                          std::span<const int> n, std::span<const float> u,
                          std::span<const float> v, std::span<const float> w) {}

  // ---- transformations ----
  virtual void identity(const SourceLoc& loc) {}
  virtual void transform(const SourceLoc& loc, const Matrix& m) {}
  virtual void concat_transform(const SourceLoc& loc, const Matrix& m) {}
  virtual void perspective(const SourceLoc& loc, float fov) {}
  virtual void translate(const SourceLoc& loc, float dx, float dy, float dz) {}
  virtual void rotate(const SourceLoc& loc, float angle, float dx, float dy, float dz) {}
  virtual void scale(const SourceLoc& loc, float sx, float sy, float sz) {}
  virtual void skew(const SourceLoc& loc, float angle, float dx1, float dy1, float dz1, float dx2,
                    float dy2, float dz2) {}
  virtual void coordinate_system(const SourceLoc& loc, std::string_view space) {}
  virtual void coord_sys_transform(const SourceLoc& loc, std::string_view space) {}
  virtual void transform_begin(const SourceLoc& loc) {}
  virtual void transform_end(const SourceLoc& loc) {}

  // ---- primitives (values per storage class already validated) ----
  virtual void polygon(const SourceLoc& loc, int nvertices, const ParamList& params) {}
  virtual void general_polygon(const SourceLoc& loc, std::span<const int> nvertices,
                               const ParamList& params) {}
  virtual void points_polygons(const SourceLoc& loc, std::span<const int> nvertices,
                               std::span<const int> vertices, const ParamList& params) {}
  virtual void points_general_polygons(const SourceLoc& loc, std::span<const int> nloops,
                                       std::span<const int> nvertices,
                                       std::span<const int> vertices, const ParamList& params) {}
  virtual void patch(const SourceLoc& loc, std::string_view type, const ParamList& params) {}
  virtual void patch_mesh(const SourceLoc& loc, std::string_view type, int nu,
                          std::string_view uwrap, int nv, std::string_view vwrap,
                          const ParamList& params) {}
  virtual void nu_patch(const SourceLoc& loc, int nu, int uorder, std::span<const float> uknot,
                        float umin, float umax, int nv, int vorder, std::span<const float> vknot,
                        float vmin, float vmax, const ParamList& params) {}
  virtual void subdivision_mesh(const SourceLoc& loc, std::string_view scheme,
                                std::span<const int> nvertices, std::span<const int> vertices,
                                std::span<const std::string> tags, std::span<const int> nargs,
                                std::span<const int> intargs, std::span<const float> floatargs,
                                const ParamList& params) {}
  virtual void sphere(const SourceLoc& loc, float radius, float zmin, float zmax, float thetamax,
                      const ParamList& params) {}
  virtual void cone(const SourceLoc& loc, float height, float radius, float thetamax,
                    const ParamList& params) {}
  virtual void cylinder(const SourceLoc& loc, float radius, float zmin, float zmax, float thetamax,
                        const ParamList& params) {}
  virtual void hyperboloid(const SourceLoc& loc, const std::array<float, 3>& point1,
                           const std::array<float, 3>& point2, float thetamax,
                           const ParamList& params) {}
  virtual void paraboloid(const SourceLoc& loc, float rmax, float zmin, float zmax, float thetamax,
                          const ParamList& params) {}
  virtual void disk(const SourceLoc& loc, float height, float radius, float thetamax,
                    const ParamList& params) {}
  virtual void torus(const SourceLoc& loc, float major_radius, float minor_radius, float phimin,
                     float phimax, float thetamax, const ParamList& params) {}
  virtual void points(const SourceLoc& loc, int npoints, const ParamList& params) {}
  virtual void curves(const SourceLoc& loc, std::string_view type, std::span<const int> nvertices,
                      std::string_view wrap, const ParamList& params) {}
  virtual void blobby(const SourceLoc& loc, int nleaf, std::span<const int> code,
                      std::span<const float> floats, std::span<const std::string> strings,
                      const ParamList& params) {}
  // "DelayedReadArchive" / "RunProgram" / "DynamicLoad" (or another name) with its arguments.
  virtual void procedural(const SourceLoc& loc, std::string_view name,
                          std::span<const std::string> args, const Bound& bound) {}
  virtual void geometry(const SourceLoc& loc, std::string_view type, const ParamList& params) {}

  // ---- solids, retained objects, motion ----
  virtual void solid_begin(const SourceLoc& loc, std::string_view operation) {}
  virtual void solid_end(const SourceLoc& loc) {}
  virtual void object_begin(const SourceLoc& loc, std::string_view handle) {}
  virtual void object_end(const SourceLoc& loc) {}
  virtual void object_instance(const SourceLoc& loc, std::string_view handle) {}
  virtual void motion_begin(const SourceLoc& loc, std::span<const float> times) {}
  virtual void motion_end(const SourceLoc& loc) {}

  // ---- texture-making utilities ----
  virtual void make_texture(const SourceLoc& loc, std::string_view picture,
                            std::string_view texture, std::string_view swrap,
                            std::string_view twrap, std::string_view filter, float swidth,
                            float twidth, const ParamList& params) {}
  virtual void make_lat_long_environment(const SourceLoc& loc, std::string_view picture,
                                         std::string_view texture, std::string_view filter,
                                         float swidth, float twidth, const ParamList& params) {}
  // faces: px nx py ny pz nz
  virtual void make_cube_face_environment(const SourceLoc& loc, std::span<const std::string> faces,
                                          std::string_view texture, float fov,
                                          std::string_view filter, float swidth, float twidth,
                                          const ParamList& params) {}
  virtual void make_shadow(const SourceLoc& loc, std::string_view picture, std::string_view texture,
                           const ParamList& params) {}
  // Extension (Aqsis): several shadow maps into one occlusion map.
  virtual void make_occlusion(const SourceLoc& loc, std::span<const std::string> pictures,
                              std::string_view texture, const ParamList& params) {}

  // ---- resources (extension) ----
  virtual void resource(const SourceLoc& loc, std::string_view handle, std::string_view type,
                        const ParamList& params) {}
  virtual void resource_begin(const SourceLoc& loc) {}
  virtual void resource_end(const SourceLoc& loc) {}

  // ---- requests known by name but outside RISpec 3.2 ----
  // GeometricRepresentation, Camera, PixelSampleImager, Shader, System, ScopedCoordinateSystem,
  // Bxdf, Pattern, Light, Integrator, DisplayFilter, SampleFilter (PRMan, BMRT and later
  // RISpec versions): the request's name, its string arguments in order and its parameter list.
  virtual void extension_request(const SourceLoc& loc, std::string_view request,
                                 std::span<const std::string> args, const ParamList& params) {}

  // ---- archives ----
  // Only when not expanding (ParseOptions::expand_archives == false).
  virtual void read_archive(const SourceLoc& loc, std::string_view name, const ParamList& params) {}
  virtual void archive_begin(const SourceLoc& loc, std::string_view name, const ParamList& params) {
  }
  virtual void archive_end(const SourceLoc& loc) {}
  // Observation while expanding: the requests of `resolved_path` (or of the inline archive
  // `name`) follow until archive_leave.
  virtual void archive_enter(const SourceLoc& loc, std::string_view name,
                             std::string_view resolved_path) {}
  virtual void archive_leave(const SourceLoc& loc, std::string_view name) {}
};

}  // namespace ribparse
