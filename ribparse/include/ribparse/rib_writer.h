// RibWriter: an RiTarget that writes every request it receives back out as RIB, the formatting
// half of `buffy catrib` (and a convenient way to save scenes built in code).
//
//   Parser -> RibWriter -> normalized ASCII RIB (one request per line, canonical number and
//   string spelling, blocks indented) or binary RIB (RISpec App. C.2 encoding)
//
// The output parsed again and written again gives the same text (idempotent normal form).
#pragma once

#include <memory>
#include <ostream>

#include "ribparse/ri_target.h"

namespace ribparse {

struct WriterOptions {
  bool binary = false;             // App. C.2 encoded requests, strings and float arrays
  int indent = 2;                  // spaces per block level (ASCII)
  bool structure_comments = true;  // write `##` comments through
};

class RibWriter : public RiTarget {
 public:
  explicit RibWriter(std::ostream& out, WriterOptions options = {});
  ~RibWriter() override;
  // Writes anything buffered to the stream.
  void flush();

  void version(const SourceLoc& loc, float version) override;
  void structure_comment(const SourceLoc& loc, std::string_view text) override;
  void declare(const SourceLoc& loc, std::string_view name, std::string_view declaration,
               const Declaration& parsed) override;
  void error_handler(const SourceLoc& loc, std::string_view name) override;
  void frame_begin(const SourceLoc& loc, int frame) override;
  void frame_end(const SourceLoc& loc) override;
  void world_begin(const SourceLoc& loc) override;
  void world_end(const SourceLoc& loc) override;
  void format(const SourceLoc& loc, int xres, int yres, float pixel_aspect) override;
  void frame_aspect_ratio(const SourceLoc& loc, float aspect) override;
  void screen_window(const SourceLoc& loc, float left, float right, float bottom,
                     float top) override;
  void crop_window(const SourceLoc& loc, float xmin, float xmax, float ymin, float ymax) override;
  void projection(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void clipping(const SourceLoc& loc, float hither, float yon) override;
  void clipping_plane(const SourceLoc& loc, float x, float y, float z, float nx, float ny,
                      float nz) override;
  void depth_of_field(const SourceLoc& loc, float fstop, float focal_length,
                      float focal_distance) override;
  void shutter(const SourceLoc& loc, float open, float close) override;
  void pixel_variance(const SourceLoc& loc, float variance) override;
  void pixel_samples(const SourceLoc& loc, float xsamples, float ysamples) override;
  void pixel_filter(const SourceLoc& loc, std::string_view filter, float xwidth,
                    float ywidth) override;
  void exposure(const SourceLoc& loc, float gain, float gamma) override;
  void imager(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void quantize(const SourceLoc& loc, std::string_view type, int one, int min, int max,
                float dither_amplitude) override;
  void display(const SourceLoc& loc, std::string_view name, std::string_view type,
               std::string_view mode, const ParamList& params) override;
  void display_channel(const SourceLoc& loc, std::string_view channel,
                       const ParamList& params) override;
  void hider(const SourceLoc& loc, std::string_view type, const ParamList& params) override;
  void color_samples(const SourceLoc& loc, std::span<const float> nRGB,
                     std::span<const float> RGBn) override;
  void relative_detail(const SourceLoc& loc, float detail) override;
  void option(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void attribute_begin(const SourceLoc& loc) override;
  void attribute_end(const SourceLoc& loc) override;
  void color(const SourceLoc& loc, std::span<const float> c) override;
  void opacity(const SourceLoc& loc, std::span<const float> c) override;
  void texture_coordinates(const SourceLoc& loc, const std::array<float, 8>& st) override;
  void light_source(const SourceLoc& loc, std::string_view name, std::string_view handle,
                    const ParamList& params) override;
  void area_light_source(const SourceLoc& loc, std::string_view name, std::string_view handle,
                         const ParamList& params) override;
  void illuminate(const SourceLoc& loc, std::string_view handle, bool on) override;
  void surface(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void displacement(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void atmosphere(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void interior(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void exterior(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void shader_layer(const SourceLoc& loc, std::string_view type, std::string_view name,
                    std::string_view layer_name, const ParamList& params) override;
  void connect_shader_layers(const SourceLoc& loc, std::string_view type, std::string_view layer1,
                             std::string_view variable1, std::string_view layer2,
                             std::string_view variable2) override;
  void shading_rate(const SourceLoc& loc, float size) override;
  void shading_interpolation(const SourceLoc& loc, std::string_view type) override;
  void matte(const SourceLoc& loc, bool on) override;
  void bound(const SourceLoc& loc, const Bound& b) override;
  void detail(const SourceLoc& loc, const Bound& b) override;
  void detail_range(const SourceLoc& loc, float min_visible, float lower_transition,
                    float upper_transition, float max_visible) override;
  void geometric_approximation(const SourceLoc& loc, std::string_view type, float value) override;
  void orientation(const SourceLoc& loc, std::string_view orientation) override;
  void reverse_orientation(const SourceLoc& loc) override;
  void sides(const SourceLoc& loc, int sides) override;
  void attribute(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void basis(const SourceLoc& loc, const Basis& u, int ustep, const Basis& v, int vstep) override;
  void trim_curve(const SourceLoc& loc, std::span<const int> ncurves, std::span<const int> order,
                  std::span<const float> knot, std::span<const float> min,
                  std::span<const float> max, std::span<const int> n, std::span<const float> u,
                  std::span<const float> v, std::span<const float> w) override;
  void identity(const SourceLoc& loc) override;
  void transform(const SourceLoc& loc, const Matrix& m) override;
  void concat_transform(const SourceLoc& loc, const Matrix& m) override;
  void perspective(const SourceLoc& loc, float fov) override;
  void translate(const SourceLoc& loc, float dx, float dy, float dz) override;
  void rotate(const SourceLoc& loc, float angle, float dx, float dy, float dz) override;
  void scale(const SourceLoc& loc, float sx, float sy, float sz) override;
  void skew(const SourceLoc& loc, float angle, float dx1, float dy1, float dz1, float dx2,
            float dy2, float dz2) override;
  void coordinate_system(const SourceLoc& loc, std::string_view space) override;
  void coord_sys_transform(const SourceLoc& loc, std::string_view space) override;
  void transform_begin(const SourceLoc& loc) override;
  void transform_end(const SourceLoc& loc) override;
  void polygon(const SourceLoc& loc, int nvertices, const ParamList& params) override;
  void general_polygon(const SourceLoc& loc, std::span<const int> nvertices,
                       const ParamList& params) override;
  void points_polygons(const SourceLoc& loc, std::span<const int> nvertices,
                       std::span<const int> vertices, const ParamList& params) override;
  void points_general_polygons(const SourceLoc& loc, std::span<const int> nloops,
                               std::span<const int> nvertices, std::span<const int> vertices,
                               const ParamList& params) override;
  void patch(const SourceLoc& loc, std::string_view type, const ParamList& params) override;
  void patch_mesh(const SourceLoc& loc, std::string_view type, int nu, std::string_view uwrap,
                  int nv, std::string_view vwrap, const ParamList& params) override;
  void nu_patch(const SourceLoc& loc, int nu, int uorder, std::span<const float> uknot, float umin,
                float umax, int nv, int vorder, std::span<const float> vknot, float vmin,
                float vmax, const ParamList& params) override;
  void subdivision_mesh(const SourceLoc& loc, std::string_view scheme,
                        std::span<const int> nvertices, std::span<const int> vertices,
                        std::span<const std::string> tags, std::span<const int> nargs,
                        std::span<const int> intargs, std::span<const float> floatargs,
                        const ParamList& params) override;
  void sphere(const SourceLoc& loc, float radius, float zmin, float zmax, float thetamax,
              const ParamList& params) override;
  void cone(const SourceLoc& loc, float height, float radius, float thetamax,
            const ParamList& params) override;
  void cylinder(const SourceLoc& loc, float radius, float zmin, float zmax, float thetamax,
                const ParamList& params) override;
  void hyperboloid(const SourceLoc& loc, const std::array<float, 3>& point1,
                   const std::array<float, 3>& point2, float thetamax,
                   const ParamList& params) override;
  void paraboloid(const SourceLoc& loc, float rmax, float zmin, float zmax, float thetamax,
                  const ParamList& params) override;
  void disk(const SourceLoc& loc, float height, float radius, float thetamax,
            const ParamList& params) override;
  void torus(const SourceLoc& loc, float major_radius, float minor_radius, float phimin,
             float phimax, float thetamax, const ParamList& params) override;
  void points(const SourceLoc& loc, int npoints, const ParamList& params) override;
  void curves(const SourceLoc& loc, std::string_view type, std::span<const int> nvertices,
              std::string_view wrap, const ParamList& params) override;
  void blobby(const SourceLoc& loc, int nleaf, std::span<const int> code,
              std::span<const float> floats, std::span<const std::string> strings,
              const ParamList& params) override;
  void procedural(const SourceLoc& loc, std::string_view name, std::span<const std::string> args,
                  const Bound& bound) override;
  void geometry(const SourceLoc& loc, std::string_view type, const ParamList& params) override;
  void solid_begin(const SourceLoc& loc, std::string_view operation) override;
  void solid_end(const SourceLoc& loc) override;
  void object_begin(const SourceLoc& loc, std::string_view handle) override;
  void object_end(const SourceLoc& loc) override;
  void object_instance(const SourceLoc& loc, std::string_view handle) override;
  void motion_begin(const SourceLoc& loc, std::span<const float> times) override;
  void motion_end(const SourceLoc& loc) override;
  void make_texture(const SourceLoc& loc, std::string_view picture, std::string_view texture,
                    std::string_view swrap, std::string_view twrap, std::string_view filter,
                    float swidth, float twidth, const ParamList& params) override;
  void make_lat_long_environment(const SourceLoc& loc, std::string_view picture,
                                 std::string_view texture, std::string_view filter, float swidth,
                                 float twidth, const ParamList& params) override;
  void make_cube_face_environment(const SourceLoc& loc, std::span<const std::string> faces,
                                  std::string_view texture, float fov, std::string_view filter,
                                  float swidth, float twidth, const ParamList& params) override;
  void make_shadow(const SourceLoc& loc, std::string_view picture, std::string_view texture,
                   const ParamList& params) override;
  void make_occlusion(const SourceLoc& loc, std::span<const std::string> pictures,
                      std::string_view texture, const ParamList& params) override;
  void resource(const SourceLoc& loc, std::string_view handle, std::string_view type,
                const ParamList& params) override;
  void extension_request(const SourceLoc& loc, std::string_view request,
                         std::span<const std::string> args, const ParamList& params) override;
  void resource_begin(const SourceLoc& loc) override;
  void resource_end(const SourceLoc& loc) override;
  void read_archive(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void archive_begin(const SourceLoc& loc, std::string_view name, const ParamList& params) override;
  void archive_end(const SourceLoc& loc) override;
  void archive_enter(const SourceLoc& loc, std::string_view name,
                     std::string_view resolved_path) override;
  void archive_leave(const SourceLoc& loc, std::string_view name) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ribparse
