#pragma once
/// A simulation's IMU, wheel and camera samples handed out merged by time,
/// as `run` orders them: at equal stamps the IMU first, then the wheels,
/// then the frame. Each callback gets the sample and its index in its stream.
#include <cstddef>
#include <limits>

#include "tools/sim/simulator.h"

namespace skidvio::test {

template <class OnImu, class OnWheel, class OnFrame>
void feedInTimeOrder(const sim::SimulatedData& data, OnImu on_imu, OnWheel on_wheel, OnFrame on_frame) {
  const TimeNs never = std::numeric_limits<TimeNs>::max();
  std::size_t i = 0, w = 0, f = 0;
  while (i < data.imu.size() || w < data.wheels.size() || f < data.frames.size()) {
    const TimeNs ti = i < data.imu.size() ? data.imu[i].t_ns : never;
    const TimeNs tw = w < data.wheels.size() ? data.wheels[w].t_ns : never;
    const TimeNs tf = f < data.frames.size() ? data.frames[f].t_ns : never;
    if (ti <= tw && ti <= tf) {
      on_imu(data.imu[i], i);
      ++i;
    } else if (tw <= tf) {
      on_wheel(data.wheels[w], w);
      ++w;
    } else {
      on_frame(data.frames[f], f);
      ++f;
    }
  }
}

}  // namespace skidvio::test
