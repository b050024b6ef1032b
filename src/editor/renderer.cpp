#include "editor/renderer.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <glm/gtc/type_ptr.hpp>
#include <sstream>

namespace cd::editor {
namespace {

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

GLuint compile(GLenum type, const std::string& src, const std::string& name, std::string& error) {
  GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    error = "shader " + name + " does not compile: " + log;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

GLuint link_program(const std::string& dir, const std::string& base, std::string& error) {
  std::string vs, fs;
  if (!read_text(dir + "/" + base + ".vert", vs) || !read_text(dir + "/" + base + ".frag", fs)) {
    error = "cannot read the shader " + dir + "/" + base + ".vert/.frag; set CAGEDEFORM_SHADER_DIR "
            "to the project's shaders folder.";
    return 0;
  }
  GLuint v = compile(GL_VERTEX_SHADER, vs, base + ".vert", error);
  if (!v) return 0;
  GLuint f = compile(GL_FRAGMENT_SHADER, fs, base + ".frag", error);
  if (!f) return 0;
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    error = "shader program " + base + " does not link: " + log;
    glDeleteProgram(p);
    return 0;
  }
  return p;
}

void attrib(GLuint vao, GLuint buffer, GLuint location, int components) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
}

// Replaces the contents of pos_buffer with xyz (3 floats a vertex) and, when
// colour_buffer is not 0, those of colour_buffer with rgba (4 floats a
// vertex), for drawing that changes now and then; returns the vertex count.
// Needs the renderer's GL context current.
GLsizei upload(GLuint pos_buffer, GLuint colour_buffer, const std::vector<float>& xyz, const std::vector<float>& rgba) {
  glBindBuffer(GL_ARRAY_BUFFER, pos_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)), xyz.data(), GL_DYNAMIC_DRAW);
  if (colour_buffer != 0) {
    glBindBuffer(GL_ARRAY_BUFFER, colour_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(rgba.size() * sizeof(float)), rgba.data(),
                 GL_DYNAMIC_DRAW);
  }
  return static_cast<GLsizei>(xyz.size() / 3);
}

}  // namespace

Renderer::~Renderer() {
  if (!ready_) return;
  GLuint buffers[] = {mesh_pos_, mesh_nrm_, mesh_col_, mesh_ibo_, ctl_pos_, ctl_col_,
                      ctl_edge_ibo_, ctl_face_ibo_, ov_pos_, ov_col_, gh_pos_, so_pos_, so_col_, lc_pos_, mk_pos_};
  glDeleteBuffers(static_cast<GLsizei>(std::size(buffers)), buffers);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
  if (color_) glDeleteRenderbuffers(1, &color_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  if (resolve_color_) glDeleteRenderbuffers(1, &resolve_color_);
  GLuint vaos[] = {empty_vao_, mesh_vao_, ctl_vao_edges_, ctl_vao_points_, ov_vao_, gh_vao_, so_vao_, lc_vao_, mk_vao_};
  glDeleteVertexArrays(static_cast<GLsizei>(std::size(vaos)), vaos);
  glDeleteProgram(mesh_prog_.id);
  glDeleteProgram(flat_prog_.id);
  glDeleteProgram(bg_prog_.id);
}

bool Renderer::init(const std::string& dir, std::string& error) {
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string r = renderer ? renderer : "";
  software_ = r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos ||
              r.find("Software") != std::string::npos;
  samples_ = software_ ? 0 : 4;
  if (const char* e = std::getenv("CAGEDEFORM_MSAA")) samples_ = std::atoi(e);
  mesh_prog_.id = link_program(dir, "mesh", error);
  if (!mesh_prog_.id) return false;
  flat_prog_.id = link_program(dir, "flat", error);
  if (!flat_prog_.id) return false;
  bg_prog_.id = link_program(dir, "background", error);
  if (!bg_prog_.id) return false;
  glGenVertexArrays(1, &empty_vao_);
  glGenVertexArrays(1, &mesh_vao_);
  glGenVertexArrays(1, &ctl_vao_edges_);
  glGenVertexArrays(1, &ctl_vao_points_);
  glGenVertexArrays(1, &ov_vao_);
  glGenVertexArrays(1, &gh_vao_);
  glGenVertexArrays(1, &lc_vao_);
  glGenVertexArrays(1, &mk_vao_);
  glGenVertexArrays(1, &so_vao_);
  GLuint* buffers[] = {&mesh_pos_, &mesh_nrm_, &mesh_col_, &mesh_ibo_, &ctl_pos_, &ctl_col_,
                       &ctl_edge_ibo_, &ctl_face_ibo_, &ov_pos_, &ov_col_, &gh_pos_, &so_pos_, &so_col_, &lc_pos_, &mk_pos_};
  for (GLuint* b : buffers) glGenBuffers(1, b);
  attrib(mesh_vao_, mesh_pos_, 0, 3);
  attrib(mesh_vao_, mesh_nrm_, 1, 3);
  attrib(mesh_vao_, mesh_col_, 2, 3);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ibo_);
  attrib(ctl_vao_edges_, ctl_pos_, 0, 3);
  attrib(ctl_vao_edges_, ctl_col_, 1, 4);
  attrib(ctl_vao_points_, ctl_pos_, 0, 3);
  attrib(ctl_vao_points_, ctl_col_, 1, 4);
  attrib(ov_vao_, ov_pos_, 0, 3);
  attrib(ov_vao_, ov_col_, 1, 4);
  attrib(gh_vao_, gh_pos_, 0, 3);
  attrib(lc_vao_, lc_pos_, 0, 3);
  attrib(mk_vao_, mk_pos_, 0, 3);
  attrib(so_vao_, so_pos_, 0, 3);
  attrib(so_vao_, so_col_, 1, 4);
  glBindVertexArray(0);
  ready_ = true;
  return true;
}

