#pragma once
// A tall, narrow matrix-vector product: Sigma Psi^T for a ProMP conditioning (each observed
// dimension reads n adjacent columns of the covariance, weighed by the basis activations) and the
// mean of a dimension at many phases (a table of activations times that dimension's weights). A
// general matrix-vector product spends most of its time on set-up at these sizes (n = 10 to 35),
// so this is a kernel of its own.
#include <Eigen/Core>

#include "engine/primitives/vector_path.hpp"

namespace mpseq::primitives {

// out = sum_c a.col(first + c) * w[c] for c = 0 .. w.size() - 1, accumulated from 0.0 in the order
// c = 0, 1, ... with a multiply and then an add for every row, on every path (same bits anywhere).
void combine_columns(const Eigen::MatrixXd& a, Eigen::Index first, const Eigen::Ref<const Eigen::VectorXd>& w,
                     Eigen::Ref<Eigen::VectorXd> out, VectorPath path = widest_vector_path());

}  // namespace mpseq::primitives
