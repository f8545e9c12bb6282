#include "gaitspace/gait/foot_contact.h"

#include <cassert>

namespace gaitspace::gait {

std::vector<bool> FootContacts(const Eigen::Matrix3Xd& p_W, double tolerance_m) {
  std::vector<bool> contact(static_cast<size_t>(p_W.cols()), false);
  if (p_W.cols() == 0) return contact;
  const double lowest = p_W.row(2).minCoeff();
  for (Eigen::Index i = 0; i < p_W.cols(); ++i) contact[static_cast<size_t>(i)] = p_W(2, i) <= lowest + tolerance_m;
  return contact;
}

double ContactTravel(const Eigen::Matrix3Xd& p_W, const std::vector<bool>& contact) {
  assert(contact.size() == static_cast<size_t>(p_W.cols()));
  double travel = 0;
  for (Eigen::Index i = 1; i < p_W.cols(); ++i) {
    if (contact[static_cast<size_t>(i)] && contact[static_cast<size_t>(i - 1)]) {
      travel += (p_W.col(i).head<2>() - p_W.col(i - 1).head<2>()).norm();
    }
  }
  return travel;
}

}  // namespace gaitspace::gait
