#pragma once
// The OpenGL 3.3 core renderer of the viewport: the shaded mesh (smooth or
// flat, optional wireframe overlay, optional per-vertex colours), the control
// structure (edges, points, translucent faces) and a gradient background.
// GPU buffers mirror CPU data; the caller uploads only what changed.
#include <glm/glm.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "editor/colormap.hpp"  // kMarkerColor, kLocalCageColor
#include "editor/gl.hpp"

namespace cd::editor {

struct DrawSettings {
  bool show_mesh = true;
  bool flat = false;
  bool wireframe = false;
  bool use_colors = false;  // weight view
  bool show_control = true;
  bool show_control_faces = true;
  float point_size = 9.0f;  // framebuffer pixels
  glm::vec3 base_color{0.74f, 0.60f, 0.49f};
};

class Renderer {
 public:
  Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Compiles the shaders found in shader_dir. Returns false with a message.
  bool init(const std::string& shader_dir, std::string& error);

  void set_mesh_topology(const MatrixX3i& F);
  // P and N are #V by 3.
  void set_mesh_positions(const MatrixX3f& P, const MatrixX3f& N);
  void set_mesh_colors(const std::vector<float>& rgb);  // 3 floats per vertex
  void clear_mesh();

  void set_control_topology(const std::vector<std::pair<int, int>>& edges, const MatrixX3i& faces);
  void set_control_positions(const MatrixX3f& P);
  void set_control_colors(const std::vector<float>& rgba);  // 4 floats per point
  void clear_control();

  // Faded lines (the inactive cage level): pairs of world positions.
  void set_ghost_lines(const std::vector<float>& xyz);

  // Lines of the local cages not being edited, in kLocalCageColor: pairs of world positions.
  void set_local_lines(const std::vector<float>& xyz);
  // Mesh vertices marked in kMarkerColor (those outside the rest cage): world positions.
  void set_marker_points(const std::vector<float>& xyz);

  // Extra translucent triangles (vector-field tool spheres), world positions.
  void set_overlay_triangles(const std::vector<float>& xyz, const std::vector<float>& rgba);
  // Opaque triangles drawn with depth (the vector-field mode's level-set
  // surface): 3 floats per corner, 4 colour floats per corner (lit already).
  void set_solid_triangles(const std::vector<float>& xyz, const std::vector<float>& rgba);

  // Renders the scene into the offscreen target of fb_w by fb_h pixels
  // (multisampled on a GPU, single-sampled on a software rasteriser).
  // render_w/h <= fb_w/h: draw only that corner of the target (fast
  // navigation); present() stretches it.
  void draw(const glm::mat4& view_projection, const glm::mat4& view, int fb_w, int fb_h, int render_w,
            int render_h, const DrawSettings& settings);
  // Copies the last rendered scene to the window's framebuffer at (fb_x,
  // fb_y) (pixels, origin bottom-left). Cheap: when nothing in the scene
  // changed, a frame only presents and draws the panels.
  // The target may be smaller than the destination (fast navigation on a
  // software rasteriser): it is stretched to fb_w by fb_h.
  void present(int fb_x, int fb_y, int fb_w, int fb_h);
  // True on llvmpipe/softpipe (no MSAA there: it costs 4x the fragment work).
  bool software() const { return software_; }

 private:
  struct Program {
    GLuint id = 0;
    GLint loc(const char* name) const { return glGetUniformLocation(id, name); }
  };
  Program mesh_prog_, flat_prog_, bg_prog_;
  GLuint empty_vao_ = 0;
  // mesh
  GLuint mesh_vao_ = 0, mesh_pos_ = 0, mesh_nrm_ = 0, mesh_col_ = 0, mesh_ibo_ = 0;
  GLsizei mesh_index_count_ = 0;
  int mesh_vertices_ = 0;
  // control
  GLuint ctl_vao_edges_ = 0, ctl_vao_points_ = 0, ctl_pos_ = 0, ctl_col_ = 0, ctl_edge_ibo_ = 0,
         ctl_face_ibo_ = 0;
  GLsizei ctl_edge_count_ = 0, ctl_face_count_ = 0, ctl_points_ = 0;
  // faded lines
  GLuint gh_vao_ = 0, gh_pos_ = 0;
  GLsizei gh_count_ = 0;
  // local cages' lines, marked points
  GLuint lc_vao_ = 0, lc_pos_ = 0, mk_vao_ = 0, mk_pos_ = 0;
  GLsizei lc_count_ = 0, mk_count_ = 0;
  // overlay
  GLuint ov_vao_ = 0, ov_pos_ = 0, ov_col_ = 0;
  GLsizei ov_count_ = 0;
  GLuint so_vao_ = 0, so_pos_ = 0, so_col_ = 0;
  GLsizei so_count_ = 0;
  // Draws a placeholder triangle through each path the first scene takes
  // (the shaded mesh, the control's faces, edges and points), once, in the
  // first draw, if nothing is loaded yet, so that llvmpipe compiles those
  // shader variants while the files load on a worker rather than in the frame
  // that shows them, beside the first bind. The draw that follows paints over
  // it: it clears depth and covers the target with the background.
  void warm_up(const glm::mat4& vp, const glm::mat4& view, int full_w, int full_h, int w, int h,
               const DrawSettings& settings);
  bool warmed_ = false;
  // Lines of vao (count vertices) in color; hidden parts at hidden_alpha (< 0: drawn as the rest).
  void draw_lines(const glm::mat4& vp, GLuint vao, GLsizei count, const glm::vec4& color, float hidden_alpha);
  // offscreen scene target
  void ensure_target(int w, int h);
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;        // what is drawn into (MSAA on a GPU)
  GLuint resolve_fbo_ = 0, resolve_color_ = 0;    // single-sampled copy when MSAA
  int target_w_ = 0, target_h_ = 0, render_w_ = 0, render_h_ = 0, samples_ = 0;
  bool software_ = false;
  bool ready_ = false;
};

}  // namespace cd::editor
