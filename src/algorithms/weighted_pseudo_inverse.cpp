// The weighted damped pseudo-inverse J# and the exact nullspace projector N of eqs. 1-3 (paper
// Section III.A), from one eigen-decomposition of J W^-1 J^T.
#include <self_collision_avoidance/motion_control.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace self_collision_avoidance
{
namespace
{
int checkedTaskDim(int task_dim)
{
  if (task_dim < 0 || task_dim > WeightedPseudoInverse::kMaxTaskDim)
    throw std::invalid_argument("WeightedPseudoInverse: task dimension " + std::to_string(task_dim) +
                                " outside [0, " + std::to_string(WeightedPseudoInverse::kMaxTaskDim) +
                                "] (at most four position tasks)");
  return task_dim;
}
}  // namespace

WeightedPseudoInverse::WeightedPseudoInverse(int task_dim, int dof_count)
  : JWi_(checkedTaskDim(task_dim), dof_count)
  , A_(task_dim, task_dim)
  , eigen_(task_dim)
  , B_(task_dim, dof_count)
  , BWi_(task_dim, dof_count)
  , scale_(task_dim)
  , scaled_Ut_(task_dim, task_dim)
  , scaled_B_(task_dim, dof_count)
  , pinv_(dof_count, task_dim)
  , nullspace_(dof_count, dof_count)
{
  JWi_.setZero();
  A_.setZero();
  B_.setZero();
  BWi_.setZero();
  scale_.setZero();
  scaled_Ut_.setZero();
  scaled_B_.setZero();
  pinv_.setZero();
  nullspace_.setIdentity();
}

void WeightedPseudoInverse::compute(const Eigen::MatrixXd& J, const Eigen::VectorXd& inverse_weights,
                                    double damping)
{
  if (J.rows() != A_.rows() || J.cols() != nullspace_.rows() || inverse_weights.size() != J.cols())
    throw std::invalid_argument("WeightedPseudoInverse::compute: sizes differ from the construction");
  const int m = static_cast<int>(J.rows());
  if (m == 0)
  {
    nullspace_.setIdentity();
    rank_ = 0;
    return;
  }
  JWi_.noalias() = J * inverse_weights.asDiagonal();
  A_.noalias() = JWi_ * J.transpose();
  eigen_.compute(A_, Eigen::ComputeEigenvectors);
  const auto& s = eigen_.eigenvalues();
  const TaskMatrix& U = eigen_.eigenvectors();
  B_.noalias() = U.transpose() * J;
  BWi_.noalias() = U.transpose() * JWi_;

  // Damped inverse: W^-1 J^T U (S + lambda^2)^-1 U^T = BWi^T (S + lambda^2)^-1 U^T.
  const double lambda2 = damping * damping;
  const double tolerance = kRankTolerance * std::max(s.maxCoeff(), 1.0);
  for (int i = 0; i < m; ++i)
  {
    const double si = std::max(s[i], 0.0);
    // A direction without any task content (zero rows) has b_i = 0: it adds nothing either way;
    // with no damping it must be skipped rather than divided by zero.
    scale_[i] = (si > tolerance || lambda2 > 0.0) ? 1.0 / (si + lambda2) : 0.0;
  }
  // Plain operands only: a product with an expression operand would evaluate it into a heap
  // temporary.
  scaled_Ut_ = scale_.asDiagonal() * U.transpose();
  pinv_.noalias() = BWi_.transpose() * scaled_Ut_;

  // Exact projector: each kept direction is removed W-orthogonally, normalised by its own
  // b_i W^-1 b_i^T (= s_i up to rounding) so the projector is idempotent even for small s_i.
  rank_ = 0;
  for (int i = 0; i < m; ++i)
  {
    const double norm = B_.row(i).dot(BWi_.row(i));
    if (s[i] > tolerance && norm > 0.0)
    {
      scale_[i] = 1.0 / norm;
      ++rank_;
    }
    else
      scale_[i] = 0.0;
  }
  scaled_B_ = scale_.asDiagonal() * B_;
  nullspace_.noalias() = -BWi_.transpose() * scaled_B_;
  nullspace_.diagonal().array() += 1.0;
}

}  // namespace self_collision_avoidance
