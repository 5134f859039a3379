#include "integrators/block_dense_solver.h"

#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <algorithm>
#include <new>
#include <stdexcept>

namespace roverhm {

std::vector<DiagonalBlock> DiagonalBlocks(int n,
                                          const std::vector<Eigen::Triplet<double>>& pattern) {
  if (n <= 0) throw std::invalid_argument("DiagonalBlocks: n must be > 0");
  // reach[i]: the largest index coupled to i, through row i or column i.
  std::vector<int> reach(n);
  for (int i = 0; i < n; ++i) reach[i] = i;
  for (const auto& t : pattern) {
    if (t.row() < 0 || t.row() >= n || t.col() < 0 || t.col() >= n)
      throw std::invalid_argument("DiagonalBlocks: pattern entry outside the matrix");
    const int hi = std::max(t.row(), t.col()), lo = std::min(t.row(), t.col());
    reach[lo] = std::max(reach[lo], hi);
  }
  std::vector<DiagonalBlock> blocks;
  int start = 0, end = 0;
  for (int i = 0; i < n; ++i) {
    end = std::max(end, reach[i]);
    if (i == end) {
      blocks.push_back({start, end - start + 1});
      start = end = i + 1;
    }
  }
  return blocks;
}

namespace {

struct BlockDenseContent {
  std::vector<DiagonalBlock> blocks;
  std::vector<Eigen::MatrixXd> matrices;  // scratch copies of the blocks (preallocated)
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> lu;
  sunindextype last_flag = 0;
};

BlockDenseContent* Content(SUNLinearSolver S) { return static_cast<BlockDenseContent*>(S->content); }

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int Initialize(SUNLinearSolver S) {
  Content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int Setup(SUNLinearSolver S, SUNMatrix A) {
  BlockDenseContent& c = *Content(S);
  for (size_t b = 0; b < c.blocks.size(); ++b) {
    const DiagonalBlock& blk = c.blocks[b];
    Eigen::MatrixXd& M = c.matrices[b];
    for (int j = 0; j < blk.size; ++j) {
      const double* col = SM_COLUMN_D(A, blk.start + j) + blk.start;
      for (int i = 0; i < blk.size; ++i) M(i, j) = col[i];
    }
    c.lu[b].compute(M);
    // PartialPivLU does not stop on a zero pivot: check U's diagonal (a singular Newton matrix
    // is recoverable for CVODE: it retries with a smaller step).
    const auto& U = c.lu[b].matrixLU();
    for (int i = 0; i < blk.size; ++i)
      if (U(i, i) == 0.0) {
        c.last_flag = blk.start + i + 1;
        return SUNLS_LUFACT_FAIL;
      }
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

int Solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  BlockDenseContent& c = *Content(S);
  const double* bd = N_VGetArrayPointer(b);
  double* xd = N_VGetArrayPointer(x);
  for (size_t k = 0; k < c.blocks.size(); ++k) {
    const DiagonalBlock& blk = c.blocks[k];
    Eigen::Map<Eigen::VectorXd> xs(xd + blk.start, blk.size);
    xs = c.lu[k].solve(Eigen::Map<const Eigen::VectorXd>(bd + blk.start, blk.size));
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype LastFlag(SUNLinearSolver S) { return Content(S)->last_flag; }

int Free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete Content(S);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver MakeBlockDenseLinearSolver(const std::vector<DiagonalBlock>& blocks,
                                           SUNContext ctx) {
  if (blocks.empty()) throw std::invalid_argument("block-dense solver: no blocks");
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) throw std::bad_alloc();
  auto* c = new BlockDenseContent;
  c->blocks = blocks;
  for (const DiagonalBlock& b : blocks) {
    if (b.size <= 0) {
      delete c;
      SUNLinSolFreeEmpty(S);
      throw std::invalid_argument("block-dense solver: empty block");
    }
    c->matrices.emplace_back(b.size, b.size);
    c->lu.emplace_back(b.size);
  }
  S->content = c;
  S->ops->gettype = GetType;
  S->ops->getid = GetId;
  S->ops->initialize = Initialize;
  S->ops->setup = Setup;
  S->ops->solve = Solve;
  S->ops->lastflag = LastFlag;
  S->ops->free = Free;
  return S;
}

}  // namespace roverhm
