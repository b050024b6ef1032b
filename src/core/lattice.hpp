#pragma once
// FFD lattices as control structures: fitting one to a mesh, and reading and
// writing them as OBJ (points, i fastest, and `l` elements for the edges, with
// a header comment giving the dimensions so --pose files can be read back).
#include <string>
#include <utility>
#include <vector>

#include "core/control.hpp"

namespace cd {

// Largest number of cells per lattice axis.
inline constexpr int kMaxLatticeCells = 32;

// The lattice spec with dims cells per axis over the bounding box of V grown
// by padding times the box diagonal on every side. Throws InvalidInput when a
// dim is outside 1..32.
LatticeSpec fit_lattice(const MatrixX3d& V, const std::array<int, 3>& dims, double padding = 0.05);

// The rest position of lattice point (i, j, k): origin + (i/l, j/m, k/n) * extent.
Eigen::Vector3d lattice_point(const LatticeSpec& spec, int i, int j, int k);

// The rest lattice of spec: regular grid points, i fastest. Throws InvalidInput
// when a dim is outside 1..32.
Control make_lattice(const LatticeSpec& spec);

// The lattice edges l(m+1)(n+1) + (l+1)m(n+1) + (l+1)(m+1)n, as pairs of
// 0-based point indices (each point to its +i, +j, +k neighbour).
std::vector<std::pair<int, int>> lattice_edges(const LatticeSpec& spec);

// Writes the rest or posed lattice (points #C by 3, #C = spec.num_points()) as
// OBJ, atomically: a "# cagedeform lattice dims L M N origin X Y Z extent X Y
// Z" header, one v line per point (i fastest), one l line per edge.
void write_lattice_obj(const std::string& path, const LatticeSpec& spec, const MatrixX3d& points);

// Reads a lattice OBJ: the spec comes from the "# cagedeform lattice" header
// when present; otherwise the points must form an axis-aligned regular grid
// (i fastest), whose dims are inferred. The points must be at their rest grid
// positions (a posed lattice is a --pose, not a rest lattice). Throws IOError
// (unreadable) or InvalidInput naming the file.
Control load_lattice(const std::string& path);
// load_lattice on the text of an OBJ already read (path only named in messages).
Control parse_lattice(const std::string& path, const std::string& text);

// Whether one of the file's first five lines starts with the lattice header
// that write_lattice_obj writes. An unreadable file is not a lattice file.
bool is_lattice_file(const std::string& path);

}  // namespace cd