void Renderer::set_mesh_topology(const MatrixX3i& F) {
  glBindVertexArray(mesh_vao_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(F.size() * sizeof(int)), F.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  mesh_index_count_ = static_cast<GLsizei>(F.size());
}

void Renderer::set_mesh_positions(const MatrixX3f& P, const MatrixX3f& N) {
  const auto bytes = static_cast<GLsizeiptr>(P.size() * sizeof(float));
  // glBufferData every time orphans the old storage: the driver need not wait
  // for the frame still drawing from it (llvmpipe would, on glBufferSubData)
  glBindBuffer(GL_ARRAY_BUFFER, mesh_pos_);
  glBufferData(GL_ARRAY_BUFFER, bytes, P.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_nrm_);
  glBufferData(GL_ARRAY_BUFFER, bytes, N.data(), GL_STREAM_DRAW);
  if (mesh_vertices_ != P.rows()) {
    std::vector<float> grey(static_cast<size_t>(P.size()), 0.7f);
    glBindBuffer(GL_ARRAY_BUFFER, mesh_col_);
    glBufferData(GL_ARRAY_BUFFER, bytes, grey.data(), GL_DYNAMIC_DRAW);
  }
  mesh_vertices_ = static_cast<int>(P.rows());
}

void Renderer::set_mesh_colors(const std::vector<float>& rgb) {
  if (static_cast<int>(rgb.size()) != 3 * mesh_vertices_) return;
  glBindBuffer(GL_ARRAY_BUFFER, mesh_col_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(rgb.size() * sizeof(float)), rgb.data());
}

void Renderer::clear_mesh() {
  mesh_index_count_ = 0;
  mesh_vertices_ = 0;
}

void Renderer::set_control_topology(const std::vector<std::pair<int, int>>& edges,
                                    const MatrixX3i& faces) {
  std::vector<int> e;
  e.reserve(edges.size() * 2);
  for (auto [a, b] : edges) {
    e.push_back(a);
    e.push_back(b);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctl_edge_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(e.size() * sizeof(int)), e.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctl_face_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(faces.size() * sizeof(int)),
               faces.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  ctl_edge_count_ = static_cast<GLsizei>(e.size());
  ctl_face_count_ = static_cast<GLsizei>(faces.size());
}

void Renderer::set_control_positions(const MatrixX3f& P) {
  glBindBuffer(GL_ARRAY_BUFFER, ctl_pos_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(P.size() * sizeof(float)), P.data(),
               GL_DYNAMIC_DRAW);
  ctl_points_ = static_cast<GLsizei>(P.rows());
}

void Renderer::set_control_colors(const std::vector<float>& rgba) {
  glBindBuffer(GL_ARRAY_BUFFER, ctl_col_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(rgba.size() * sizeof(float)), rgba.data(),
               GL_DYNAMIC_DRAW);
}

void Renderer::clear_control() {
  ctl_points_ = 0;
  ctl_edge_count_ = 0;
  ctl_face_count_ = 0;
}

void Renderer::set_ghost_lines(const std::vector<float>& xyz) { gh_count_ = upload(gh_pos_, 0, xyz, {}); }

void Renderer::set_local_lines(const std::vector<float>& xyz) { lc_count_ = upload(lc_pos_, 0, xyz, {}); }

void Renderer::set_marker_points(const std::vector<float>& xyz) { mk_count_ = upload(mk_pos_, 0, xyz, {}); }

void Renderer::set_overlay_triangles(const std::vector<float>& xyz, const std::vector<float>& rgba) {
  ov_count_ = upload(ov_pos_, ov_col_, xyz, rgba);
}

void Renderer::set_solid_triangles(const std::vector<float>& xyz, const std::vector<float>& rgba) {
  so_count_ = upload(so_pos_, so_col_, xyz, rgba);
}

void Renderer::ensure_target(int w, int h) {
  if (fbo_ && w == target_w_ && h == target_h_) return;
  if (!fbo_) {
    glGenFramebuffers(1, &fbo_);
    glGenRenderbuffers(1, &color_);
    glGenRenderbuffers(1, &depth_);
    if (samples_ > 0) {
      glGenFramebuffers(1, &resolve_fbo_);
      glGenRenderbuffers(1, &resolve_color_);
    }
  }
  target_w_ = w;
  target_h_ = h;
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (samples_ > 0) {
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::present(int x, int y, int dw, int dh) {
  if (!fbo_) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, samples_ > 0 ? resolve_fbo_ : fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  const bool same = dw == render_w_ && dh == render_h_;
  glBlitFramebuffer(0, 0, render_w_, render_h_, x, y, x + dw, y + dh, GL_COLOR_BUFFER_BIT, same ? GL_NEAREST : GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::draw_lines(const glm::mat4& vp, GLuint vao, GLsizei count, const glm::vec4& color, float hidden_alpha) {
  glUseProgram(flat_prog_.id);
  glUniformMatrix4fv(flat_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniform1i(flat_prog_.loc("u_use_vertex_color"), 0);
  glUniform1i(flat_prog_.loc("u_round_points"), 0);
  glUniform1f(flat_prog_.loc("u_depth_bias"), 0.0f);
  glUniform4fv(flat_prog_.loc("u_color"), 1, glm::value_ptr(color));
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glBindVertexArray(vao);
  if (hidden_alpha >= 0.0f) {
    glDepthFunc(GL_GREATER);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), hidden_alpha);
    glDrawArrays(GL_LINES, 0, count);
    glDepthFunc(GL_LEQUAL);
  }
  glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
  glDrawArrays(GL_LINES, 0, count);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void Renderer::warm_up(const glm::mat4& vp, const glm::mat4& view, int full_w, int full_h, int w, int h,
                       const DrawSettings& s) {
  warmed_ = true;
  if (mesh_index_count_ > 0 || mesh_vertices_ > 0 || ctl_points_ > 0) return;
  MatrixX3f P(3, 3), N(3, 3);
  P << 0, 0, 0, 1e-3f, 0, 0, 0, 1e-3f, 0;
  N.setZero();
  N.col(2).setOnes();
  MatrixX3i F(1, 3);
  F << 0, 1, 2;
  set_mesh_topology(F);
  set_mesh_positions(P, N);
  set_control_topology({{0, 1}, {1, 2}, {2, 0}}, F);
  set_control_positions(P);
  set_control_colors(std::vector<float>(12, 1.0f));
  DrawSettings all = s;
  all.show_mesh = all.show_control = all.show_control_faces = true;
  draw(vp, view, full_w, full_h, w, h, all);
  clear_mesh();
  clear_control();
}

void Renderer::draw(const glm::mat4& vp, const glm::mat4& view, int full_w, int full_h, int w, int h,
                    const DrawSettings& s) {
  if (!ready_ || w <= 0 || h <= 0) return;
  if (!warmed_) warm_up(vp, view, full_w, full_h, w, h, s);
  ensure_target(full_w, full_h);
  w = std::min(w, full_w);
  h = std::min(h, full_h);
  render_w_ = w;
  render_h_ = h;
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, w, h);
  glDisable(GL_SCISSOR_TEST);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  // background
  glDisable(GL_DEPTH_TEST);
  glUseProgram(bg_prog_.id);
  glUniform3f(bg_prog_.loc("u_top"), 0.30f, 0.32f, 0.36f);
  glUniform3f(bg_prog_.loc("u_bottom"), 0.13f, 0.135f, 0.145f);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);

  if (s.show_mesh && mesh_index_count_ > 0) {
    glUseProgram(mesh_prog_.id);
    glUniformMatrix4fv(mesh_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniformMatrix4fv(mesh_prog_.loc("u_view"), 1, GL_FALSE, glm::value_ptr(view));
    glUniform1i(mesh_prog_.loc("u_flat"), s.flat ? 1 : 0);
    glUniform1i(mesh_prog_.loc("u_use_color"), s.use_colors ? 1 : 0);
    glUniform3fv(mesh_prog_.loc("u_base_color"), 1, glm::value_ptr(s.base_color));
    glBindVertexArray(mesh_vao_);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glDrawElements(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (s.wireframe) {
      glUseProgram(flat_prog_.id);
      glUniformMatrix4fv(flat_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
      glUniform1i(flat_prog_.loc("u_use_vertex_color"), 0);
      glUniform1i(flat_prog_.loc("u_round_points"), 0);
      glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
      glUniform1f(flat_prog_.loc("u_depth_bias"), 0.0f);
      glUniform4f(flat_prog_.loc("u_color"), 0.08f, 0.08f, 0.09f, 0.55f);
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
      glDrawElements(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr);
      glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
      glDisable(GL_BLEND);
    }
  }

  if (s.show_control && ctl_points_ > 0) {
    glUseProgram(flat_prog_.id);
    glUniformMatrix4fv(flat_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform1f(flat_prog_.loc("u_depth_bias"), 0.0f);
    glUniform1i(flat_prog_.loc("u_round_points"), 0);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // faint translucent faces, no depth write
    if (s.show_control_faces && ctl_face_count_ > 0) {
      glDepthMask(GL_FALSE);
      glUniform1i(flat_prog_.loc("u_use_vertex_color"), 0);
      glUniform4f(flat_prog_.loc("u_color"), 0.55f, 0.75f, 1.0f, 0.06f);
      glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
      glBindVertexArray(ctl_vao_edges_);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctl_face_ibo_);
      glDrawElements(GL_TRIANGLES, ctl_face_count_, GL_UNSIGNED_INT, nullptr);
      glDepthMask(GL_TRUE);
    }
    // edges: hidden parts faint, visible parts solid
    glBindVertexArray(ctl_vao_edges_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ctl_edge_ibo_);
    glUniform1i(flat_prog_.loc("u_use_vertex_color"), 0);
    glUniform4f(flat_prog_.loc("u_color"), 0.55f, 0.78f, 1.0f, 1.0f);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_GREATER);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 0.30f);
    glDrawElements(GL_LINES, ctl_edge_count_, GL_UNSIGNED_INT, nullptr);
    glDepthFunc(GL_LEQUAL);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 0.95f);
    glDrawElements(GL_LINES, ctl_edge_count_, GL_UNSIGNED_INT, nullptr);
    // points
    glEnable(GL_PROGRAM_POINT_SIZE);
    glBindVertexArray(ctl_vao_points_);
    glUniform1i(flat_prog_.loc("u_use_vertex_color"), 1);
    glUniform1i(flat_prog_.loc("u_round_points"), 1);
    glUniform1f(flat_prog_.loc("u_point_size"), s.point_size);
    glDepthFunc(GL_GREATER);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 0.40f);
    glDrawArrays(GL_POINTS, 0, ctl_points_);
    glDepthFunc(GL_LEQUAL);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
    glDrawArrays(GL_POINTS, 0, ctl_points_);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  if (s.show_control && gh_count_ > 0) draw_lines(vp, gh_vao_, gh_count_, glm::vec4(0.80f, 0.80f, 0.86f, 0.28f), -1.0f);
  if (s.show_control && lc_count_ > 0) draw_lines(vp, lc_vao_, lc_count_, kLocalCageColor, 0.35f);

  if (mk_count_ > 0) {  // marked mesh vertices: opaque orange points, drawn over the surface
    glUseProgram(flat_prog_.id);
    glUniformMatrix4fv(flat_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform1i(flat_prog_.loc("u_use_vertex_color"), 0);
    glUniform1i(flat_prog_.loc("u_round_points"), 1);
    glUniform1f(flat_prog_.loc("u_point_size"), s.point_size * 0.8f);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
    glUniform1f(flat_prog_.loc("u_depth_bias"), 0.0f);
    glUniform4fv(flat_prog_.loc("u_color"), 1, glm::value_ptr(kMarkerColor));
    glEnable(GL_PROGRAM_POINT_SIZE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(mk_vao_);
    glDrawArrays(GL_POINTS, 0, mk_count_);
    glDisable(GL_BLEND);
  }

  if (so_count_ > 0) {  // opaque, depth-tested and depth-writing, colours lit by the caller
    glUseProgram(flat_prog_.id);
    glUniformMatrix4fv(flat_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform1i(flat_prog_.loc("u_use_vertex_color"), 1);
    glUniform1i(flat_prog_.loc("u_round_points"), 0);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
    glUniform1f(flat_prog_.loc("u_depth_bias"), 0.0f);
    glBindVertexArray(so_vao_);
    glDrawArrays(GL_TRIANGLES, 0, so_count_);
  }

  if (ov_count_ > 0) {
    glUseProgram(flat_prog_.id);
    glUniformMatrix4fv(flat_prog_.loc("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform1i(flat_prog_.loc("u_use_vertex_color"), 1);
    glUniform1i(flat_prog_.loc("u_round_points"), 0);
    glUniform1f(flat_prog_.loc("u_alpha_scale"), 1.0f);
    glUniform1f(flat_prog_.loc("u_depth_bias"), 0.0f);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBindVertexArray(ov_vao_);
    glDrawArrays(GL_TRIANGLES, 0, ov_count_);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  if (samples_ > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace cd::editor
