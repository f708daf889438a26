// SceneBuilder: the RiTarget that turns RIB requests into Scenes, one per WorldBegin/WorldEnd.
//
//   ribparse::Parser --RiTarget calls--> SceneBuilder --WorldEnd--> FrameCallback(Scene&)
//
// It keeps the whole graphics state of RISpec §4: the options (saved and restored by
// FrameBegin/FrameEnd), the attribute stack (with the transform, the light list and the
// shaders), the transform stack, named coordinate systems, retained objects
// (ObjectBegin/End, ObjectInstance), light handles, motion blocks (moving transforms and
// deforming primitives), solids (the CSG tree) and level of detail. Valid requests it does not
// support (Blobby, ...) are reported once each, by name, as warnings, and otherwise ignored (the
// spec's fallbacks).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "dice/scene.h"
#include "ribparse/ri_target.h"

namespace dice {

struct ProceduralState;  // dice/src/procedural.h
namespace detail {
struct PrimitiveInfo;
}
struct MapRequest;

class SceneBuilder : public ribparse::RiTarget {
 public:
  // Called at each WorldEnd with the finished scene (the builder keeps nothing of it).
  using FrameCallback = std::function<void(Scene& scene)>;
  SceneBuilder(ribparse::DiagnosticSink& sink, FrameCallback on_frame);
  ~SceneBuilder() override;

  // The RIB file being read (scene.rib_path; shader search relative to it).
  void set_rib_path(std::string path) { rib_path_ = std::move(path); }
  // Options applied before the RIB's own (buffy render --crop). Crop in NDC fractions.
  void override_crop(float x0, float x1, float y0, float y1);
  int frames_emitted() const { return frames_; }
  // Components of a name given to Declare (or an inline declaration seen in a Display), 0 if
  // unknown: the AOV lookup for display modes naming output variables.
  int declared_components(std::string_view name) const;
  int errors() const { return errors_; }
  // RunProgram / DynamicLoad procedurals are allowed (buffy render --allow-programs); the RIB
  // can allow them too with Option "user" "allowrunprogram" [1].
  void allow_programs(bool on) { allow_programs_ = on; }

  // Procedural contents (procedural.cpp): starts this fresh builder inside a world block with
  // `state`; WorldBegin/WorldEnd are then ignored and primitives are kept, not emitted.
  void begin_procedural(std::shared_ptr<const ProceduralState> state);
  // The primitives made since begin_procedural.
  std::vector<PrimitivePtr> take_primitives();

  // ---- RiTarget ----
  void declare(const ribparse::SourceLoc& loc, std::string_view name, std::string_view declaration,
               const ribparse::Declaration& parsed) override;
  void frame_begin(const ribparse::SourceLoc& loc, int frame) override;
  void frame_end(const ribparse::SourceLoc& loc) override;
  void world_begin(const ribparse::SourceLoc& loc) override;
  void world_end(const ribparse::SourceLoc& loc) override;
  void format(const ribparse::SourceLoc& loc, int xres, int yres, float pixel_aspect) override;
  void frame_aspect_ratio(const ribparse::SourceLoc& loc, float aspect) override;
  void screen_window(const ribparse::SourceLoc& loc, float l, float r, float b, float t) override;
  void crop_window(const ribparse::SourceLoc& loc, float x0, float x1, float y0, float y1) override;
  void projection(const ribparse::SourceLoc& loc, std::string_view name,
                  const ribparse::ParamList& params) override;
  void clipping(const ribparse::SourceLoc& loc, float hither, float yon) override;
  void clipping_plane(const ribparse::SourceLoc& loc, float x, float y, float z, float nx,
                      float ny, float nz) override;
  void depth_of_field(const ribparse::SourceLoc& loc, float fstop, float fl, float fd) override;
  void shutter(const ribparse::SourceLoc& loc, float open, float close) override;
  void pixel_variance(const ribparse::SourceLoc& loc, float variance) override;
  void pixel_samples(const ribparse::SourceLoc& loc, float xs, float ys) override;
  void pixel_filter(const ribparse::SourceLoc& loc, std::string_view filter, float xw,
                    float yw) override;
  void exposure(const ribparse::SourceLoc& loc, float gain, float gamma) override;
  void imager(const ribparse::SourceLoc& loc, std::string_view name,
              const ribparse::ParamList& params) override;
  void quantize(const ribparse::SourceLoc& loc, std::string_view type, int one, int min, int max,
                float dither) override;
  void display(const ribparse::SourceLoc& loc, std::string_view name, std::string_view type,
               std::string_view mode, const ribparse::ParamList& params) override;
  void hider(const ribparse::SourceLoc& loc, std::string_view type,
             const ribparse::ParamList& params) override;
  // DisplayChannel "color Ci_diffuse": the channel's type, for Display modes that name it.
  void display_channel(const ribparse::SourceLoc& loc, std::string_view channel,
                       const ribparse::ParamList& params) override;
  void color_samples(const ribparse::SourceLoc& loc, std::span<const float> nRGB,
                     std::span<const float> RGBn) override;
  void relative_detail(const ribparse::SourceLoc& loc, float detail) override;
  void option(const ribparse::SourceLoc& loc, std::string_view name,
              const ribparse::ParamList& params) override;

