#include "tec/coverage/smc.hpp"

#include <cmath>

namespace tec::coverage {

SmcState::SmcState(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::VectorXd& lambda, const Eigen::VectorXd& p, double s)
    : pk(phi.transpose() * p), weights((1.0 + lambda.head(phi.cols()).array().max(0.0)).pow(-s).matrix()),
      sum(Eigen::VectorXd::Zero(phi.cols())) {}

void SmcState::visit(const Eigen::Ref<const Eigen::RowVectorXd>& row) {
  sum += row.transpose();
  ++visits;
}

Eigen::VectorXd SmcState::ck() const { return visits > 0 ? Eigen::VectorXd(sum / double(visits)) : Eigen::VectorXd::Zero(sum.size()); }

Eigen::VectorXd SmcState::field_coefficients() const { return weights.cwiseProduct(pk - ck()); }

double SmcState::metric() const { return weights.dot((ck() - pk).cwiseAbs2()); }

}  // namespace tec::coverage
