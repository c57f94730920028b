#pragma once
// The median of a list of measurements (the mean of the middle two for an even count; 0 for none).
#include <vector>

namespace mvr {

double median(std::vector<double> v);

} // namespace mvr
