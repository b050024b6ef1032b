#pragma once
// Storage for the float weight matrices binds write (Binding::dense, psi).
// A fresh matrix is whole huge pages mapped before the threads fill it
// (core/huge_matrix.hpp). A matrix given back (the
// binding a new one replaced, in the editor) is kept and handed to the next
// bind that asks for exactly its number of entries: a rebind of the same
// mesh and cage writes into pages already mapped instead of faulting in
// fresh ones. Thread-safe.
#include <cstddef>
#include <cstdint>

#include "core/deformer.hpp"

namespace cd {

// A rows by cols matrix, uninitialised: a kept one with rows * cols entries
// if there is one (reshaped, not reallocated), else a new allocation mapped
// up front (huge_alloc), and then every kept matrix is freed (the shapes
// changed: a new mesh or cage).
HugeMatrixXfR take_weight_matrix(Eigen::Index rows, Eigen::Index cols);

// Keeps b's dense and psi matrices for later takes (at most two matrices and
// 2 GiB are kept; older ones are freed). b is left without them.
void give_back_weights(Binding&& b);

// Frees every kept matrix; what they hold in bytes; how many takes so far
// got a kept matrix.
void release_weight_storage();
std::size_t kept_weight_bytes();
std::uint64_t weight_matrices_reused();

}  // namespace cd