  void extension_request(const ribparse::SourceLoc& loc, std::string_view request,
                         std::span<const std::string> args,
                         const ribparse::ParamList& params) override;

  void attribute_begin(const ribparse::SourceLoc& loc) override;
  void attribute_end(const ribparse::SourceLoc& loc) override;
  void color(const ribparse::SourceLoc& loc, std::span<const float> c) override;
  void opacity(const ribparse::SourceLoc& loc, std::span<const float> c) override;
  void texture_coordinates(const ribparse::SourceLoc& loc, const std::array<float, 8>& st) override;
  void light_source(const ribparse::SourceLoc& loc, std::string_view name, std::string_view handle,
                    const ribparse::ParamList& params) override;
  void area_light_source(const ribparse::SourceLoc& loc, std::string_view name,
                         std::string_view handle, const ribparse::ParamList& params) override;
  void illuminate(const ribparse::SourceLoc& loc, std::string_view handle, bool on) override;
  void surface(const ribparse::SourceLoc& loc, std::string_view name,
               const ribparse::ParamList& params) override;
  void displacement(const ribparse::SourceLoc& loc, std::string_view name,
                    const ribparse::ParamList& params) override;
  void atmosphere(const ribparse::SourceLoc& loc, std::string_view name,
                  const ribparse::ParamList& params) override;
  void interior(const ribparse::SourceLoc& loc, std::string_view name,
                const ribparse::ParamList& params) override;
  void exterior(const ribparse::SourceLoc& loc, std::string_view name,
                const ribparse::ParamList& params) override;
  void shading_rate(const ribparse::SourceLoc& loc, float size) override;
  void shading_interpolation(const ribparse::SourceLoc& loc, std::string_view type) override;
  void matte(const ribparse::SourceLoc& loc, bool on) override;
  void bound(const ribparse::SourceLoc& loc, const ribparse::Bound& b) override;
  void detail(const ribparse::SourceLoc& loc, const ribparse::Bound& b) override;
  void detail_range(const ribparse::SourceLoc& loc, float minv, float lowt, float upt,
                    float maxv) override;
  void geometric_approximation(const ribparse::SourceLoc& loc, std::string_view type,
                               float value) override;
  void orientation(const ribparse::SourceLoc& loc, std::string_view o) override;
  void reverse_orientation(const ribparse::SourceLoc& loc) override;
  void sides(const ribparse::SourceLoc& loc, int sides) override;
  void attribute(const ribparse::SourceLoc& loc, std::string_view name,
                 const ribparse::ParamList& params) override;
  void basis(const ribparse::SourceLoc& loc, const ribparse::Basis& u, int ustep,
             const ribparse::Basis& v, int vstep) override;
  void trim_curve(const ribparse::SourceLoc& loc, std::span<const int> ncurves,
                  std::span<const int> order, std::span<const float> knot,
                  std::span<const float> min, std::span<const float> max, std::span<const int> n,
                  std::span<const float> u, std::span<const float> v,
                  std::span<const float> w) override;

