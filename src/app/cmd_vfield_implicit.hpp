#pragma once
// `vfield --implicit`: the stroke applied to a level set (see
// core/levelset/level_set.hpp) instead of the mesh's vertices.
#include <cmath>
#include <string>

#include "core/methods/vector_field.hpp"

namespace cd::app {

struct ImplicitArgs {
  std::string mesh;    // a closed mesh to voxelise, or empty with sphere
  std::string sphere;  // "cx,cy,cz,r", or empty
  std::string out;     // OBJ of the re-extracted surface
  double voxel = std::nan("");  // NaN: 1/256 of the bounding-box diagonal
  bool stats = false;
};

// Voxelises, applies the stroke, extracts and writes the surface; throws
// InvalidInput / SolverError / IOError with one sentence.
int run_vfield_implicit(const ImplicitArgs& args, const VfStroke& stroke);

}  // namespace cd::app
