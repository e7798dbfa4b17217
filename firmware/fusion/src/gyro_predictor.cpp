// The frame loop's instantiation of GyroPredictor (Q32).
#include "fusion/gyro_predictor.hpp"

#include "fusion/gyro_predictor_impl.hpp"

namespace arreg::fusion {

template class GyroPredictor<Q32>;

}  // namespace arreg::fusion
