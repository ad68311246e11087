#include "jacobian/jacobian_assembly.hpp"

#include <algorithm>
#include <cstring>

namespace sdeu {

namespace {
PetscErrorCode default_matrix_type(const char *prefix, MatType *type) {
  char solver[64] = "";
  PetscBool set = PETSC_FALSE;
  PetscFunctionBeginUser;
  *type = MATBAIJ;
  PetscCall(PetscOptionsGetString(nullptr, prefix, "-pc_factor_mat_solver_type", solver, sizeof solver, &set));
  if (set)
    for (const char *aij_only : {MATSOLVERUMFPACK, MATSOLVERKLU, MATSOLVERSUPERLU, MATSOLVERSUPERLU_DIST, MATSOLVERCHOLMOD})
      if (!std::strcmp(solver, aij_only)) *type = MATAIJ;
  PetscFunctionReturn(0);
}

PetscErrorCode create_preallocated(MPI_Comm comm, const BlockCsr &pattern, const char *prefix, Mat *A, MatType type,
                                   const LocalNumbering *numbering = nullptr) {
  MatType mat_type = type;
  const int nv = pattern.nv;
  PetscFunctionBeginUser;
  if (!mat_type) PetscCall(default_matrix_type(prefix, &mat_type));
  const std::size_t cells = numbering ? numbering->owned : pattern.rows();
  // per owned row: couplings to owned cells (local ids below `cells`) and to ghosts
  std::vector<PetscInt> nnz(cells), onnz(cells, 0);
  for (std::size_t c = 0; c < cells; ++c) {
    nnz[c] = PetscInt(pattern.row[c + 1] - pattern.row[c]);
    if (numbering)
      for (int k = pattern.row[c]; k < pattern.row[c + 1]; ++k) onnz[c] += std::size_t(pattern.col[k]) >= cells;
    nnz[c] -= onnz[c];
  }
  const PetscInt n = PetscInt(cells) * nv;
  PetscCall(MatCreate(comm, A));
  PetscCall(MatSetSizes(*A, n, n, PETSC_DETERMINE, PETSC_DETERMINE));
  PetscCall(MatSetBlockSize(*A, nv));
  PetscCall(MatSetOptionsPrefix(*A, prefix));
  PetscCall(MatSetType(*A, mat_type));
  if (!type) PetscCall(MatSetFromOptions(*A));
  PetscCall(MatXAIJSetPreallocation(*A, nv, nnz.data(), onnz.data(), nullptr, nullptr));
  PetscCall(MatSetOption(*A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  if (numbering) {
    ISLocalToGlobalMapping map;
    std::vector<PetscInt> ids(numbering->cell_petsc.begin(), numbering->cell_petsc.end());
    PetscCall(ISLocalToGlobalMappingCreate(comm, nv, PetscInt(ids.size()), ids.data(), PETSC_COPY_VALUES, &map));
    PetscCall(MatSetLocalToGlobalMapping(*A, map, map));
    PetscCall(ISLocalToGlobalMappingDestroy(&map));
  }
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode create_flow_matrix(MPI_Comm comm, const Connectivity &conn, int nv, const char *prefix, Mat *A,
                                  MatType type, const LocalNumbering *numbering) {
  PetscFunctionBeginUser;
  // block-row couplings: every cell of every face stencil touching the row
  BlockCsr pattern = flow_matrix_pattern(conn, nv);
  pattern.val.clear();
  PetscCall(create_preallocated(comm, pattern, prefix, A, type, numbering));
  PetscFunctionReturn(0);
}

PetscErrorCode flow_matrix_from_csr(MPI_Comm comm, const BlockCsr &J, const PetscScalar *diag, const char *prefix,
                                    Mat *A, MatType type, const LocalNumbering *numbering) {
  const int nv = J.nv;
  PetscFunctionBeginUser;
  PetscCheck(!numbering || numbering->owned == J.rows(), comm, PETSC_ERR_ARG_SIZ,
             "flow_matrix_from_csr: %zu block rows for %zu owned cells", J.rows(), numbering->owned);
  PetscCall(create_preallocated(comm, J, prefix, A, type, numbering));
  std::vector<PetscInt> cols;
  std::vector<PetscScalar> v;
  for (std::size_t r = 0; r < J.rows(); ++r) {
    const int k0 = J.row[r], nc = J.row[r + 1] - k0;
    cols.assign(J.col.begin() + k0, J.col.begin() + k0 + nc);
    v.assign(std::size_t(nc) * nv * nv, 0.0);
    for (int c = 0; c < nc; ++c) { // row-oriented nv × (nc·nv) for MatSetValuesBlocked
      const double *b = J.block(k0 + c);
      for (int m = 0; m < nv; ++m)
        for (int n = 0; n < nv; ++n) v[std::size_t(m) * nc * nv + c * nv + n] = b[n * nv + m];
      if (diag && cols[c] == PetscInt(r))
        for (int m = 0; m < nv; ++m) v[std::size_t(m) * nc * nv + c * nv + m] += diag[r];
    }
    const PetscInt row = PetscInt(r);
    if (numbering) PetscCall(MatSetValuesBlockedLocal(*A, 1, &row, nc, cols.data(), v.data(), INSERT_VALUES));
    else PetscCall(MatSetValuesBlocked(*A, 1, &row, nc, cols.data(), v.data(), INSERT_VALUES));
  }
  PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(0);
}

// An assembled SeqBAIJ matrix opened for writing its values in place: its
// block CSR structure (sorted columns) and value array (blocks column by
// column), zeroed.
struct OpenBaij {
  Mat M = nullptr;
  PetscInt n = 0;
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscScalar *a = nullptr;
  int nb = 0;

  PetscErrorCode open(Mat m, int nv) {
    PetscBool done = PETSC_FALSE;
    PetscFunctionBeginUser;
    M = m, nb = nv * nv;
    PetscCall(MatGetRowIJ(M, 0, PETSC_FALSE, PETSC_TRUE, &n, &ia, &ja, &done));
    PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_PLIB, "assemble_flow_jacobian: no row structure of the BAIJ matrix");
    PetscCall(MatSeqBAIJGetArray(M, &a));
    std::fill(a, a + std::size_t(ia[n]) * nb, PetscScalar(0.0));
    PetscFunctionReturn(0);
  }
  // the block (r, c), null when it is not in the structure
  PetscScalar *find(int r, int c) const {
    const PetscInt *first = ja + ia[r], *last = ja + ia[r + 1], *p = std::lower_bound(first, last, PetscInt(c));
    return p == last || *p != c ? nullptr : a + std::size_t(p - ja) * nb;
  }
  PetscErrorCode close() {
    PetscBool done;
    PetscFunctionBeginUser;
    PetscCall(MatSeqBAIJRestoreArray(M, &a));
    PetscCall(MatRestoreRowIJ(M, 0, PETSC_FALSE, PETSC_TRUE, &n, &ia, &ja, &done));
    PetscFunctionReturn(0);
  }
};

// Straight into the value arrays of an assembled BAIJ matrix of block size
// NV, whose structure the first assembly has fixed: per face the L and R
// rows' stencil blocks are found in the row (at most 1 + 4·dim columns) and
// added to, without MatSetValuesBlocked's per-call copy into row-oriented
// order. The same sums in the same order as the general path below. An
// MPIBAIJ matrix (create_flow_matrix with a numbering) is its diagonal part
// (owned columns, local id = column) and its off-diagonal part (the ghosts'
// columns, compressed in ascending PETSc id order, mesh/partition.hpp): ghost rows are skipped.
template <int D>
PetscErrorCode assemble_into_baij(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                  const double *q, const PetscScalar *diag, Mat A, Mat P) {
  constexpr int NV = D + 2;
  Mat Ad = A, Ao = nullptr;
  PetscBool mpi = PETSC_FALSE;
  int owned = int(conn.cells);
  std::vector<int> ghost_col; // off-diagonal part's column of each local cell (ghosts only)
  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompare((PetscObject)A, MATMPIBAIJ, &mpi));
  if (mpi) {
    const PetscInt *garray, *gid;
    ISLocalToGlobalMapping map;
    PetscInt rows, ncol;
    PetscCall(MatMPIBAIJGetSeqBAIJ(A, &Ad, &Ao, &garray));
    PetscCall(MatGetLocalToGlobalMapping(A, &map, nullptr));
    PetscCheck(map, PETSC_COMM_SELF, PETSC_ERR_PLIB, "assemble_flow_jacobian: an MPIBAIJ matrix without a local-to-global map");
    PetscCall(MatGetLocalSize(A, &rows, nullptr));
    PetscCall(MatGetSize(Ao, nullptr, &ncol));
    owned = int(rows / NV);
    PetscCall(ISLocalToGlobalMappingGetBlockIndices(map, &gid));
    ghost_col.assign(conn.cells, -1);
    for (std::size_t c = std::size_t(owned); c < conn.cells; ++c) {
      const PetscInt *p = std::lower_bound(garray, garray + ncol / NV, gid[c]);
      if (p != garray + ncol / NV && *p == gid[c]) ghost_col[c] = int(p - garray);
    }
    PetscCall(ISLocalToGlobalMappingRestoreBlockIndices(map, &gid));
  }
  // P (optional, SeqBAIJ of the same structure): the face-state blocks of the
  // same pass. Not on MPIBAIJ: P's off-diagonal part holds only the ghost
  // columns its first assembly set (the first-order stencil), not A's.
  PetscCheck(!P || !mpi, PETSC_COMM_SELF, PETSC_ERR_PLIB, "assemble_into_baij: a second matrix on more than one rank");
  Mat Pd = P, Po = nullptr;
  OpenBaij d, o, pd, po;
  PetscCall(d.open(Ad, NV));
  PetscCheck(d.n == owned, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "assemble_flow_jacobian: the BAIJ structure has %" PetscInt_FMT " block rows, the grid %d cells", d.n, owned);
  if (Ao) PetscCall(o.open(Ao, NV));
  if (Pd) PetscCall(pd.open(Pd, NV));
  PetscCheck(!Pd || pd.n == owned, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "assemble_flow_jacobian: the preconditioning matrix has %" PetscInt_FMT " block rows, the grid %d cells", pd.n, owned);
  if (Po) PetscCall(po.open(Po, NV));
  bool missing = false;
  auto block_of = [&](const OpenBaij &dd, const OpenBaij &oo) {
    return [&](int r, int c) -> PetscScalar * {
      if (r >= owned) return nullptr;
      PetscScalar *b = c < owned ? dd.find(r, c) : ghost_col[c] >= 0 ? oo.find(r, ghost_col[c]) : nullptr;
      if (!b) missing = true;
      return b;
    };
  };
  auto block = block_of(d, o), block_p = block_of(pd, po);
  for_each_face_jacobian<D>(conn, s, g, q, [&](std::size_t, const FaceJacobian<D> &J) {
    add_face_blocks<D>(J, block);
    if (Pd) add_face_blocks<D>(face_state_pc_blocks<D>(J), block_p);
  });
  if (diag)
    for (int c = 0; c < owned && !missing; ++c) {
      for (int k = 0; k < (Pd ? 2 : 1); ++k) {
        PetscScalar *b = k == 0 ? block(c, c) : block_p(c, c);
        if (b)
          for (int m = 0; m < NV; ++m) b[m * NV + m] += diag[c];
      }
    }
  PetscCall(d.close());
  if (Ao) PetscCall(o.close());
  if (Pd) PetscCall(pd.close());
  if (Po) PetscCall(po.close());
  PetscCheck(!missing, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "assemble_flow_jacobian: a stencil coupling outside the matrix's structure");
  PetscFunctionReturn(0); // the caller's MatAssemblyEnd marks the values changed (new object state)
}

// Whether M can be written in place (assemble_into_baij).
template <int D> PetscErrorCode writable_baij(Mat M, bool *yes) {
  PetscBool baij = PETSC_FALSE, assembled = PETSC_FALSE;
  PetscInt bs = 0;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectTypeCompareAny((PetscObject)M, &baij, MATSEQBAIJ, MATMPIBAIJ, ""));
  PetscCall(MatAssembled(M, &assembled));
  PetscCall(MatGetBlockSize(M, &bs));
  *yes = baij && assembled && bs == D + 2;
  PetscFunctionReturn(0);
}

// The general path (any matrix type, or its first assembly): through
// MatSetValuesBlocked, the blocks `pick` takes of each face (the exact ones
// or the face-state preconditioning blocks).
template <int D, class Pick>
PetscErrorCode assemble_by_set_values(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                      const double *q, const PetscScalar *diag, Mat A, Pick &&pick) {
  constexpr int NV = D + 2;
  PetscErrorCode err = 0;
  PetscFunctionBeginUser;
  PetscCall(MatZeroEntries(A));
  // a distributed matrix (create_flow_matrix with a numbering): local cell
  // ids through its local-to-global map, and only the rows it owns (a ghost
  // row's blocks would be added to its owner's, which has them already)
  ISLocalToGlobalMapping map = nullptr;
  PetscInt local_rows = 0;
  PetscCall(MatGetLocalToGlobalMapping(A, &map, nullptr));
  PetscCall(MatGetLocalSize(A, &local_rows, nullptr));
  const int owned = map ? int(local_rows / NV) : int(conn.cells);
  const auto set_blocks = map ? MatSetValuesBlockedLocal : MatSetValuesBlocked;
  // rows {L, R} × stencil columns, row-oriented 2·NV × 4·NV
  PetscScalar v[2 * NV * 4 * NV];
  for_each_face_jacobian<D>(conn, s, g, q, [&](std::size_t, const FaceJacobian<D> &face) {
    if (err) return;
    const FaceJacobian<D> &J = pick(face);
    PetscInt rows[2], cols[4];
    int nr = 0, nc = 0, side[2];
    for (int k = 1; k <= 2; ++k)
      if (J.cell[k] != kNoCell && J.cell[k] < owned) side[nr] = k, rows[nr++] = J.cell[k];
    if (nr == 0) return;
    int which[4];
    for (int k = 0; k < 4; ++k)
      if (J.cell[k] != kNoCell) which[nc] = k, cols[nc++] = J.cell[k];
    const int ld = nc * NV;
    for (int r = 0; r < nr; ++r) {
      const double sign = side[r] == 1 ? 1.0 : -1.0;
      for (int c = 0; c < nc; ++c)
        for (int m = 0; m < NV; ++m)
          for (int n = 0; n < NV; ++n) v[(r * NV + m) * ld + c * NV + n] = sign * J.dF[which[c]](m, n);
    }
    err = set_blocks(A, nr, rows, nc, cols, v, ADD_VALUES);
  });
  PetscCall(err);
  if (diag) {
    PetscScalar d[NV * NV];
    for (int c = 0; c < owned; ++c) {
      std::fill(d, d + NV * NV, PetscScalar(0.0));
      for (int m = 0; m < NV; ++m) d[m * NV + m] = diag[c];
      const PetscInt row = PetscInt(c);
      PetscCall(set_blocks(A, 1, &row, 1, &row, d, ADD_VALUES));
    }
  }
  PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode assemble_flow_jacobian(const Connectivity &conn, const Scheme<D> &s, const Geometry<double> &g,
                                      const double *q, const PetscScalar *diag, Mat A) {
  bool in_place = false;
  PetscFunctionBeginUser;
  PetscCall(writable_baij<D>(A, &in_place));
  if (in_place) {
    PetscCall(assemble_into_baij<D>(conn, s, g, q, diag, A, nullptr));
    PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
    PetscFunctionReturn(0);
  }
  PetscCall(assemble_by_set_values<D>(conn, s, g, q, diag, A, [](const FaceJacobian<D> &J) -> const FaceJacobian<D> & { return J; }));
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode assemble_flow_jacobian_and_face_state_pc(const Connectivity &conn, const Scheme<D> &s,
                                                        const Geometry<double> &g, const double *q,
                                                        const PetscScalar *diag, Mat A, Mat P) {
  bool a_in_place = false, p_in_place = false;
  PetscFunctionBeginUser;
  PetscBool seq = PETSC_FALSE;
  PetscCall(writable_baij<D>(A, &a_in_place));
  PetscCall(writable_baij<D>(P, &p_in_place));
  PetscCall(PetscObjectTypeCompare((PetscObject)P, MATSEQBAIJ, &seq));
  if (a_in_place && p_in_place && seq) { // one pass for both (one rank)
    PetscCall(assemble_into_baij<D>(conn, s, g, q, diag, A, P));
    for (Mat M : {A, P}) {
      PetscCall(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY));
      PetscCall(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY));
    }
    PetscFunctionReturn(0);
  }
  PetscCall(assemble_flow_jacobian<D>(conn, s, g, q, diag, A));
  FaceJacobian<D> Jp;
  PetscCall(assemble_by_set_values<D>(conn, s, g, q, diag, P, [&](const FaceJacobian<D> &J) -> const FaceJacobian<D> & {
    Jp = face_state_pc_blocks<D>(J);
    return Jp;
  }));
  PetscFunctionReturn(0);
}

template PetscErrorCode assemble_flow_jacobian_and_face_state_pc<2>(const Connectivity &, const Scheme<2> &,
                                                                    const Geometry<double> &, const double *,
                                                                    const PetscScalar *, Mat, Mat);
template PetscErrorCode assemble_flow_jacobian_and_face_state_pc<3>(const Connectivity &, const Scheme<3> &,
                                                                    const Geometry<double> &, const double *,
                                                                    const PetscScalar *, Mat, Mat);
template PetscErrorCode assemble_flow_jacobian<2>(const Connectivity &, const Scheme<2> &, const Geometry<double> &,
                                                  const double *, const PetscScalar *, Mat);
template PetscErrorCode assemble_flow_jacobian<3>(const Connectivity &, const Scheme<3> &, const Geometry<double> &,
                                                  const double *, const PetscScalar *, Mat);

} // namespace sdeu
