#pragma once
// Private to lib/gas: the staggered grid's face indexing and the momentum predictor's contract,
// shared by solver.cpp (the projection step) and momentum.cpp (the predictor).
#include <array>
#include <cstddef>

#include "fingering/gas/solver.hpp"

namespace fingering::gas::detail {

using Index3 = std::array<int, 3>;
using FaceArrays = std::array<Eigen::ArrayXd, 3>;

enum class FaceKind { kInterior, kWall, kInlet, kOutlet };

// Face `i` along `axis`: z's first face is the inlet, its last the outlet; the ends of x (unless
// periodic) and y are walls.
inline FaceKind face_kind(const Grid& g, int axis, int i) {
  if (g.periodic(axis)) return FaceKind::kInterior;
  const int n = g.n[std::size_t(axis)];
  if (axis == 2) {
    if (i == 0) return FaceKind::kInlet;
    if (i == n) return FaceKind::kOutlet;
    return FaceKind::kInterior;
  }
  return (i == 0 || i == n) ? FaceKind::kWall : FaceKind::kInterior;
}

// The two cells of a face of axis d: c0 below (index - 1 along d), c1 above; -1 if outside.
struct FaceCells {
  long c0 = -1, c1 = -1;
};

// Cell and face indexing of the staggered grid, with the periodic x wrapped.
struct Faces {
  const Grid& g;

  // Cell of (i, j, k), wrapping i on a periodic x.
  std::size_t cell_of(Index3 c) const {
    if (g.periodic_x) c[0] = (c[0] % g.n[0] + g.n[0]) % g.n[0];
    return g.cell(c[0], c[1], c[2]);
  }
  FaceCells cells(int d, const Index3& f) const {
    FaceCells fc;
    const int nd = g.n[std::size_t(d)];
    Index3 lo = f;
    lo[std::size_t(d)] -= 1;
    if (lo[std::size_t(d)] >= 0 || g.periodic(d)) fc.c0 = static_cast<long>(cell_of(lo));
    if (f[std::size_t(d)] < nd) fc.c1 = static_cast<long>(cell_of(f));
    return fc;
  }
  // A cell field on a face: the mean of its two cells, or the one cell of a boundary face.
  template <class Field>
  double mean(const Field& field, const FaceCells& fc) const {
    if (fc.c0 >= 0 && fc.c1 >= 0) return 0.5 * (field[fc.c0] + field[fc.c1]);
    return fc.c0 >= 0 ? double(field[fc.c0]) : double(field[fc.c1]);
  }
  // body(face (i, j, k), face index) for every face of axis d, x fastest.
  template <class Body>
  void for_each(int d, Body&& body) const {
    const auto fcnt = g.face_counts(d);
    for (int k = 0; k < fcnt[2]; ++k)
      for (int j = 0; j < fcnt[1]; ++j)
        for (int i = 0; i < fcnt[0]; ++i) body(Index3{i, j, k}, g.face(d, i, j, k));
  }
};

// What the momentum predictor reads: the old state (u, mflux, p), the step's fields (eps at the
// end of the step, K, S) and its constants.
struct PredictorInput {
  const Faces& faces;
  const FaceArrays& u;
  const FaceArrays& mflux;
  const CellField& p;
  const CellField& eps1;
  const CellField& K;
  const CellVectorField& S;
  const StepInput& step;
  const SolverOptions& options;
};

// The predictor's result per axis: u_hat, the coefficient of grad phi in the velocity correction
// (u = u_hat - coef grad phi) and the void fraction on the faces.
struct Predicted {
  FaceArrays uhat, coef, epsf;
};

/// 1. Predictor: u_hat = [eps rho/dt u - conv + visc + eps rho g + f - eps grad p_old] / (eps
/// rho/dt + K). Wall faces hold 0, the inlet the prescribed interstitial velocity.
Predicted predict(const PredictorInput& in);

}  // namespace fingering::gas::detail
