#pragma once
// Gaussian-process regression of one measured quantity over the unit cube of the calibrated
// parameters: a linear mean (least squares, once there are more points than its coefficients;
// a constant before), so that a response near a plane, as most are over a calibration's range,
// is not pulled back to its average between the runs; a squared-exponential kernel with one length
// per parameter, and each observation's own noise (its fit's error) plus a nugget for what the
// errors leave out (bed-to-bed scatter, correlated residuals). The hyperparameters are chosen by
// the marginal likelihood over a fixed grid, so that a fit is deterministic: the same runs give the
// same surrogate, and a resumed calibration picks the same next set.
#include <vector>

#include <Eigen/Dense>

namespace gdrag::calibration {

struct Prediction {
  double mean = 0.0;
  double sigma = 0.0;  // standard deviation of the latent function (no observation noise)
};

class GaussianProcess {
 public:
  // x: one row per observation, coordinates in [0, 1]; y and their standard errors. Needs at
  // least one observation.
  GaussianProcess(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& error);

  Prediction predict(const Eigen::VectorXd& point) const;

  const Eigen::VectorXd& lengths() const { return lengths_; }
  double signal_sd() const { return signal_sd_; }
  double nugget_sd() const { return nugget_sd_; }

 private:
  double kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                const Eigen::VectorXd& lengths) const;

  double mean_at(const Eigen::VectorXd& point) const;

  Eigen::MatrixXd x_;
  Eigen::VectorXd trend_;  // the mean: trend_[0] + trend_[1..] · x
  double scale_ = 1.0;     // residuals from the mean, standardised: (y − mean) / scale
  Eigen::VectorXd lengths_;
  double signal_sd_ = 1.0, nugget_sd_ = 0.0;  // in standardised units
  Eigen::VectorXd alpha_;                     // K⁻¹ (y − mean) / scale
  Eigen::LLT<Eigen::MatrixXd> factor_;
};

}  // namespace gdrag::calibration
