// The simulated MTi (sim/imu_model.hpp): its error model against closed forms, and the Xbus stream it sends
// decoded by the firmware's parser.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <cmath>
#include <vector>

#include "imu/imu_parser.hpp"
#include "sim/imu_model.hpp"
#include "sim/xbus_encoder.hpp"
#include "xbus_test_frames.hpp"

namespace arreg::sim {
namespace {

double toDouble(Q32 q) { return std::ldexp(double(q.raw()), -32); }

ImuModelConfig noiseless() {
  ImuModelConfig c;
  c.gyro.range = 0.0;
  c.accel.range = 0.0;
  return c;
}

/// Constant rate `w` (rad/s) about the sensor axis `axis`, starting from orientation q0 (sensor to world).
ImuTrajectory spinAbout(const Eigen::Quaterniond& q0, int axis, double w) {
  return [q0, axis, w](double t) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
    ImuTruth truth;
    truth.orientationWorldFromSensor = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(w * t, e));
    // Body rate w * e, expressed in the world.
    truth.angularVelocityWorldRadPerS = truth.orientationWorldFromSensor * (w * e);
    return truth;
  };
}

TEST(XbusEncoder, ReproducesTheDocumentationExampleByteForByte) {
  xbus::MtData2Content c;
  c.packetCounter = 0xDFC5;
  c.sampleTimeFine = 0x00459DA0;
  const uint32_t acc[3] = {0xBEDC9AFA, 0x3F549F37, 0x411CBB70};
  const uint32_t gyr[3] = {0xBBAA5C80, 0x3B8C5501, 0xBB813300};
  for (int i = 0; i < 3; ++i) {
    c.accelerationMps2[std::size_t(i)] = double(std::bit_cast<float>(acc[i]));
    c.rateRadPerS[std::size_t(i)] = double(std::bit_cast<float>(gyr[i]));
  }
  c.accelerationFormat = c.rateFormat = xbus::RealFormat::kFloat32;
  c.hasStatusWord = true;
  c.statusWord = 0x81;
  EXPECT_EQ(xbus::mtData2(c), test::kDocExampleMtData2);
  // And the two acknowledgements of [EX].
  EXPECT_EQ(xbus::message(0x31, {}), (std::vector<uint8_t>{0xFA, 0xFF, 0x31, 0x00, 0xD0}));
  EXPECT_EQ(xbus::message(0x19, {}), (std::vector<uint8_t>{0xFA, 0xFF, 0x19, 0x00, 0xE8}));
}