  void identity(const ribparse::SourceLoc& loc) override;
  void transform(const ribparse::SourceLoc& loc, const ribparse::Matrix& m) override;
  void concat_transform(const ribparse::SourceLoc& loc, const ribparse::Matrix& m) override;
  void perspective(const ribparse::SourceLoc& loc, float fov) override;
  void translate(const ribparse::SourceLoc& loc, float dx, float dy, float dz) override;
  void rotate(const ribparse::SourceLoc& loc, float angle, float dx, float dy, float dz) override;
  void scale(const ribparse::SourceLoc& loc, float sx, float sy, float sz) override;
  void skew(const ribparse::SourceLoc& loc, float angle, float dx1, float dy1, float dz1,
            float dx2, float dy2, float dz2) override;
  void coordinate_system(const ribparse::SourceLoc& loc, std::string_view space) override;
  void coord_sys_transform(const ribparse::SourceLoc& loc, std::string_view space) override;
  void transform_begin(const ribparse::SourceLoc& loc) override;
  void transform_end(const ribparse::SourceLoc& loc) override;

  void polygon(const ribparse::SourceLoc& loc, int nvertices,
               const ribparse::ParamList& params) override;
  void general_polygon(const ribparse::SourceLoc& loc, std::span<const int> nvertices,
                       const ribparse::ParamList& params) override;
  void points_polygons(const ribparse::SourceLoc& loc, std::span<const int> nvertices,
                       std::span<const int> vertices, const ribparse::ParamList& params) override;
  void points_general_polygons(const ribparse::SourceLoc& loc, std::span<const int> nloops,
                               std::span<const int> nvertices, std::span<const int> vertices,
                               const ribparse::ParamList& params) override;
  void patch(const ribparse::SourceLoc& loc, std::string_view type,
             const ribparse::ParamList& params) override;
  void patch_mesh(const ribparse::SourceLoc& loc, std::string_view type, int nu,
                  std::string_view uwrap, int nv, std::string_view vwrap,
                  const ribparse::ParamList& params) override;
  void nu_patch(const ribparse::SourceLoc& loc, int nu, int uorder, std::span<const float> uknot,
                float umin, float umax, int nv, int vorder, std::span<const float> vknot,
                float vmin, float vmax, const ribparse::ParamList& params) override;
  void subdivision_mesh(const ribparse::SourceLoc& loc, std::string_view scheme,
                        std::span<const int> nvertices, std::span<const int> vertices,
                        std::span<const std::string> tags, std::span<const int> nargs,
                        std::span<const int> intargs, std::span<const float> floatargs,
                        const ribparse::ParamList& params) override;
  void sphere(const ribparse::SourceLoc& loc, float radius, float zmin, float zmax,
              float thetamax, const ribparse::ParamList& params) override;
  void cone(const ribparse::SourceLoc& loc, float height, float radius, float thetamax,
            const ribparse::ParamList& params) override;
  void cylinder(const ribparse::SourceLoc& loc, float radius, float zmin, float zmax,
                float thetamax, const ribparse::ParamList& params) override;
  void hyperboloid(const ribparse::SourceLoc& loc, const std::array<float, 3>& p1,
                   const std::array<float, 3>& p2, float thetamax,
                   const ribparse::ParamList& params) override;
  void paraboloid(const ribparse::SourceLoc& loc, float rmax, float zmin, float zmax,
                  float thetamax, const ribparse::ParamList& params) override;
  void disk(const ribparse::SourceLoc& loc, float height, float radius, float thetamax,
            const ribparse::ParamList& params) override;
  void torus(const ribparse::SourceLoc& loc, float rmaj, float rmin, float phimin, float phimax,
             float thetamax, const ribparse::ParamList& params) override;
  void points(const ribparse::SourceLoc& loc, int npoints, const ribparse::ParamList& params) override;
  void curves(const ribparse::SourceLoc& loc, std::string_view type, std::span<const int> nvertices,
              std::string_view wrap, const ribparse::ParamList& params) override;
  void blobby(const ribparse::SourceLoc& loc, int nleaf, std::span<const int> code,
              std::span<const float> floats, std::span<const std::string> strings,
              const ribparse::ParamList& params) override;
  void procedural(const ribparse::SourceLoc& loc, std::string_view name,
                  std::span<const std::string> args, const ribparse::Bound& bound) override;
  void geometry(const ribparse::SourceLoc& loc, std::string_view type,
                const ribparse::ParamList& params) override;
  void solid_begin(const ribparse::SourceLoc& loc, std::string_view operation) override;
  void solid_end(const ribparse::SourceLoc& loc) override;
  void object_begin(const ribparse::SourceLoc& loc, std::string_view handle) override;
  void object_end(const ribparse::SourceLoc& loc) override;
  void object_instance(const ribparse::SourceLoc& loc, std::string_view handle) override;
  void motion_begin(const ribparse::SourceLoc& loc, std::span<const float> times) override;
  void motion_end(const ribparse::SourceLoc& loc) override;
  void make_texture(const ribparse::SourceLoc& loc, std::string_view picture,
                    std::string_view texture, std::string_view swrap, std::string_view twrap,
                    std::string_view filter, float swidth, float twidth,
                    const ribparse::ParamList& params) override;
  void make_lat_long_environment(const ribparse::SourceLoc& loc, std::string_view picture,
                                 std::string_view texture, std::string_view filter, float swidth,
                                 float twidth, const ribparse::ParamList& params) override;
  void make_cube_face_environment(const ribparse::SourceLoc& loc,
                                  std::span<const std::string> faces, std::string_view texture,
                                  float fov, std::string_view filter, float swidth, float twidth,
                                  const ribparse::ParamList& params) override;
  void make_shadow(const ribparse::SourceLoc& loc, std::string_view picture,
                   std::string_view texture, const ribparse::ParamList& params) override;

