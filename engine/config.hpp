// kinema — compile-time configuration of the core. A product leaves out what
// it does not use; CMake sets these from the KINEMA_WITH_* options (see
// apps/CMakeLists.txt), and a build without CMake gets the defaults below.
#pragma once

/// Magnetometer heading and disturbance rejection (0: 6-axis attitude only,
/// the magnetometer code is not linked).
#ifndef KINEMA_WITH_MAG
#define KINEMA_WITH_MAG 1
#endif

/// The attitude filter (0: none; for accelerometer-only products whose
/// detectors do not need the attitude, e.g. a pedometer). Without it the
/// pipeline still checks samples, finds gaps and feeds the detectors, but its
/// frames are not fused (detectors take their accelerometer-only path, a
/// gyroscope is ignored), the attitude is the identity and there is no rest
/// detection (no REST / MOTION events).
#ifndef KINEMA_WITH_ATTITUDE
#define KINEMA_WITH_ATTITUDE 1
#endif

/// Events the pipeline holds between two polls. 64 suits a host polling per
/// sample batch; firmware that polls after every FIFO read can use 8.
#ifndef KINEMA_EVENT_QUEUE_CAPACITY
#define KINEMA_EVENT_QUEUE_CAPACITY 64
#endif
