// A SUNLinearSolver for Newton matrices that are block diagonal: LU with partial pivoting of each
// diagonal block (Eigen), on SUNDIALS dense matrix storage.
//
// The coupled mission's Newton matrix M = I − γJ is block diagonal — rover | observer | monitor
// filters — because the blocks couple only through sample-and-hold inputs, which are constant
// over an integration interval. Factoring the blocks separately costs Σ m_b³/3 flops instead of
// n³/3 (2 · 24³ + small against 54³: ~6× fewer), needs no symbolic analysis (KLU redoes its
// ordering after every CVodeReInit) and no sparse index traffic.
//
// The blocks are found from the Jacobian pattern (DiagonalBlocks): the finest partition of
// 0..n−1 into contiguous ranges with no pattern entry outside the diagonal blocks. A system with
// no pattern is one block (plain dense LU).
#pragma once

#include <sundials/sundials_linearsolver.h>

#include <Eigen/SparseCore>
#include <vector>

namespace roverhm {

struct DiagonalBlock {
  int start = 0;
  int size = 0;
};

// The finest contiguous block-diagonal partition that covers every entry of `pattern`
// (entries (row, col) of an n × n matrix; the diagonal is always included).
std::vector<DiagonalBlock> DiagonalBlocks(int n, const std::vector<Eigen::Triplet<double>>& pattern);

// A new linear solver for dense SUNMatrix storage of size Σ sizes, factoring each block.
// Setup returns SUNLS_LUFACT_FAIL-style positive codes (recoverable) for a singular block.
// Free it with SUNLinSolFree.
SUNLinearSolver MakeBlockDenseLinearSolver(const std::vector<DiagonalBlock>& blocks,
                                           SUNContext ctx);

}  // namespace roverhm
