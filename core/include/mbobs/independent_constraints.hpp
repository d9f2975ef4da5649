#pragma once
/// A model with redundant constraints (m > n − f) seen through a maximal set of independent
/// constraint rows, for the filters that treat Φ(q) = 0 and Φq q̇ = 0 as measurements (SCKF,
/// DIEKFpm, DEKFprojections): with redundant rows their D P Dᵀ is singular, with n − f
/// independent ones it is not, and both sets define the same manifold. The rows are chosen
/// once, at the given configuration, by Householder QR with column pivoting of Φqᵀ; a
/// singular configuration of the mechanism (rank below n − f) is refused.
#include <memory>

#include "mbobs/model.hpp"

namespace mbobs {

/// The view of `model` (which must outlive it) that keeps n − f independent rows of its
/// constraints, chosen at q (n); nullptr if the model has no redundant constraints, so a caller
/// keeps the model itself (and its arithmetic) on every other model. The view evaluates the
/// full constraints into its own workspace and copies the kept rows: it allocates nothing per
/// call, and is not to be shared between threads. Throws NumericalError if Φq(q) has a rank
/// other than n − f.
MBOBS_VISIBLE std::unique_ptr<Model> withoutRedundantConstraints(const Model& model, ConstVectorRef q);

/// For a filter's initialize: `model` itself if it has no redundant constraints, else the view
/// withoutRedundantConstraints(model, q), kept in `view` (the filter's member, which must
/// outlive the use of the reference).
MBOBS_VISIBLE const Model& independentConstraintsOf(const Model& model, ConstVectorRef q, std::unique_ptr<Model>& view);

}  // namespace mbobs
