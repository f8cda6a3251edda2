#pragma once
// The loss curve of a training as PNG bytes (OpenCV): loss per step, with its 1/20-of-the-run
// moving average.
#include <string>
#include <vector>

namespace sot::training {

std::string loss_curve_png(const std::vector<double>& losses, const std::string& title);

}  // namespace sot::training
