#pragma once
// Eigen's own products single-threaded while one is in scope: its blocking follows its thread
// count, which would make the eigensolvers' sums (and so their bytes) depend on --threads.
#include <Eigen/Core>

namespace tec::spectral {

class SerialEigen {
 public:
  SerialEigen() : before_(Eigen::nbThreads()) { Eigen::setNbThreads(1); }
  ~SerialEigen() { Eigen::setNbThreads(before_); }
  SerialEigen(const SerialEigen&) = delete;
  SerialEigen& operator=(const SerialEigen&) = delete;

 private:
  int before_;
};

}  // namespace tec::spectral