 private:
  struct State;
  struct Recorded;
  // Adds one object (the primitives of one request) with the current attributes.
  void add_object(const ribparse::SourceLoc& loc, std::string_view request,
                  std::vector<PrimitivePtr> prims);
  // True when the current request must be skipped: later samples of a motion block.
  bool motion_skip();
  // Applies a transform request (m·CTM, or m alone when `replace`) to the CTM and its motion
  // samples; inside a motion block it is one sample of a moving transform.
  void apply_transform(const M44& m, bool replace);
  // Gives a new primitive the motion of the CTM (and of the camera).
  void attach_motion(detail::PrimitiveInfo& info) const;
  // The info of a new primitive of the current attributes: its variables, CTM and motion.
  std::shared_ptr<detail::PrimitiveInfo> primitive_info(const ribparse::ParamList& params);
  // The camera projects in perspective (Points and Curves build their camera-facing geometry for it).
  bool perspective() const;
  // Records the call for ObjectInstance when inside ObjectBegin/End; returns true if recorded.
  bool record(const ribparse::SourceLoc& loc, std::function<void()> call);
  void warn_once(const ribparse::SourceLoc& loc, const std::string& what, const std::string& why);
  void error(const ribparse::SourceLoc& loc, const std::string& message);
  Attributes& attrs_mut();  // copy-on-write of the current attributes
  M44 to_camera() const;
  ShaderUse make_shader(const ribparse::SourceLoc& loc, std::string_view name,
                        const ribparse::ParamList& params);
  void polygons_common(const ribparse::SourceLoc& loc, std::string_view request,
                       std::vector<int> nloops, std::vector<int> nverts, std::vector<int> verts,
                       const ribparse::ParamList& params);
  void patch_mesh_impl(const ribparse::SourceLoc& loc, std::string_view type, int nu,
                       std::string_view uwrap, int nv, std::string_view vwrap,
                       const ribparse::ParamList& params);
  void quadric(const ribparse::SourceLoc& loc, std::string_view request, const void* q,
               const ribparse::ParamList& params);
  void make_map_now(const ribparse::SourceLoc& loc, const MapRequest& request);  // Make*

  ribparse::DiagnosticSink& sink_;
  FrameCallback on_frame_;
  std::unique_ptr<State> st_;
  std::string rib_path_;
  bool crop_override_ = false;
  float crop_[4] = {0, 1, 0, 1};
  int frames_ = 0;
  // Files the displays of earlier frames write (name -> "frame N's Display \"type\""), so that a
  // Make* request missing its picture can say which frame produces it (skipped by --frames?).
  std::map<std::string, std::string> frame_outputs_;
  int errors_ = 0;
  bool allow_programs_ = false;
  std::shared_ptr<const ProceduralState> procedural_;  // non-null: building a procedural's contents
  std::vector<PrimitivePtr> collected_;
  std::set<std::string> warned_;
  std::map<std::string, int, std::less<>> declared_;
};

}  // namespace dice