TEST(XbusEncoder, FixedPointRoundsAndSaturates) {
  EXPECT_EQ(xbus::encodeReal(1.0, xbus::RealFormat::kFp1220), (std::vector<uint8_t>{0x00, 0x10, 0x00, 0x00}));
  EXPECT_EQ(xbus::encodeReal(-1.0, xbus::RealFormat::kFp1220), (std::vector<uint8_t>{0xFF, 0xF0, 0x00, 0x00}));
  EXPECT_EQ(xbus::encodeReal(5000.0, xbus::RealFormat::kFp1220), (std::vector<uint8_t>{0x7F, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(xbus::encodeReal(1.5, xbus::RealFormat::kFp1632),
            (std::vector<uint8_t>{0x80, 0x00, 0x00, 0x00, 0x00, 0x01}));
  EXPECT_EQ(xbus::encodeReal(-0.5, xbus::RealFormat::kFp1632),
            (std::vector<uint8_t>{0x80, 0x00, 0x00, 0x00, 0xFF, 0xFF}));
}

TEST(ImuModel, ConstantRotationAboutEachAxisGivesThatRateInTheSensorFrame) {
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  for (const Eigen::Quaterniond& q0 : {Eigen::Quaterniond::Identity(), tilted}) {
    for (int axis = 0; axis < 3; ++axis) {
      ImuModel model(noiseless(), spinAbout(q0, axis, 2.5));
      for (int k = 0; k < 50; ++k) {
        const ImuMeasurement m = model.nextMeasurement();
        const Eigen::Vector3d want = 2.5 * Eigen::Vector3d::Unit(axis);
        EXPECT_LT((m.rateRadPerS - want).norm(), 1e-12) << "axis " << axis << " t " << m.timeS;
      }
    }
  }
}

TEST(ImuModel, AtRestSpecificForceIsPlusGUpInTheSensorFrame) {
  ImuModelConfig cfg = noiseless();
  {
    ImuModel model(cfg, [](double) { return ImuTruth{}; });
    const ImuMeasurement m = model.nextMeasurement();
    EXPECT_LT((m.specificForceMps2 - Eigen::Vector3d(0, 0, 9.80665)).norm(), 1e-12);
    EXPECT_LT(m.rateRadPerS.norm(), 1e-15);
  }
  {
    // Sensor rolled +90 deg about x: its y axis points up, so the up reaction shows on +y.
    ImuTruth truth;
    truth.orientationWorldFromSensor = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
    ImuModel model(cfg, [truth](double) { return truth; });
    const ImuMeasurement m = model.nextMeasurement();
    EXPECT_LT((m.specificForceMps2 - Eigen::Vector3d(0, 9.80665, 0)).norm(), 1e-12);
  }
  {
    // Free fall reads zero; 1 g upward acceleration reads 2 g.
    ImuTruth fall;
    fall.linearAccelerationWorldMps2 = Eigen::Vector3d(0, 0, -9.80665);
    EXPECT_LT(ImuModel::sensorSpecificForce(fall, 9.80665).norm(), 1e-12);
    ImuTruth up;
    up.linearAccelerationWorldMps2 = Eigen::Vector3d(0, 0, 9.80665);
    EXPECT_NEAR(ImuModel::sensorSpecificForce(up, 9.80665).z(), 2 * 9.80665, 1e-12);
  }
}

TEST(ImuModel, NoiseSigmaBiasAndScaleAreAsConfigured) {
  ImuModelConfig cfg;
  cfg.seed = 20261214;
  cfg.gyro.bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  cfg.gyro.noiseSigma = 0.003;
  cfg.accel.bias = Eigen::Vector3d(0.1, 0.0, -0.05);
  cfg.accel.noiseSigma = 0.02;
  cfg.accel.scaleError = Eigen::Vector3d(0.0, 0.0, 0.01);
  ImuModel model(cfg, [](double) { return ImuTruth{}; });
  const int n = 40000;
  Eigen::Vector3d sg = Eigen::Vector3d::Zero(), sa = Eigen::Vector3d::Zero();
  Eigen::Vector3d qg = Eigen::Vector3d::Zero(), qa = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const ImuMeasurement m = model.nextMeasurement();
    sg += m.rateRadPerS, sa += m.specificForceMps2;
    qg += m.rateRadPerS.cwiseProduct(m.rateRadPerS), qa += m.specificForceMps2.cwiseProduct(m.specificForceMps2);
  }
  const Eigen::Vector3d mg = sg / n, ma = sa / n;
  const Eigen::Vector3d wantAccelMean = cfg.accel.bias + Eigen::Vector3d(0, 0, 1.01 * 9.80665);
  for (int i = 0; i < 3; ++i) {
    // Mean within 5 standard errors; sigma within 3 % (the standard error of sigma is sigma / sqrt(2n) = 0.35 %).
    EXPECT_NEAR(mg[i], cfg.gyro.bias[i], 5 * cfg.gyro.noiseSigma / std::sqrt(n)) << i;
    EXPECT_NEAR(ma[i], wantAccelMean[i], 5 * cfg.accel.noiseSigma / std::sqrt(n)) << i;
    EXPECT_NEAR(std::sqrt(qg[i] / n - mg[i] * mg[i]), cfg.gyro.noiseSigma, 0.03 * cfg.gyro.noiseSigma) << i;
    EXPECT_NEAR(std::sqrt(qa[i] / n - ma[i] * ma[i]), cfg.accel.noiseSigma, 0.03 * cfg.accel.noiseSigma) << i;
  }
}

TEST(ImuModel, SaturatesAtTheRangeOnTheWireToo) {
  ImuModelConfig cfg;                                                       // +-2000 deg/s, +-16 g
  ImuModel model(cfg, spinAbout(Eigen::Quaterniond::Identity(), 2, 50.0));  // 2865 deg/s about z
  ImuPacket p = model.nextPacket();
  EXPECT_DOUBLE_EQ(p.measurement.rateRadPerS.z(), cfg.gyro.range);
  imu::ImuParser parser;
  ASSERT_TRUE(parser.init({}).isOk());
  StaticVector<imu::ImuSample, 2> out;
  ASSERT_TRUE(parser.feed(p.bytes.data(), p.bytes.size(), 0, out).isOk());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(toDouble(out[0].rateRadPerS[2]), cfg.gyro.range, std::ldexp(1.0, -32));
  ImuTruth hard;
  hard.linearAccelerationWorldMps2 = Eigen::Vector3d(-400.0, 0, 0);
  ImuModel shaken(cfg, [hard](double) { return hard; });
  EXPECT_DOUBLE_EQ(shaken.nextMeasurement().specificForceMps2.x(), -cfg.accel.range);
}

TEST(ImuModel, OutputRateCountersAndRoundTripThroughTheParser) {
  ImuModelConfig cfg;
  cfg.outputRateHz = 100.0;
  cfg.firstPacketCounter = 65530;  // wraps inside the second
  cfg.startTimeS = 3.0;
  cfg.gyro.noiseSigma = 0.01;
  cfg.accel.noiseSigma = 0.05;
  ImuModel model(cfg, spinAbout(Eigen::Quaterniond::Identity(), 0, 1.0));
  std::vector<ImuMeasurement> truth;
  const std::vector<uint8_t> stream = model.streamUntil(4.0, &truth);
  ASSERT_EQ(truth.size(), 100u);
  imu::ImuParser parser;
  ASSERT_TRUE(parser.init({}).isOk());
  StaticVector<imu::ImuSample, 128> out;
  ASSERT_TRUE(parser.feed(stream.data(), stream.size(), 7, out).isOk());
  ASSERT_EQ(out.size(), 100u);
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].packetCounter, uint16_t(65530 + k));
    EXPECT_EQ(out[k].sampleTimeFine, 30000u + 100u * k);  // 10 kHz ticks at 100 Hz
    for (int i = 0; i < 3; ++i) {
      // Fp1632 on the wire: within half an LSB of 16.32.
      EXPECT_NEAR(toDouble(out[k].rateRadPerS[std::size_t(i)]), truth[k].rateRadPerS[i], std::ldexp(1.0, -33));
      EXPECT_NEAR(toDouble(out[k].specificForceMps2[std::size_t(i)]), truth[k].specificForceMps2[i],
                  std::ldexp(1.0, -33));
    }
  }
  // Deterministic: the same seed gives the same bytes.
  ImuModel again(cfg, spinAbout(Eigen::Quaterniond::Identity(), 0, 1.0));
  EXPECT_EQ(again.streamUntil(4.0), stream);
}

}  // namespace
}  // namespace arreg::sim
