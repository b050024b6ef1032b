// Included right after the one editor header a model test is about: fails the
// build when that header brought in GL, GLFW or Dear ImGui, which the model
// (and this test target, which links none of them) must not need.
#if defined(GLFW_VERSION_MAJOR) || defined(IMGUI_VERSION) || defined(GL_VERSION_1_0) || defined(__gl_h_) || \
    defined(GLCOREARB_H)
#error "the editor header included before no_gl_guard.hpp pulls in GL, GLFW or Dear ImGui"
#endif
